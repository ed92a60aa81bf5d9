#!/usr/bin/python3
"""Issue 14 goal 3: table and log-log plot of the snake RHS time against n, closed form against
the articulated-body recursion, from the JSON of scripts/bench-articulated.sh.

usage: plot-articulated.py RESULTS_DIR OUTPUT_STEM   (writes OUTPUT_STEM.svg and OUTPUT_STEM.png)

Every repetition of every round is one sample (aggregates are skipped); the figures are the
medians of the samples of each (formulation, n), CPU time, and wall time for reference.
"""
import glob
import json
import os
import statistics
import sys

import matplotlib

matplotlib.use("Agg")
matplotlib.rcParams["svg.hashsalt"] = "eelab"  # deterministic SVG ids: a redraw of the same data is the same file
import matplotlib.pyplot as plt  # noqa: E402

FAMILIES = {"BM_RhsClosedForm": "closed form (SnakeModel, O(n²) + Cholesky)",
            "BM_RhsArticulated": "articulated body (SnakeArticulated, O(n))"}


def load(results_dir):
    cpu, wall = {}, {}
    files = sorted(glob.glob(os.path.join(results_dir, "*.json")))
    if not files:
        sys.exit(f"no JSON in {results_dir}")
    for path in files:
        with open(path) as f:
            doc = json.load(f)
        for b in doc["benchmarks"]:
            if b.get("run_type") == "aggregate":
                continue
            fam, n = b["run_name"].split("/")[:2]
            if fam not in FAMILIES:
                continue
            scale = {"ns": 1e-9, "us": 1e-6, "ms": 1e-3, "s": 1.0}[b["time_unit"]]
            cpu.setdefault((fam, int(n)), []).append(b["cpu_time"] * scale)
            wall.setdefault((fam, int(n)), []).append(b["real_time"] * scale)
    return cpu, wall, len(files)


def fmt(t):
    return f"{t * 1e6:.3g} µs" if t < 1e-3 else f"{t * 1e3:.3g} ms"


def main():
    results_dir, stem = sys.argv[1], sys.argv[2]
    cpu, wall, nfiles = load(results_dir)
    ns = sorted({n for (_, n) in cpu})
    med = {k: statistics.median(v) for k, v in cpu.items()}
    medw = {k: statistics.median(v) for k, v in wall.items()}
    samples = min(len(v) for v in cpu.values())
    print(f"{nfiles} JSON files, ≥ {samples} samples per point (medians; CPU time, wall in brackets)\n")
    print("| n | closed form | articulated | closed / articulated |")
    print("|---|---|---|---|")
    crossover = None
    for n in ns:
        c, a = med[("BM_RhsClosedForm", n)], med[("BM_RhsArticulated", n)]
        cw, aw = medw[("BM_RhsClosedForm", n)], medw[("BM_RhsArticulated", n)]
        print(f"| {n} | {fmt(c)} ({fmt(cw)}) | {fmt(a)} ({fmt(aw)}) | {c / a:.2f}× |")
    # crossover: the smallest n from which on the recursion is faster at every measured n
    for n in ns:
        if all(med[("BM_RhsArticulated", m)] < med[("BM_RhsClosedForm", m)] for m in ns if m >= n):
            crossover = n
            break
    print(f"\ncrossover (articulated faster at every measured n ≥): {crossover}")

    fig, ax = plt.subplots(figsize=(6.4, 4.4))
    for fam, label in FAMILIES.items():
        ys = [med[(fam, n)] * 1e6 for n in ns]
        ax.loglog(ns, ys, "o-", ms=4, label=label)
    ref = [med[("BM_RhsArticulated", ns[-1])] * 1e6 * n / ns[-1] for n in ns]
    ax.loglog(ns, ref, ":", color="grey", lw=1, label="∝ n")
    ref2 = [med[("BM_RhsClosedForm", ns[-1])] * 1e6 * (n / ns[-1]) ** 2 for n in ns]
    ax.loglog(ns, ref2, "--", color="grey", lw=1, label="∝ n²")
    if crossover is not None and crossover > ns[0]:
        ax.axvline(crossover, color="k", lw=0.8, alpha=0.5)
    ax.set_xlabel("links n")
    ax.set_ylabel("RHS time [µs] (CPU, median)")
    ax.set_title("Snake RHS (control + accelerations) against n")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    os.makedirs(os.path.dirname(stem) or ".", exist_ok=True)
    fig.savefig(stem + ".svg", metadata={"Date": None})
    fig.savefig(stem + ".png", dpi=110, metadata={"Software": None})
    print(f"wrote {stem}.svg, {stem}.png")


if __name__ == "__main__":
    main()
