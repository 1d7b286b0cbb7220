#!/usr/bin/python3
"""Numbers of chute runs at chosen times, from their VTU series: lateral extent (y range of cells
with h above --depth), the front's largest x on the flat frame... (physical X), the volume held in
front of the obstacle (cells within --upstream m upslope of it, by physical X), and for wet runs
the largest lambda = p_bed / (rho g h c) just in front of the obstacle, its depth-weighted mean over the
flow and over the flow's margins (the outer 10 % of its width on either side). With --sections S
also the margins of each cross-section: the flow cut into slabs S m long (physical X), each
slab's own outer 10 % of its width on either side, depth-weighted, upslope of the obstacle's
face and downslope of it, each beside the mean of the same slabs.

Usage: tools/chute_compare.py OUT/chute_dam_dry.pvd OUT/chute_dam_wet.pvd [--times 0.4 0.663 0.93]
       [--obstacle-x 0.650]   (the obstacle's upslope face, chute x)   [--sections 0.05]
"""
import argparse
import math
import os
import xml.etree.ElementTree as ET

import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import plot_fields  # noqa: E402  (the VTU reader)

DEG = math.pi / 180


def chute_X(x):  # physical X of chute x on the Darmstadt profile (docs/scheme.md, "Geometry")
    k = 40 * DEG / 0.1465
    if x <= 0.9335:
        return x * math.cos(40 * DEG)
    if x <= 1.08:
        z = 40 * DEG - k * (x - 0.9335)
        return 0.9335 * math.cos(40 * DEG) + (math.sin(40 * DEG) - math.sin(z)) / k
    return 0.9335 * math.cos(40 * DEG) + math.sin(40 * DEG) / k + (x - 1.08)


def read(path):  # cell centroids, physical cell areas, cell fields
    pts, cells, f, _ = plot_fields.read(path)
    p = pts[cells]
    area = 0.5 * np.linalg.norm(np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0]), axis=1)
    return p.mean(axis=1), area, f


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("pvd", nargs="+")
    ap.add_argument("--times", type=float, nargs="+", default=[0.397, 0.663, 0.93, 1.197])
    ap.add_argument("--depth", type=float, default=1e-3)
    ap.add_argument("--obstacle-x", type=float, default=0.650)
    ap.add_argument("--upstream", type=float, default=0.10)
    ap.add_argument("--half-width", type=float, default=0.10, help="|y| of the zone in front of the obstacle")
    ap.add_argument("--sections", type=float, default=0.0, help="slab length [m] of the cross-sections' margins")
    a = ap.parse_args()
    X0 = chute_X(a.obstacle_x)
    print(f"{'run':18s} {'t s':>6s} {'width m':>8s} {'front X m':>9s} {'held L':>7s} {'lambda max front':>16s} {'lambda mean':>11s}"
          f" {'lambda margins':>14s}" + ("  sections up: margins / mean  down: margins / mean" if a.sections else ""))
    for pvd in a.pvd:
        entries = [(float(d.get("timestep")), d.get("file")) for d in ET.parse(pvd).getroot().iter("DataSet")]
        name = os.path.basename(pvd).replace(".pvd", "")
        for t in a.times:
            tt, f = min(entries, key=lambda e: abs(e[0] - t))
            c, area, fields = read(os.path.join(os.path.dirname(pvd), f))
            h = fields["h"]
            wet = h > a.depth
            width = c[wet, 1].max() - c[wet, 1].min() if wet.any() else 0.0
            front = c[wet, 0].max() if wet.any() else 0.0
            front_zone = wet & (c[:, 0] > X0 - a.upstream) & (c[:, 0] < X0) & (np.abs(c[:, 1]) < a.half_width)
            held = 1000 * np.sum(h[front_zone] * area[front_zone])
            lam = ""
            if "lambda" in fields:
                L = fields["lambda"]
                # the margins: the outer 10 % of the flow's width on either side (cells deeper than --depth)
                y0, y1 = c[wet, 1].min(), c[wet, 1].max()
                margin = wet & ((c[:, 1] < y0 + 0.1 * (y1 - y0)) | (c[:, 1] > y1 - 0.1 * (y1 - y0)))
                weighted = lambda sel: np.sum(L[sel] * h[sel] * area[sel]) / np.sum(h[sel] * area[sel])
                lam = (f"{L[front_zone].max() if front_zone.any() else float('nan'):16.3f} {weighted(wet):11.3f}"
                       f" {weighted(margin):14.3f}")
                if a.sections:
                    edges = np.zeros(len(h), bool)  # each slab's outer 10 % of its own width
                    slab = np.floor(c[:, 0] / a.sections)
                    for k in np.unique(slab[wet]):
                        sel = wet & (slab == k)
                        s0, s1 = c[sel, 1].min(), c[sel, 1].max()
                        edges |= sel & ((c[:, 1] < s0 + 0.1 * (s1 - s0)) | (c[:, 1] > s1 - 0.1 * (s1 - s0)))
                    for side in (c[:, 0] < X0, c[:, 0] >= X0):
                        both = (edges & side).any() and (wet & side).any()
                        lam += (f"  {weighted(edges & side):.3f} / {weighted(wet & side):.3f}" if both else "  - / -")
            print(f"{name:18s} {tt:6.3f} {width:8.3f} {front:9.3f} {held:7.3f} {lam}")


if __name__ == "__main__":
    main()
