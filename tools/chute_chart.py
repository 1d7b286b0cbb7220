#!/usr/bin/python3
"""Accuracy against run time on the default scene (docs/accuracy.md, "The chute chart"):
chute_dam_dry at several mesh sizes, each run's error against a run on a mesh four times finer
(half the sizes of the shipped one), against its wall time on one core.

Errors at the paper's times (the scene's output_times): the front (the largest physical X of
cells deeper than 1 mm) against the reference's, and the relative L1 of h against the reference
averaged onto the run's cells (the reference cells' h, area-weighted, over the reference cells
whose centroids lie in the run's cell), over the whole chute and off the obstacle (cells with no
vertex on the dam, whose depth there follows each mesh's own bed). All averaged over the times.

Usage: tools/chute_chart.py [--granfv build/granfv] [--work /tmp/chute_chart] [--reuse]
       [--sizes 0.024,0.008 0.012,0.004 ...] [--variants default order1]
Writes docs/figures/accuracy/chute_chart.csv and chute_chart.png.
"""
import argparse
import os
import re
import subprocess
import sys
import xml.etree.ElementTree as ET

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import chute_compare  # noqa: E402  (the VTU reader, physical cell areas)
import plot_fields  # noqa: E402  (cells averaged onto another mesh's)

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SCENE = os.path.join(ROOT, "scenes", "chute_dam_dry.toml")
TIMES = [0.13, 0.397, 0.663, 0.93, 1.197, 1.464]
REFERENCE = (0.006, 0.002)  # half the shipped sizes: four times the triangles
VARIANTS = {"default": {}, "order1": {"order": "1"}, "ssp_rk42": {"time_integrator": '"ssp_rk42"'}}


def scene_for(variant, work):
    text = open(SCENE).read().replace('file = "../geo/', f'file = "{ROOT}/geo/')
    for key, value in VARIANTS[variant].items():  # the scene's [numerics] key replaced, or added
        if re.search(rf"^{key} = .*$", text, flags=re.M):
            text = re.sub(rf"^{key} = .*$", f"{key} = {value}", text, flags=re.M)
        elif "[numerics]\n" in text:
            text = text.replace("[numerics]\n", f"[numerics]\n{key} = {value}\n")
        else:
            text += f"\n[numerics]\n{key} = {value}\n"
    path = os.path.join(work, f"{variant}.toml")
    open(path, "w").write(text)
    return path


def run(granfv, scene, sizes, out, threads, pin):
    cmd = ["taskset", "-c", "0"] if pin else []
    cmd += [granfv, "run", scene, "--out", out, "--quiet", "--threads", str(threads),
            "-setnumber", "size_far", str(sizes[0]), "-setnumber", "size_near", str(sizes[1])]
    log = subprocess.run(cmd, check=True, capture_output=True, text=True).stdout
    open(os.path.join(out, "summary.txt"), "w").write(log)
    return log


def wall_of(out):
    log = open(os.path.join(out, "summary.txt")).read()
    wall = float(re.search(r"wall ([\d.]+) s, mass", log).group(1))
    cells = int(re.search(r": \d+ steps, (\d+) cell-steps", log).group(1)) // int(re.search(r": (\d+) steps", log).group(1))
    return wall, cells


def series(out):
    pvd = [f for f in os.listdir(out) if f.endswith(".pvd")][0]
    entries = [(float(d.get("timestep")), d.get("file")) for d in ET.parse(os.path.join(out, pvd)).getroot().iter("DataSet")]
    return {t: os.path.join(out, min(entries, key=lambda e: abs(e[0] - t))[1]) for t in TIMES}


def front(c, h):
    wet = h > 1e-3
    return float(c[wet, 0].max()) if wet.any() else 0.0


