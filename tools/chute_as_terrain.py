#!/usr/bin/python3
"""The Darmstadt chute written as a DEM and run as a terrain scene, beside the chute scene
(docs/terrain.md, "The chute as a DEM"): do the plan-view terrain equations reduce to the chute's?

Writes into WORK the chute's surface as an ESRI ASCII grid (plan X downslope, Y across, Z up:
the 40 deg incline, the circular transition, the horizontal runout, and with --dam the paper's
cuboid dam of geo/chute_dam.geo raised normal to the incline, its upper surface as a DEM sees it),
the spherical cap's slope-normal thickness as a second grid, its footprint as a release polygon
(OGR's CSV with a WKT column), and a terrain scene with chute_dam_dry's model, numerics and
times; runs it and the chute scene (without the dam: chute_dam_dry with dam_height 0), and at
the paper's times compares, on the slope-normal thickness above --depth: the front (largest
plan X), the rear (smallest), the half-width (largest |Y|) and the relative L1 of the thickness (the terrain's cells averaged onto the chute's, off the dam's footprint).

Usage: tools/chute_as_terrain.py [--granfv build/granfv] [--work /tmp/chute_as_terrain]
       [--dam] [--size 0.006] [--dem-cell 0.002] [--chute-sizes 0.012,0.004] [--threads 2] [--reuse]
       [--tolerance M]   (exit 1 if a front, rear or half-width differs by more than M metres)
"""
import argparse
import math
import os
import re
import subprocess
import sys
import xml.etree.ElementTree as ET

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import plot_fields  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SCENE = os.path.join(ROOT, "scenes", "chute_dam_dry.toml")
TIMES = [0.13, 0.397, 0.663, 0.93, 1.197, 1.464]
DEG = math.pi / 180
# the Darmstadt profile (scenes/chute_dam_dry.toml [chute]): incline, arc, runout
INCLINE, ARC, RUNOUT, ANGLE = 0.9335, 0.1465, 0.835, 40 * DEG
CURVATURE = ANGLE / ARC
WIDTH = 1.1
# geo/chute_dam.geo's dam (chute x, y; height normal to the chute)
DAM_FRONT, DAM_THICKNESS, DAM_WIDTH, DAM_HEIGHT, RAMP = 0.650, 0.010, 0.160, 0.080, 0.002
# paper eq. (32): the spherical cap, chute coordinates
CAP_X, CAP_R, CAP_OFFSET = 0.3135, 0.238, 0.178


def reference_Z(X):
    """The chute's reference surface in plan: elevation at plan X (X = 0 at the incline's top)."""
    X = np.asarray(X, dtype=float)
    X1 = INCLINE * math.cos(ANGLE)            # end of the incline
    X2 = X1 + math.sin(ANGLE) / CURVATURE     # end of the arc
    Z1 = -INCLINE * math.sin(ANGLE)
    R = 1 / CURVATURE
    zeta_at = np.arcsin(np.clip(math.sin(ANGLE) - (X - X1) * CURVATURE, 0, 1))  # on the arc
    Z_arc = Z1 - R * (np.cos(zeta_at) - math.cos(ANGLE))
    Z2 = Z1 - R * (1 - math.cos(ANGLE))
    return np.where(X <= X1, -X * math.tan(ANGLE), np.where(X <= X2, Z_arc, Z2))


def dam_height(s, y):
    """geo/chute_dam.geo's frustum: b(s, y) normal to the chute, chute coordinates."""
    ramp = lambda d: np.clip(d / RAMP, 0, 1)  # noqa: E731
    half = DAM_WIDTH / 2
    s, y = np.broadcast_arrays(np.asarray(s, dtype=float), np.asarray(y, dtype=float))
    return DAM_HEIGHT * np.minimum.reduce([ramp(s - (DAM_FRONT - RAMP)), ramp(DAM_FRONT + DAM_THICKNESS + RAMP - s),
                                           ramp(y + half + RAMP), ramp(half + RAMP - y)])


def write_grid(path, values, x0, y0, cell):
    """ESRI ASCII grid; values[row, col] with row 0 at the smallest y (written north first)."""
    rows, cols = values.shape
    with open(path, "w") as f:
        f.write(f"ncols {cols}\nnrows {rows}\nxllcorner {x0:.6f}\nyllcorner {y0:.6f}\ncellsize {cell}\nNODATA_value -9999\n")
        np.savetxt(f, values[::-1], fmt="%.6f")


