#!/usr/bin/env python3
"""Every run tagged `thesis` (any number of pages) into one CSV: the gait or thrust and the
result's numbers (time_s s, distance_m m, energy_j J, cot, mean_speed_m_s m/s).

    python3 thesis_runs_csv.py --url http://127.0.0.1:8080 --tag thesis --out thesis.csv
"""
import argparse
import csv
import os

from eelab_client import Client

COLUMNS = ["id", "created_at", "robot", "status", "links", "pattern", "alpha_deg", "omega_deg_s",
           "delta_deg", "gamma_deg", "tau_x_n", "time_s", "distance_m", "energy_j", "cot",
           "mean_power_w", "mean_speed_m_s", "tags", "note"]

ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
ap.add_argument("--url", default=os.environ.get("EELAB_URL", "http://127.0.0.1:8080"))
ap.add_argument("--token", default=os.environ.get("EELAB_TOKEN"))
ap.add_argument("--tag", default="thesis")
ap.add_argument("--out", default="thesis.csv")
ap.add_argument("--page-size", type=int, default=100)
args = ap.parse_args()

client = Client(args.url, token=args.token)
n = 0
with open(args.out, "w", newline="") as f:
    w = csv.DictWriter(f, fieldnames=COLUMNS, extrasaction="ignore")
    w.writeheader()
    for run in client.runs(page_size=args.page_size, tag=args.tag, sort="created_at"):
        w.writerow({**run, "tags": ";".join(run.get("tags", []))})
        n += 1
print(f"wrote {n} runs tagged {args.tag!r} to {args.out}")
