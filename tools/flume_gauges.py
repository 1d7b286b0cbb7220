#!/usr/bin/python3
"""Flume gauge numbers from granfv probe CSVs: front arrival (first time the depth exceeds
--threshold), peak depth and its time, and the depth at given times, per gauge and run. With
-o, also draws the paper's Fig. 3 layout (depth time series at both gauges, with and without
dilatancy) to PNG.

Usage: tools/flume_gauges.py OUT/usgs_flume_probes.csv OUT/usgs_flume_no_dilatancy_probes.csv [-o fig.png]
"""
import argparse
import csv
import os

import numpy as np


def load(path):
    with open(path) as f:
        rows = list(csv.reader(f))
    head, data = rows[0], np.array([[float(x) for x in r] for r in rows[1:] if len(r) == len(rows[0])])
    return {name: data[:, i] for i, name in enumerate(head)}


def gauge_numbers(d, gauge, threshold, times):
    t, h = d["t"], d[gauge + "_h"]
    wet = np.nonzero(h > threshold)[0]
    arrival = t[wet[0]] if len(wet) else float("nan")
    k = int(np.argmax(h))
    at = [float(np.interp(x, t, h)) for x in times]
    return arrival, h[k], t[k], at


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("csv", nargs="+")
    ap.add_argument("--threshold", type=float, default=0.01, help="arrival depth [m]")
    ap.add_argument("--times", type=float, nargs="*", default=[6.0, 7.5])
    ap.add_argument("-o", "--output")
    a = ap.parse_args()
    runs = [(os.path.basename(p).replace("_probes.csv", ""), load(p)) for p in a.csv]
    print(f"{'run':28s} {'gauge':6s} {'arrival s':>9s} {'peak m':>7s} {'at s':>6s} " +
          " ".join(f"{'h(' + str(x) + ')':>8s}" for x in a.times))
    for name, d in runs:
        for g in ("x32", "x66"):
            arr, peak, tp, at = gauge_numbers(d, g, a.threshold, a.times)
            print(f"{name:28s} {g:6s} {arr:9.2f} {peak:7.3f} {tp:6.2f} " + " ".join(f"{x:8.3f}" for x in at))
    if a.output:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        fig, axes = plt.subplots(2, 1, figsize=(7, 6), sharex=True)
        for ax, g, label in zip(axes, ("x32", "x66"), ("x = 32 m", "x = 66 m")):
            for (name, d), style in zip(runs, ("-", "--", ":", "-.")):
                ax.plot(d["t"], d[g + "_h"], style, label=name)
            if g == "x32":  # published facts (George & Iverson 2014, 8 runs of Iverson et al. 2010)
                ax.plot([3.0], [0.0], "kv", label="observed front ~3.0 s")
                ax.plot([4.0, 6.0, 7.5], [0.185, 0.11, 0.07], "ko", label="observed mean depth")
            ax.set_ylabel("depth [m]")
            ax.set_title(label)
            ax.legend(fontsize=8)
        axes[-1].set_xlabel("t [s]")
        axes[-1].set_xlim(0, 20)
        fig.tight_layout()
        fig.savefig(a.output, dpi=110)
        print("wrote", a.output)


if __name__ == "__main__":
    main()
