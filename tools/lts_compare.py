#!/usr/bin/python3
"""Two runs of one scene on one mesh, compared where a designer reads them: the front, the
spread and the deposit (docs/accuracy.md, "Local time steps").

Usage: /usr/bin/python3 tools/lts_compare.py REFERENCE.pvd OTHER.pvd [--times ...] [--depth 1e-3]

At each time (the nearest output of each run), on the mesh plane (run with --set
'output.frame="flat"'): the depth as a continuous field (the vertex depths the area-weighted
means of their cells', linear on each triangle) and its --depth contour, found to a fraction of a
cell on the triangles' sides. Front: the contour's largest x; rear: its smallest x; spread: its
y extent. At the last time also the deposit: its centre of mass (x, y) and the relative L1
difference of the depths. Prints each run's values and the largest differences in mm.
"""
import argparse
import os
import sys
import xml.etree.ElementTree as ET

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import plot_fields  # noqa: E402  (the VTU reader)


def series(pvd):
    entries = [(float(d.get("timestep")), d.get("file")) for d in ET.parse(pvd).getroot().iter("DataSet")]
    return [(t, os.path.join(os.path.dirname(pvd), f)) for t, f in entries]


def measures(path, depth):
    pts, cells, fields, _ = plot_fields.read(path)
    h = fields["h"]
    p = pts[:, :2]
    d1, d2 = p[cells[:, 1]] - p[cells[:, 0]], p[cells[:, 2]] - p[cells[:, 0]]
    area = 0.5 * np.abs(d1[:, 0] * d2[:, 1] - d2[:, 0] * d1[:, 1])
    vertex = np.zeros(len(p))
    weight = np.zeros(len(p))
    for i in range(3):
        np.add.at(vertex, cells[:, i], h * area)
        np.add.at(weight, cells[:, i], area)
    vertex /= np.maximum(weight, 1e-300)
    crossings = []
    for i in range(3):
        a, b = cells[:, i], cells[:, (i + 1) % 3]
        ha, hb = vertex[a], vertex[b]
        cut = (ha - depth) * (hb - depth) < 0
        s = (depth - ha[cut]) / (hb[cut] - ha[cut])
        crossings.append(p[a[cut]] + s[:, None] * (p[b[cut]] - p[a[cut]]))
    c = np.concatenate(crossings)
    centroid = p[cells].mean(axis=1)
    volume = h * area
    return {
        "front": c[:, 0].max(), "rear": c[:, 0].min(), "spread": c[:, 1].max() - c[:, 1].min(),
        "centre_x": np.sum(centroid[:, 0] * volume) / volume.sum(), "centre_y": np.sum(centroid[:, 1] * volume) / volume.sum(),
        "h": h, "area": area,
    }


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("reference")
    ap.add_argument("other")
    ap.add_argument("--times", type=float, nargs="+", default=[0.13, 0.397, 0.663, 0.93, 1.197, 1.464])
    ap.add_argument("--depth", type=float, default=1e-3)
    a = ap.parse_args()
    runs = [series(a.reference), series(a.other)]
    worst = {"front": 0.0, "rear": 0.0, "spread": 0.0}
    print(f"{'t s':>6s} {'front m':>17s} {'rear m':>17s} {'spread m':>17s}   (reference, other)")
    for t in a.times:
        m = [measures(min(s, key=lambda e: abs(e[0] - t))[1], a.depth) for s in runs]
        print(f"{t:6.3f} " + " ".join(f"{m[0][k]:8.4f} {m[1][k]:8.4f}" for k in worst))
        for k in worst:
            worst[k] = max(worst[k], abs(m[0][k] - m[1][k]))
    l1 = np.sum(np.abs(m[0]["h"] - m[1]["h"]) * m[0]["area"]) / np.sum(m[0]["h"] * m[0]["area"])
    shift = np.hypot(m[0]["centre_x"] - m[1]["centre_x"], m[0]["centre_y"] - m[1]["centre_y"])
    print(f"largest differences: front {1e3 * worst['front']:.2f} mm, rear {1e3 * worst['rear']:.2f} mm, "
          f"spread {1e3 * worst['spread']:.2f} mm; deposit at t = {a.times[-1]:g} s: centre of mass "
          f"{1e3 * shift:.2f} mm apart, relative L1 of h {l1:.3e}")


if __name__ == "__main__":
    main()
