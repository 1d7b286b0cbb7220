#!/usr/bin/python3
"""A communication model of a distributed granfv step (docs/distributed.md), from a partition
table that `granfv partition MESH -n 2 4 ... > table.txt` prints.

Per SSP-RK2 step (two stages) each rank would exchange, per stage, the cell records (primitives
and surface: 4 doubles, 32 bytes for the dry model) of its depth-2 halo and the draining factors
(8 bytes) of its depth-1 halo, one message per neighbouring rank each, and the whole run one
global minimum of the time step per step. With the latency alpha and bandwidth beta of a
cluster's network and the measured compute per cell-step, the step's time per rank is
    compute = cells / P * imbalance * ns_per_cell_step   (the largest rank's share)
    comm    = 2 * (2 * neighbours * alpha + (halo2 * 32 + halo1 * 8) / P / beta) + log2(P) * alpha
and the parallel efficiency compute / (compute + comm) without overlap; with the exchanges
overlapped by interior work the bound is compute / max(compute, comm).

--as-built models the step as granfv takes it instead: per stage one exchange of the conserved
states (24 bytes, the dry model) of a 3 + 3 S = 9-ring halo (about 4.5 times the depth-2 halo's
cells), one message per neighbouring rank, and per step 6 collectives (--collectives) of log2(P) latencies each
(the step's minimum, one reduction per stage for its outflow and failures, one for the step's
checks, the root's gather of the step's records and its broadcast of the diagnostics' status):
    comm = 2 * (neighbours * alpha + 4.5 * halo2 * 24 / P / beta) + 6 * log2(P) * alpha
The later stage's exchange overlaps the reconstruction of the cells that read no received
state: hidden up to reconstruct_share / 2 * compute (the reconstruction's share of a step,
measured by `granfv bench`: 0.47 for the dry model) times the share of the rank's cells beyond
the halo's first ring.

Usage: /usr/bin/python3 tools/distributed_model.py TABLE [--ns 130] [--alpha 2e-6] [--beta 1e10] [--as-built]
"""
import argparse
import csv
import math


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("table")
    ap.add_argument("--ns", type=float, default=130.0, help="compute per cell-step, ns (granfv bench, one core)")
    ap.add_argument("--alpha", type=float, default=2e-6, help="latency per message, s")
    ap.add_argument("--beta", type=float, default=1e10, help="bandwidth, bytes per s")
    ap.add_argument("--as-built", action="store_true", help="the step as granfv takes it (above)")
    ap.add_argument("--collectives", type=int, default=6, help="--as-built: collectives per step")
    ap.add_argument("--reconstruct-share", type=float, default=0.47, help="the reconstruction's share of a step")
    a = ap.parse_args()
    with open(a.table) as f:
        lines = f.read().splitlines()
    cells = int(lines[0].split(": ")[1].split(" cells")[0])
    rows = list(csv.DictReader(lines[1:]))
    print(f"{cells} cells; {a.ns:g} ns per cell-step; alpha {a.alpha * 1e6:g} us, beta {a.beta / 1e9:g} GB/s")
    if a.as_built:
        print("| ranks | cells per rank | messages per step | collectives per step | bytes per step per rank | compute [ms] | comm [ms] | efficiency | overlapped |")
    else:
        print("| ranks | cells per rank | halo (depth 2) per rank | messages per step | bytes per step per rank | compute [ms] | comm [ms] | efficiency | overlapped |")
    print("|---|---|---|---|---|---|---|---|---|")
    for r in rows:
        p = int(r["parts"])
        halo1, halo2, nb = int(r["halo_depth1"]), int(r["halo_depth2"]), int(r["most_neighbours"])
        compute = cells / p * float(r["imbalance"]) * a.ns * 1e-9
        if a.as_built:
            stage_bytes = 4.5 * halo2 * 24 / p
            exchange = nb * a.alpha + stage_bytes / a.beta
            comm = 2 * exchange + a.collectives * math.log2(p) * a.alpha
            interior = max(0.0, 1.0 - halo1 / cells)  # the cells beyond a part's first ring, roughly
            hidden = min(exchange, a.reconstruct_share / 2 * compute * interior)
            print(f"| {p} | {cells // p} | {2 * nb} | {a.collectives} | {2 * stage_bytes:.3g} | {compute * 1e3:.3g} | "
                  f"{comm * 1e3:.3g} | {compute / (compute + comm):.3f} | {compute / (compute + comm - hidden):.3f} |")
        else:
            nbytes = 2 * (halo2 * 32 + halo1 * 8) / p
            comm = 2 * 2 * nb * a.alpha + nbytes / a.beta + math.log2(p) * a.alpha
            print(f"| {p} | {cells // p} | {halo2 // p} | {4 * nb} | {nbytes:.3g} | {compute * 1e3:.3g} | {comm * 1e3:.3g} | "
                  f"{compute / (compute + comm):.3f} | {compute / max(compute, comm):.3f} |")

if __name__ == "__main__":
    main()
