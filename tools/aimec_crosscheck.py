#!/usr/bin/python3
"""granfv aimec against AvaFrame's own AIMEC functions (ana3AIMEC/aimecTools.py) on one case:
the com1DFA reference against a copy of it shifted by (DX, DY) DEM cells, both tools on the same
files. Prints AvaFrame's figures; then runs granfv aimec, which prints its own.

Usage: tools/aimec_crosscheck.py CASE ANGLE DX DY [GRANFV]
  e.g. tools/aimec_crosscheck.py avaWog 20 -4 3
AVAFRAME_SRC: an AvaFrame tree with its Cython extensions built, as
../shared/peers/avaframe/run_com1dfa.sh leaves it under $WORK/src (the default here);
AVAFRAME_PEER: that peer folder (its tools/ hold the Shapely shim and stubs).
"""
import configparser
import os
import pathlib
import subprocess
import sys
import tempfile

import numpy as np

root = pathlib.Path(__file__).resolve().parent.parent
peer = pathlib.Path(os.environ.get("AVAFRAME_PEER", root.parent / "shared/peers/avaframe"))
src = pathlib.Path(os.environ.get("AVAFRAME_SRC", pathlib.Path(os.environ.get("TMPDIR", "/tmp")) / "avaframe_peer/src"))
sys.path[:0] = [str(peer / "tools"), str(peer / "tools/stubs"), str(src)]
import shapely2_compat  # noqa: E402,F401  (Debian's Shapely 1.8 with the 2.0 names AvaFrame imports)
from avaframe.ana3AIMEC import aimecTools  # noqa: E402
import avaframe.in2Trans.rasterUtils as raster_io  # noqa: E402

case, angle, dx, dy = sys.argv[1], float(sys.argv[2]), int(sys.argv[3]), int(sys.argv[4])
granfv = sys.argv[5] if len(sys.argv) > 5 else str(root / "build/granfv")
inputs = root / "data/terrain" / case / "Inputs"
reference = str(next((root / "data/terrain" / case / "benchmark").glob("*_ppr.asc")))[: -len("_ppr.asc")]
work = pathlib.Path(tempfile.mkdtemp())
shifted = str(work / "shifted")
for t in ("ppr", "pft", "pfv"):
    lines = open(f"{reference}_{t}.asc").read().split("\n")
    data = np.roll(np.roll(np.loadtxt(lines[6:]), dx, axis=1), dy, axis=0)
    with open(f"{shifted}_{t}.asc", "w") as f:
        f.write("\n".join(lines[:6]) + "\n")
        np.savetxt(f, data, fmt="%.6f")

cfg = configparser.ConfigParser()
cfg.read(root / "data/terrain/avaframe-config/ana3AIMECCfg.ini")
setup = cfg["AIMECSETUP"]
setup["startOfRunoutAreaAngle"] = str(angle)
path_dict = {"profileLayer": next((inputs / "LINES").glob("*aimec*.shp")),
             "splitPointSource": next((inputs / "POINTS").glob("*.shp")), "projectName": case}
dem = raster_io.readRaster(next(inputs.glob("*.asc")))
ref_ppr = raster_io.readRaster(pathlib.Path(reference + "_ppr.asc"))
grid = aimecTools.makeDomainTransfo(path_dict, dem, ref_ppr["header"]["cellsize"], setup)
start = grid["indStartOfRunout"]
masks = {}
print(f"AvaFrame AIMEC: {len(grid['s'])} sections x {len(grid['l'])} columns; runout area from "
      f"s = {grid['s'][start]:.1f} m ({grid['startOfRunoutAreaAngle']:.1f} deg)")
for name, prefix in (("reference", reference), ("simulation", shifted)):
    row = []
    for t in ("ppr", "pft", "pfv"):
        v = aimecTools.transform(raster_io.readRaster(pathlib.Path(f"{prefix}_{t}.asc")), t, grid, "bilinear")
        top, cross_max, _ = aimecTools.getMaxMeanValues(v, grid["rasterArea"])
        if t == "ppr":
            above = np.nonzero(cross_max > 1.0)[0]
            row.append(f"runout s {grid['s'][above.max()]:.1f} m")
            masks[name] = np.nan_to_num(v) > 1.0
        row.append(f"{t} max {top:.4g}")
    print(f"  {name}: " + ", ".join(row))
area, ref, sim = grid["rasterArea"][start:], masks["reference"][start:], masks["simulation"][start:]
affected = area[ref].sum()
print(f"  runout area, ppr > 1 kPa: reference {affected:.0f} m2; true positive {area[ref & sim].sum() / affected:.3f}, "
      f"false positive {area[~ref & sim].sum() / affected:.3f}, false negative {area[ref & ~sim].sum() / affected:.3f}")
sys.stdout.flush()
split = [] if not (inputs / "POINTS").is_dir() else ["--split", str(next((inputs / "POINTS").glob("*.shp")))]
subprocess.run([granfv, "aimec", "--dem", str(next(inputs.glob("*.asc"))), "--path", str(path_dict["profileLayer"]),
                *split, "--runout-angle", str(angle), "--reference", reference, "--simulation", shifted], check=True)
