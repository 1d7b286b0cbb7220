#!/usr/bin/python3
"""Draws a mesh's bed elevation and its triangles to PNG, so a user sees the obstacle before a
run: the whole chute, and a zoom on the obstacles (the nodes with b > 0) with the triangles.

Usage: tools/preview_mesh.py MESH.msh|GEO.geo -o preview.png [-setnumber NAME VALUE ...]
"""
import argparse

import gmsh
import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
import matplotlib.tri as mtri
import numpy as np


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("mesh")
    ap.add_argument("-o", "--output", required=True)
    ap.add_argument("-setnumber", nargs=2, action="append", default=[], metavar=("NAME", "VALUE"))
    a = ap.parse_args()
    gmsh.initialize(["preview"] + sum((["-setnumber", n, v] for n, v in a.setnumber), []), readConfigFiles=False)
    gmsh.option.setNumber("General.Terminal", 0)
    gmsh.open(a.mesh)
    if a.mesh.endswith(".geo"):
        gmsh.model.mesh.generate(2)
    tags, xyz, _ = gmsh.model.mesh.getNodes()
    index = {t: i for i, t in enumerate(tags)}
    xyz = xyz.reshape(-1, 3)
    _, elems = gmsh.model.mesh.getElementsByType(2)
    tris = np.array([index[t] for t in elems]).reshape(-1, 3)
    gmsh.finalize()
    tri = mtri.Triangulation(xyz[:, 0], xyz[:, 1], tris)
    bed = xyz[:, 2]
    fig, axes = plt.subplots(1, 2, figsize=(13, 4.5))
    m = axes[0].tripcolor(tri, bed, shading="gouraud", cmap="terrain")
    axes[0].set_title(f"bed elevation b [m]: {len(tris)} triangles")
    fig.colorbar(m, ax=axes[0], shrink=0.8)
    raised = bed > 0
    if raised.any():
        x0, x1 = xyz[raised, 0].min(), xyz[raised, 0].max()
        y0, y1 = xyz[raised, 1].min(), xyz[raised, 1].max()
        pad = 0.15 * max(x1 - x0, y1 - y0) + 0.01
        axes[1].tripcolor(tri, bed, shading="gouraud", cmap="terrain")
        axes[1].triplot(tri, color="k", linewidth=0.2)
        axes[1].set_xlim(x0 - pad, x1 + pad)
        axes[1].set_ylim(y0 - pad, y1 + pad)
        axes[1].set_title(f"the obstacles: b up to {bed.max():.3f} m")
    for ax in axes:
        ax.set_aspect("equal")
        ax.set_xlabel("x (downslope) [m]")
        ax.set_ylabel("y [m]")
    fig.tight_layout()
    fig.savefig(a.output, dpi=110)
    print("wrote", a.output)


if __name__ == "__main__":
    main()
