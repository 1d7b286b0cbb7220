#!/usr/bin/python3
"""Run by tests/mpi/test_mpi.sh: two checkpoints (src/io/checkpoint.cpp, GRANFVC4) hold the same
bytes, but that B's output list may name a distributed run's NAME_NNNN.pvtu where A's names
NAME_NNNN.vtu (its checksum then differs too). Exit 0 when they agree.
Usage: same_checkpoint.py A.ckpt B.ckpt"""
import struct
import sys


def parts(path):
    data = open(path, "rb").read()
    cells, cons, peaks = struct.unpack_from("<QQQ", data, 16)  # after the magic and the scene hash
    at = 8 + 10 * 8 + 8 * cells * (cons + peaks)  # the header (magic, hash, counts, time, outflow, counters), the cells
    (entries,) = struct.unpack_from("<Q", data, at)
    at += 8
    names = []
    for _ in range(entries):
        t, n = struct.unpack_from("<dQ", data, at)
        names.append((t, data[at + 16:at + 16 + n].decode()))
        at += 16 + n
    return data[:at - sum(16 + len(n) for _, n in names) - 8], names, data[at:]


body_a, names_a, sum_a = parts(sys.argv[1])
body_b, names_b, sum_b = parts(sys.argv[2])
same_names = len(names_a) == len(names_b) and all(
    ta == tb and (na == nb or na.removesuffix(".vtu") + ".pvtu" == nb) for (ta, na), (tb, nb) in zip(names_a, names_b))
if body_a != body_b:
    print("the checkpoints' states, counters or peaks differ")
if not same_names:
    print(f"the output lists differ: {names_a} and {names_b}")
if names_a == names_b and sum_a != sum_b:
    print("the checksums differ")
sys.exit(0 if body_a == body_b and same_names and (names_a != names_b or sum_a == sum_b) else 1)
