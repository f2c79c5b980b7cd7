#!/usr/bin/env python3
"""Compare two channel dumps of bench_sim_calrun (or any file of records
name[64] + uint64 n + n doubles): per channel name, the number of samples
that differ and the largest difference relative to the channel's rms
(bit-identical shows as 0), and for the calibration's weighted residuals
(records "wres") the largest change in units of their noise.

    python3 bench/sim_calrun_compare.py A.bin B.bin
"""
import struct
import sys

import numpy as np


def records(path):
    with open(path, "rb") as f:
        buf = f.read()
    off, out = 0, []
    while off < len(buf):
        name = buf[off:off + 64].split(b"\0", 1)[0].decode()
        (n,) = struct.unpack_from("<Q", buf, off + 64)
        data = np.frombuffer(buf, dtype="<f8", count=n, offset=off + 72)
        out.append((name, data))
        off += 72 + 8 * n
    return out


def main():
    a, b = records(sys.argv[1]), records(sys.argv[2])
    if len(a) != len(b):
        print(f"different record counts {len(a)} vs {len(b)}")
        return 1
    worst, ndiff, total = {}, 0, 0
    for (na, da), (nb, db) in zip(a, b):
        if na != nb or len(da) != len(db):
            print(f"record {na} ({len(da)}) vs {nb} ({len(db)}): different shape")
            return 1
        total += len(da)
        d = np.abs(da - db)
        ndiff += int(np.count_nonzero(d))
        scale = max(float(np.sqrt(np.mean(da * da))), 1e-300)
        rel = float(d.max()) / scale if len(d) else 0.0
        worst[na] = max(worst.get(na, 0.0), rel)
    print(f"{len(a)} records, {total} samples, {ndiff} differ")
    wa = np.concatenate([d for n, d in a if n == "wres"] or [np.zeros(0)])
    wb = np.concatenate([d for n, d in b if n == "wres"] or [np.zeros(0)])
    if len(wa):
        dw = np.abs(wa - wb)
        print(f"weighted residuals (units of their noise sigma): {len(wa)}, largest change {dw.max():.3e}, "
              f"median {np.median(dw):.3e}; chi2 {np.sum(wa * wa):.6f} vs {np.sum(wb * wb):.6f}")
    for name, rel in sorted(worst.items(), key=lambda kv: -kv[1])[:12]:
        print(f"  {name:10s} max |diff| / rms {rel:.3e}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
