#!/usr/bin/env python3
"""Writes the seed corpus of fuzz.cal_memo (tests/cluster/fuzz_cal_memo.c):
memo files for 2 parameters, runs of 3 and 1 residuals, the fuzz target's
fingerprint; valid ones and near misses. Run from this folder."""
import struct

FP = 0x5eed5eed12345678
NR = [3, 1]


def header(count, np=2, nruns=2, fp=FP, order=0x01020304):
    return b"SRCMEMO1" + struct.pack("<IIII", order, np, nruns, 0) + struct.pack("<QQ", fp, count)


def entry(run, ok, x, r):
    return struct.pack("<II", run, ok) + struct.pack("<%dd" % (2 + len(r)), *x, *r)


e0 = entry(0, 1, [1.0, 0.06], [0.5, -1.25, 3.0])
e1 = entry(1, 0, [1.1, 0.05], [1e4])
files = {
    "empty_ok": header(0),
    "two_entries": header(2) + e0 + e1,
    "same_key_twice": header(2) + e0 + e0,
    "short_entry": header(2) + e0 + e1[:-3],
    "trailing": header(1) + e0 + b"x",
    "bad_run": header(1) + entry(5, 1, [1, 2], [1, 2, 3]),
    "bad_ok": header(1) + entry(0, 7, [1, 2], [1, 2, 3]),
    "other_fp": header(0, fp=1),
    "other_np": header(0, np=3),
    "huge_count": header(2 ** 63) + e0,
    "not_memo": b"hello",
}
for name, data in files.items():
    open(name, "wb").write(data)
