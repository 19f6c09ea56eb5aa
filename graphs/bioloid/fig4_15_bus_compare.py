#!/usr/bin/env python3
"""Figure 4.15's runs through the bus (fig4_15_bus.sh OUT) against the direct runs' 4-run band
(resources/results/fig4_15/<condition>.csv): per episode, the bus runs' mean inside the direct
runs' 95% interval of the mean or not; and the window means as `skygraph-run summarize` gives
them (each seed's mean over the window, then the mean over seeds +- the 95% half-width, Student's
t). Writes OUT/comparison.md and OUT/<condition>_bus.csv.
    fig4_15_bus_compare.py OUT [CONDITION]"""
import csv
import math
import os
import statistics
import sys

T95 = {1: 12.706, 2: 4.303, 3: 3.182, 4: 2.776, 5: 2.571, 6: 2.447, 7: 2.365}
WINDOWS = [(0, 9), (20, 30), (70, 79)]


def returns(path):
    with open(path) as f:
        return [float(r["return"]) for r in csv.DictReader(f)]


def mean_ci(values):
    m = statistics.fmean(values)
    if len(values) < 2:
        return m, float("nan")
    return m, T95[len(values) - 1] * statistics.stdev(values) / math.sqrt(len(values))


def main():
    out = sys.argv[1]
    cond = sys.argv[2] if len(sys.argv) > 2 else "dcob"
    here = os.path.dirname(os.path.abspath(__file__))
    band_file = os.path.join(here, "../../resources/results/fig4_15", cond + ".csv")
    with open(band_file) as f:
        band = {int(r["episode"]): r for r in csv.DictReader(f)}
    seeds = {}
    for d in sorted(os.listdir(out)):
        p = os.path.join(out, d, "episodes.csv")
        if d.startswith("seed-") and os.path.isfile(p) and returns(p):
            seeds[int(d[5:])] = returns(p)
    n = min(len(r) for r in seeds.values())
    rows, inside = [], 0
    for e in range(n):
        m, h = mean_ci([r[e] for r in seeds.values()])
        lo, hi = float(band[e]["ci95_low"]), float(band[e]["ci95_high"])
        ok = lo <= m <= hi
        inside += ok
        rows.append([e, m, h, float(band[e]["mean"]), lo, hi, int(ok)])
    with open(os.path.join(out, cond + "_bus.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["episode", "bus_mean", "bus_ci95_half", "direct_mean", "direct_ci95_low",
                    "direct_ci95_high", "bus_mean_inside"])
        w.writerows(rows)
    lines = [f"# Figure 4.15, {cond.upper()} through the servo bus against the direct runs",
             "", f"{len(seeds)} seeds ({', '.join(map(str, seeds))}), {n} episodes each.", "",
             "| window | through the bus | direct (resources/results/fig4_15) | bus mean inside the "
             "direct band |", "|---|---|---|---|"]
    for a, b in WINDOWS:
        if b >= n:
            continue
        per_seed = [statistics.fmean(r[a:b + 1]) for r in seeds.values()]
        m, h = mean_ci(per_seed)
        dm = [float(band[e]["mean"]) for e in range(a, b + 1)]
        ins = sum(rows[e][6] for e in range(a, b + 1))
        lines.append(f"| episodes {a}-{b} | {m:.1f} ± {h:.1f} | {statistics.fmean(dm):.1f} "
                     f"(episode means) | {ins} of {b - a + 1} episodes |")
    lines += ["", f"The bus runs' mean is inside the direct runs' 95% band in {inside} of {n} "
              "episodes.", "", "Per seed, the mean return over the last 10 episodes: " +
              ", ".join(f"seed {s} {statistics.fmean(r[max(0, n - 10):n]):.1f}" for s, r in seeds.items())
              + "."]
    text = "\n".join(lines) + "\n"
    with open(os.path.join(out, "comparison.md"), "w") as f:
        f.write(text)
    print(text, end="")


if __name__ == "__main__":
    main()
