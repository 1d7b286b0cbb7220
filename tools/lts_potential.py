#!/usr/bin/python3
"""What local time stepping could save on a mesh (docs/accuracy.md, issue 16).

Usage: /usr/bin/python3 tools/lts_potential.py MESH.msh [MESH.msh ...]

granfv's step is the smallest cell's: cfl times the smaller inradius of each edge's cells over
the edge's wave speed. With local time stepping a cell of inradius r would step 2^k times the
finest step, k = floor(log2(r / r_min)) up to a largest level L; this prints, per mesh and L, the
cell updates per unit time against the global step's, from the inradii alone (equal wave speeds
everywhere, every cell wet, the level-neighbour constraint left out: a bound on the gain).
"""
import sys

import gmsh
import numpy as np


def inradii(path):
    gmsh.clear()
    gmsh.open(path)
    tags, coords, _ = gmsh.model.mesh.getNodes()
    xyz = np.zeros((int(tags.max()) + 1, 3))
    xyz[tags.astype(int)] = coords.reshape(-1, 3)
    types, _, nodes = gmsh.model.mesh.getElements(2)
    tri = nodes[list(types).index(2)].reshape(-1, 3).astype(int)
    p = xyz[tri][:, :, :2]  # the mesh plane (x, y); z is the bed
    sides = [np.linalg.norm(p[:, (i + 1) % 3] - p[:, i], axis=1) for i in range(3)]
    d1, d2 = p[:, 1] - p[:, 0], p[:, 2] - p[:, 0]
    area = 0.5 * np.abs(d1[:, 0] * d2[:, 1] - d2[:, 0] * d1[:, 1])
    return 2 * area / (sides[0] + sides[1] + sides[2])


def main():
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    gmsh.initialize()
    gmsh.option.setNumber("General.Terminal", 0)
    for path in sys.argv[1:]:
        r = inradii(path)
        level = np.floor(np.log2(r / r.min()))
        print(f"{path}: {len(r)} triangles, inradius {r.min() * 1e3:.3f} to {r.max() * 1e3:.2f} mm")
        for largest in (1, 2, 3, 6):
            work = np.sum(2.0 ** -level.clip(0, largest)) / len(r)
            print(f"  levels up to {largest}: {work:.3f} of the global step's cell updates")
    gmsh.finalize()


if __name__ == "__main__":
    main()
