#!/usr/bin/env python3
"""The paper's Fig. 4b / 6b as a slice: COT against the gait frequency ω for n = 10 links,
lateral undulation and eel-like motion (α = 30°, δ = 40°, 4 m), as a PNG and a CSV.

The paper's sub-figure b sweeps ω over 90..210 °/s (and δ over 30..90°) with α = 30° fixed
(data/paper_grids.json); this plots the δ = 40° line of both patterns: 2 × 5 runs on the server.

    python3 paper_cot_omega.py --url http://127.0.0.1:8080 --out cot_omega.png
"""
import argparse
import csv
import os
import sys

try:
    import matplotlib
except ImportError:
    sys.exit("paper_cot_omega.py needs matplotlib: Debian's python3-matplotlib (in a venv made with "
             "--system-site-packages) or pip install matplotlib")
matplotlib.use("Agg")  # headless: no display needed
import matplotlib.pyplot as plt  # noqa: E402

from eelab_client import Client  # noqa: E402

ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
ap.add_argument("--url", default=os.environ.get("EELAB_URL", "http://127.0.0.1:8080"))
ap.add_argument("--token", default=os.environ.get("EELAB_TOKEN"))
ap.add_argument("--out", default="cot_omega.png", help="the PNG (640 x 480 pixels); the CSV goes beside it")
ap.add_argument("--count", type=int, default=5, help="values of ω between 90 and 210 °/s")
args = ap.parse_args()

client = Client(args.url, token=args.token)
base = {"robot": "snake", "snake": {"links": 10},
        "gait": {"alpha_deg": 30, "delta_deg": 40},
        "stop": {"distance_m": 4}, "output": {"rate_hz": 0}}
axes = [{"path": "gait.pattern", "values": ["lateral", "eel"]},
        {"path": "gait.omega_deg_s", "range": {"from": 90, "to": 210, "count": args.count}}]


def show(sweep):
    print(f"  {sweep['done']}/{sweep['total']} runs", file=sys.stderr)


results = client.sweep(base, axes, progress=show)
rows = results["rows"]

csv_path = os.path.splitext(args.out)[0] + ".csv"
with open(csv_path, "w", newline="") as f:
    w = csv.writer(f)
    w.writerow(["pattern", "omega_deg_s", "cot", "energy_j", "time_s", "status", "run_id"])
    for r in rows:
        p = r["point"]
        w.writerow([p["gait.pattern"], p["gait.omega_deg_s"], r["cot"], r["energy_j"], r["time_s"], r["status"], r["run_id"]])

fig, ax = plt.subplots(figsize=(6.4, 4.8), dpi=100)
for pattern, label in (("lateral", "lateral undulation"), ("eel", "eel-like")):
    pts = [(r["point"]["gait.omega_deg_s"], r["cot"]) for r in rows
           if r["point"]["gait.pattern"] == pattern and r["cot"] is not None]
    ax.plot([p[0] for p in pts], [p[1] for p in pts], "o-", label=label)
    for omega, cot in pts:
        print(f"{pattern:8s} ω = {omega:6.1f} °/s  COT = {cot:.5f}")
ax.set_xlabel("ω [°/s]")
ax.set_ylabel("COT = E / (m g d)")
ax.set_title("n = 10, α = 30°, δ = 40°, 4 m (cf. the paper's Fig. 4b, 6b)")
ax.grid(True, alpha=0.3)
ax.legend()
fig.savefig(args.out, dpi=100)
print(f"wrote {args.out} and {csv_path} (sweep {results['sweep_id']})")