def errors(run_vtu, ref_vtu):
    c, area, f = chute_compare.read(run_vtu)
    rc, rarea, rf = chute_compare.read(ref_vtu)
    h, rh = f["h"], rf["h"]
    href = plot_fields.average_onto(run_vtu, len(h), rc, rh, rarea)  # the reference onto the run's cells
    err = np.abs(h - href) * area
    l1 = float(err.sum() / np.sum(href * area))
    # off the obstacle: the cells with a vertex on it differ in their bed between the meshes
    # (the 2 mm ramps are not resolved by either), and their depths with it
    off = f["bed"] <= 1e-9
    l1_off = float(err[off].sum() / np.sum((href * area)[off]))
    return l1, l1_off, abs(front(c, h) - front(rc, rh))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--granfv", default=os.path.join(ROOT, "build", "granfv"))
    ap.add_argument("--work", default="/tmp/chute_chart")
    ap.add_argument("--reuse", action="store_true", help="keep runs already in --work")
    ap.add_argument("--sizes", nargs="+", default=["0.024,0.008", "0.017,0.0057", "0.012,0.004", "0.0085,0.0028"])
    ap.add_argument("--variants", nargs="+", default=["default", "order1"])
    a = ap.parse_args()
    os.makedirs(a.work, exist_ok=True)
    ref_out = os.path.join(a.work, "reference")
    if not (a.reuse and os.path.exists(os.path.join(ref_out, "summary.txt"))):
        print(f"reference: size_far {REFERENCE[0]}, size_near {REFERENCE[1]} (two threads)", flush=True)
        run(a.granfv, scene_for("default", a.work), REFERENCE, ref_out, 2, False)
    ref = series(ref_out)
    rows = []
    for variant in a.variants:
        scene = scene_for(variant, a.work)
        for s in a.sizes:
            sizes = tuple(float(x) for x in s.split(","))
            out = os.path.join(a.work, f"{variant}_{sizes[0]}")
            if not (a.reuse and os.path.exists(os.path.join(out, "summary.txt"))):
                run(a.granfv, scene, sizes, out, 1, True)
            wall, cells = wall_of(out)
            errs = [errors(v, ref[t]) for t, v in series(out).items()]
            l1, l1_off, fr = (float(np.mean([e[k] for e in errs])) for k in range(3))
            rows.append((variant, sizes[0], sizes[1], cells, wall, l1, l1_off, fr))
            print(f"{variant:9s} size_far {sizes[0]:<7g} {cells:7d} cells  wall {wall:7.2f} s  L1(h) {l1:.4e}  "
                  f"off the obstacle {l1_off:.4e}  front {fr * 1000:.2f} mm", flush=True)
    figs = os.path.join(ROOT, "docs", "figures", "accuracy")
    os.makedirs(figs, exist_ok=True)
    with open(os.path.join(figs, "chute_chart.csv"), "w") as f:
        f.write("variant,size_far,size_near,cells,wall_s,l1_h,l1_h_off_obstacle,front_error_m\n")
        for r in rows:
            f.write(",".join(str(x) for x in r) + "\n")
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(1, 2, figsize=(10, 4))
    for k, variant in enumerate(a.variants):
        rr = [r for r in rows if r[0] == variant]
        color = f"C{k}"
        ax[0].loglog([r[4] for r in rr], [r[5] for r in rr], "o--", color=color, label=f"{variant}, whole chute")
        ax[0].loglog([r[4] for r in rr], [r[6] for r in rr], "o-", color=color, label=f"{variant}, off the obstacle")
        ax[1].loglog([r[4] for r in rr], [1000 * r[7] for r in rr], "o-", color=color, label=variant)
    ax[0].set_xlabel("wall time, one core [s]")
    ax[0].set_ylabel("relative L1 of h against the 4x finer run")
    ax[1].set_xlabel("wall time, one core [s]")
    ax[1].set_ylabel("front error [mm]")
    for x in ax:
        x.grid(True, which="both", alpha=0.3)
        x.legend()
    fig.suptitle("chute_dam_dry: error against run time (mean over the paper's times)")
    fig.tight_layout()
    fig.savefig(os.path.join(figs, "chute_chart.png"), dpi=110)
    print("wrote docs/figures/accuracy/chute_chart.csv and chute_chart.png")


if __name__ == "__main__":
    main()
