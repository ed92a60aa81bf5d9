#!/usr/bin/env python3
"""Snake robot against ROV over the paper's 4 m: time, energy and COT of the paper's snake
(n = 10, α = 30°, ω = 120 °/s, δ = 40°; lateral and eel-like) and of the paper's ROV for
τx = 2000..8000 N (sect. 5.3), printed and written to a CSV.

The ROV's energies are the physical ∫τ·ν dt; the paper printed 40.06 times these
(docs/model.md), so compare its COTs with the paper's with that in mind.

    python3 snake_vs_rov.py --url http://127.0.0.1:8080 --out snake_vs_rov.csv
"""
import argparse
import csv
import os

from eelab_client import Client

ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
ap.add_argument("--url", default=os.environ.get("EELAB_URL", "http://127.0.0.1:8080"))
ap.add_argument("--token", default=os.environ.get("EELAB_TOKEN"))
ap.add_argument("--out", default="snake_vs_rov.csv")
args = ap.parse_args()

client = Client(args.url, token=args.token)
presets = client.presets()  # the paper's set-ups, every default filled in

table = []
for pattern in ("lateral", "eel"):
    req = dict(presets["snake"], gait=dict(presets["snake"]["gait"], pattern=pattern), output={"rate_hz": 0})
    run = client.simulate(req)
    table.append(("snake", f"n=10 {pattern}", run))
rov = client.sweep(dict(presets["rov"], output={"rate_hz": 0}),
                   [{"path": "thrust.tau[0]", "values": [2000, 4000, 6000, 8000]}])
for row in rov["rows"]:
    table.append(("rov", f"tau_x={row['point']['thrust.tau[0]']:g} N", client.run(row["run_id"])))

with open(args.out, "w", newline="") as f:
    w = csv.writer(f)
    w.writerow(["robot", "setting", "status", "distance_m", "time_s", "energy_j", "mass_kg", "cot", "run_id"])
    print(f"{'robot':6s} {'setting':16s} {'time [s]':>9s} {'energy [J]':>12s} {'COT':>9s}")
    for robot, setting, run in table:
        r = run["result"]
        w.writerow([robot, setting, r["status"], r["distance_m"], r["time_s"], r["energy_j"], r["mass_kg"], r["cot"], run["id"]])
        print(f"{robot:6s} {setting:16s} {r['time_s']:9.2f} {r['energy_j']:12.4f} {r['cot']:9.5f}")

snake = [run["result"]["cot"] for robot, _, run in table if robot == "snake"]
rovs = [run["result"]["cot"] for robot, _, run in table if robot == "rov"]
print(f"lowest ROV COT / highest snake COT = {min(rovs) / max(snake):.3f} "
      f"(the paper: every snake below every ROV, with the ROV energies as printed)")
print(f"wrote {args.out}")
