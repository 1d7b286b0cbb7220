#!/usr/bin/python3
"""Plan-view maps of a granfv VTU time series: one panel per chosen time, one cell field.

Usage: tools/plot_fields.py OUT/scene.pvd --field h --times 0.13 0.397 0.663 0.93 1.197 1.464 -o fig.png
Reads the .pvd, picks the output nearest each time, draws the field on the triangles (plan view:
the points' first two coordinates), with the bed contour (obstacle outline) on top.
"""
import argparse
import os
import xml.etree.ElementTree as ET

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
import matplotlib.tri as mtri
import numpy as np
from vtk.util.numpy_support import vtk_to_numpy
import vtk


def read(path):
    r = vtk.vtkXMLUnstructuredGridReader()
    r.SetFileName(path)
    r.Update()
    g = r.GetOutput()
    pts = vtk_to_numpy(g.GetPoints().GetData())
    cells = vtk_to_numpy(g.GetCells().GetConnectivityArray()).reshape(-1, 3)
    cd = g.GetCellData()
    fields = {cd.GetArrayName(i): vtk_to_numpy(cd.GetArray(i)) for i in range(cd.GetNumberOfArrays())}
    bed = vtk_to_numpy(g.GetPointData().GetArray("bed"))
    return pts, cells, fields, bed


def flat_grid(path):
    """The VTU's triangles projected onto the plane z = 0 (a chute's physical frame bends in the
    X-Z plane with X increasing, a terrain's is a plan: the projection is one to one)."""
    r = vtk.vtkXMLUnstructuredGridReader()
    r.SetFileName(path)
    r.Update()
    g = r.GetOutput()
    points = g.GetPoints()
    for i in range(points.GetNumberOfPoints()):
        x, y, _ = points.GetPoint(i)
        points.SetPoint(i, x, y, 0.0)
    return g


def average_onto(path, n_cells, centroids, values, areas):
    """Cells of another mesh (their centroids' x, y, a value and an area each) averaged onto the
    n_cells cells of the VTU at path, area-weighted by the cell that holds each centroid; 0 where
    none falls."""
    locator = vtk.vtkCellLocator()
    locator.SetDataSet(flat_grid(path))
    locator.BuildLocator()
    owner = np.array([locator.FindCell((p[0], p[1], 0.0)) for p in centroids])
    inside = owner >= 0
    mass = np.bincount(owner[inside], weights=(values * areas)[inside], minlength=n_cells)
    cover = np.bincount(owner[inside], weights=areas[inside], minlength=n_cells)
    return np.where(cover > 0, mass / np.maximum(cover, 1e-300), 0.0)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("pvd")
    ap.add_argument("--field", default="h")
    ap.add_argument("--times", type=float, nargs="+", default=[0.13, 0.397, 0.663, 0.93, 1.197, 1.464])
    ap.add_argument("--vmax", type=float, default=None)
    ap.add_argument("-o", "--output", required=True)
    a = ap.parse_args()
    root = ET.parse(a.pvd).getroot()
    entries = [(float(d.get("timestep")), d.get("file")) for d in root.iter("DataSet")]
    base = os.path.dirname(a.pvd)
    n = len(a.times)
    cols = min(3, n)
    rows = (n + cols - 1) // cols
    fig, axes = plt.subplots(rows, cols, figsize=(5 * cols, 3.2 * rows), squeeze=False)
    for ax, t in zip(axes.flat, a.times):
        tt, f = min(entries, key=lambda e: abs(e[0] - t))
        pts, cells, fields, bed = read(os.path.join(base, f))
        tri = mtri.Triangulation(pts[:, 0], pts[:, 1], cells)
        v = fields[a.field]
        if v.ndim > 1:
            v = np.linalg.norm(v, axis=1)
        m = ax.tripcolor(tri, facecolors=v, cmap="viridis", vmin=0, vmax=a.vmax)
        if bed.max() > 0:
            ax.tricontour(tri, bed, levels=[0.5 * bed.max()], colors="w", linewidths=0.6)
        ax.set_title(f"{a.field} at t = {tt:.3f} s")
        ax.set_aspect("equal")
        ax.set_xlabel("X [m]")
        ax.set_ylabel("y [m]")
        fig.colorbar(m, ax=ax, shrink=0.8)
    for ax in list(axes.flat)[n:]:
        ax.axis("off")
    fig.tight_layout()
    fig.savefig(a.output, dpi=110)
    print("wrote", a.output)


if __name__ == "__main__":
    main()