def write_inputs(work, dam, dem_cell):
    margin = 4 * dem_cell  # the terrain's domain is the data 1.5 cells inside
    X_end = INCLINE * math.cos(ANGLE) + math.sin(ANGLE) / CURVATURE + RUNOUT
    x0, y0 = -margin, -WIDTH / 2 - margin
    cols = int(math.ceil((X_end + 2 * margin) / dem_cell))
    rows = int(math.ceil((WIDTH + 2 * margin) / dem_cell))
    X = x0 + (np.arange(cols) + 0.5) * dem_cell  # cell centres
    Y = y0 + (np.arange(rows) + 0.5) * dem_cell
    Z = np.tile(reference_Z(X), (rows, 1))
    if dam:  # on the incline: the point (s, b) is at plan X = s cos + b sin, Z = -s sin + b cos
        s = np.arange(DAM_FRONT - 2 * RAMP, DAM_FRONT + DAM_THICKNESS + 2 * RAMP, RAMP / 40)
        near = np.abs(Y) < DAM_WIDTH / 2 + 2 * RAMP
        for r in np.nonzero(near)[0]:
            b = dam_height(s, Y[r])
            Xs = s * math.cos(ANGLE) + b * math.sin(ANGLE)
            Zs = -s * math.sin(ANGLE) + b * math.cos(ANGLE)
            # the upper envelope of the polyline (its back face overhangs in plan)
            for k in range(len(s) - 1):
                lo, hi = sorted((Xs[k], Xs[k + 1]))
                cover = (X >= lo) & (X <= hi)
                if not cover.any():
                    continue
                w = (X[cover] - Xs[k]) / (Xs[k + 1] - Xs[k]) if Xs[k + 1] != Xs[k] else 0.0
                Z[r, cover] = np.maximum(Z[r, cover], Zs[k] + w * (Zs[k + 1] - Zs[k]))
    write_grid(os.path.join(work, "chute_dem.asc"), Z, x0, y0, dem_cell)
    # the cap's slope-normal thickness (on the incline: s = X / cos)
    S = X / math.cos(ANGLE)
    r2 = (S[None, :] - CAP_X) ** 2 + Y[:, None] ** 2
    thickness = np.maximum(0.0, np.sqrt(np.maximum(0.0, CAP_R**2 - r2)) - CAP_OFFSET)
    write_grid(os.path.join(work, "cap_thickness.asc"), thickness, x0, y0, dem_cell)
    a = 1.05 * math.sqrt(CAP_R**2 - CAP_OFFSET**2)  # the footprint's radius, a little more
    ring = [(CAP_X * math.cos(ANGLE) + a * math.cos(ANGLE) * math.cos(t), a * math.sin(t))
            for t in np.linspace(0, 2 * math.pi, 97)]
    with open(os.path.join(work, "cap_release.csv"), "w") as f:
        f.write('WKT,Name\n"POLYGON ((' + ", ".join(f"{x:.6f} {y:.6f}" for x, y in ring) + '))",cap\n')


def scenes(work, dam, size, chute_sizes):
    base = open(SCENE).read()
    times = re.search(r"\[time\].*?(?=\n\[)", base, flags=re.S).group(0)
    numerics = re.search(r"\[numerics\].*?(?=\n\[)", base, flags=re.S).group(0)
    model = re.search(r"\[model\].*?(?=\n\[)", base, flags=re.S).group(0)
    terrain = f"""name = "chute_as_terrain"
description = "the Darmstadt chute{' and its dam' if dam else ''} as a DEM (tools/chute_as_terrain.py)"

[terrain]
dem = "chute_dem.asc"
release = "cap_release.csv"
release_thickness_raster = "cap_thickness.asc"
size = {size}
release_size = {size}

{model}

{times}

{numerics}

[output]
directory = "out"
arrival_depth = 0.001
"""
    open(os.path.join(work, "terrain.toml"), "w").write(terrain)
    chute = base.replace('file = "../geo/', f'file = "{ROOT}/geo/')
    chute = re.sub(r"^size_far = .*$", f"size_far = {chute_sizes[0]}", chute, flags=re.M)
    chute = re.sub(r"^size_near = .*$", f"size_near = {chute_sizes[1]}", chute, flags=re.M)
    if not dam:
        chute = re.sub(r"^dam_height = .*$", "dam_height = 0.0", chute, flags=re.M)
    open(os.path.join(work, "chute.toml"), "w").write(chute)


def run(granfv, scene, out, threads, reuse):
    summary = os.path.join(out, "summary.txt")
    if reuse and os.path.exists(summary):
        return open(summary).read()
    log = subprocess.run([granfv, "run", scene, "--out", out, "--quiet", "--threads", str(threads)],
                         check=True, capture_output=True, text=True).stdout
    open(summary, "w").write(log)
    return log


def series(out):
    pvd = [f for f in os.listdir(out) if f.endswith(".pvd")][0]
    entries = [(float(d.get("timestep")), d.get("file")) for d in ET.parse(os.path.join(out, pvd)).getroot().iter("DataSet")]
    return {t: os.path.join(out, min(entries, key=lambda e: abs(e[0] - t))[1]) for t in TIMES}


def chute_state(path):
    """Plan centroids (X, Y), plan areas, slope-normal thickness, on the dam's footprint."""
    pts, cells, f, _ = plot_fields.read(path)
    p = pts[cells]
    c = p.mean(axis=1)
    plan = 0.5 * np.abs(np.cross(p[:, 1, :2] - p[:, 0, :2], p[:, 2, :2] - p[:, 0, :2]))
    return c[:, :2], plan, f["h"], f["bed"] > 1e-9


def terrain_state(path):
    """Plan centroids (X, Y), plan areas, slope-normal thickness c h."""
    pts, cells, f, _ = plot_fields.read(path)
    p = pts[cells]
    e1, e2 = p[:, 1] - p[:, 0], p[:, 2] - p[:, 0]
    normal = np.cross(e1, e2)
    plan = 0.5 * np.abs(normal[:, 2])
    cos_slope = np.abs(normal[:, 2]) / np.linalg.norm(normal, axis=1)  # c, the normal's vertical part
    return p.mean(axis=1)[:, :2], plan, f["h"] * cos_slope


def extent(c, h, depth):
    """The flow's front, rear (plan X) and half-width (|Y|), where it is deeper than depth."""
    wet = h > depth
    if not wet.any():
        return (0.0, 0.0, 0.0)
    return float(c[wet, 0].max()), float(c[wet, 0].min()), float(np.abs(c[wet, 1]).max())


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--granfv", default=os.path.join(ROOT, "build", "granfv"))
    ap.add_argument("--work", default="/tmp/chute_as_terrain")
    ap.add_argument("--dam", action="store_true", help="with the paper's cuboid dam")
    ap.add_argument("--size", type=float, default=0.006, help="the terrain's triangles, plan [m]")
    ap.add_argument("--dem-cell", type=float, default=0.002)
    ap.add_argument("--chute-sizes", default="0.012,0.004", help="the chute scene's size_far,size_near")
    ap.add_argument("--depth", type=float, default=1e-3, help="slope-normal thickness of the flow's outline [m]")
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--reuse", action="store_true", help="keep runs already in --work")
    ap.add_argument("--tolerance", type=float, default=None,
                    help="exit 1 if a front, rear or half-width differs by more than this [m]")
    a = ap.parse_args()
    os.makedirs(a.work, exist_ok=True)
    chute_sizes = [float(v) for v in a.chute_sizes.split(",")]
    write_inputs(a.work, a.dam, a.dem_cell)
    scenes(a.work, a.dam, a.size, chute_sizes)
    logs = {}
    for name in ("chute", "terrain"):
        logs[name] = run(a.granfv, os.path.join(a.work, f"{name}.toml"), os.path.join(a.work, name), a.threads, a.reuse)
        walls = re.search(r"wall ([\d.]+) s", logs[name])
        steps = re.search(r": (\d+) steps, (\d+) cell-steps", logs[name])
        print(f"{name}: {int(steps.group(2)) // int(steps.group(1))} cells, {steps.group(1)} steps, wall "
              f"{walls.group(1) if walls else '?'} s")
    chute_runs, terrain_runs = series(os.path.join(a.work, "chute")), series(os.path.join(a.work, "terrain"))
    largest = 0.0
    print(f"{'t s':>6s} | {'front X: chute':>14s} {'terrain':>8s} {'diff mm':>7s} | {'rear X: chute':>13s} {'terrain':>8s}"
          f" {'diff mm':>7s} | {'half-width':>10s} {'terrain':>8s} {'diff mm':>7s} | {'L1 of h':>8s}")
    for t in TIMES:
        cc, ca, ch, on_dam = chute_state(chute_runs[t])
        tc, ta, th = terrain_state(terrain_runs[t])
        ce, te = extent(cc, ch, a.depth), extent(tc, th, a.depth)
        href = plot_fields.average_onto(chute_runs[t], len(ch), tc, th, ta)  # the terrain onto the chute's cells
        off = ~on_dam
        l1 = float(np.sum(np.abs(ch - href)[off] * ca[off]) / np.sum((ch * ca)[off]))
        largest = max(largest, *(abs(te[i] - ce[i]) for i in range(3)))
        print(f"{t:6.3f} | {ce[0]:14.4f} {te[0]:8.4f} {1000 * (te[0] - ce[0]):7.1f} | {ce[1]:13.4f} {te[1]:8.4f}"
              f" {1000 * (te[1] - ce[1]):7.1f} | {ce[2]:10.4f} {te[2]:8.4f} {1000 * (te[2] - ce[2]):7.1f} |"
              f" {l1:8.4f}")
    print(f"largest difference of a front, rear or half-width: {1000 * largest:.1f} mm")
    if a.tolerance is not None and not largest <= a.tolerance:
        print(f"FAIL: more than the tolerance, {1000 * a.tolerance:.1f} mm")
        sys.exit(1)


if __name__ == "__main__":
    main()
