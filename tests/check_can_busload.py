#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Bus load from the DBC files (cantools: message lengths, the messages of a frame), printed and compared
with what good-bench-can computes from the C layout (good_can_frame_bits): they must agree.

    check_can_busload.py GOOD_BENCH_CAN [--objects 64] [--hz 10]
Classic: 47 + 8 len bits per 11-bit data frame (IFS included) + worst-case stuffing floor((34 + 8 len - 1) / 4).
CAN FD (ISO 11898-1:2015, BRS): 17 arbitration + 13 (CRC delimiter, ACK, EOF, IFS) bits at the nominal rate
(+ 3 stuff bits worst case); ESI, DLC, data, stuff count, CRC-17/21 and its fixed stuff bits at the data rate
(+ floor((5 + 8 len) / 4) worst case).
"""
import argparse
import math
import os
import re
import subprocess
import sys

import cantools

DBC = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "lib", "io_can")


def classic_bits(length, worst):
    return 47 + 8 * length + ((34 + 8 * length - 1) // 4 if worst else 0)


def fd_bits(length, worst):
    crc = 17 if length <= 16 else 21
    nom = 17 + 13 + ((17 - 1) // 4 if worst else 0)
    dat = 1 + 4 + 8 * length + 4 + crc + (4 + crc + 3) // 4 + ((5 + 8 * length) // 4 if worst else 0)
    return nom, dat


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("bench")
    ap.add_argument("--objects", type=int, default=64)
    ap.add_argument("--hz", type=float, default=10.0)
    a = ap.parse_args()
    n = a.objects
    c = {m.name: m.length for m in cantools.database.load_file(os.path.join(DBC, "good_objects_classic.dbc")).messages}
    f = {m.name: m.length for m in cantools.database.load_file(os.path.join(DBC, "good_objects_fd.dbc")).messages}
    want = []
    for worst in (False, True):
        want.append(classic_bits(c["GoodHeader"], worst) +
                    n * sum(classic_bits(c[k], worst) for k in ("GoodObjectA", "GoodObjectB", "GoodObjectC")))
    for worst in (False, True):
        h, o, k = fd_bits(f["GoodHeader"], worst), fd_bits(f["GoodObjectsFD"], worst), math.ceil(n / 3)
        want.append((h[0] + k * o[0], h[1] + k * o[1]))
    print(f"from the DBC, {n} objects at {a.hz:g} Hz:")
    print(f"  classic 500 kbit/s: {want[0]}..{want[1]} bits/frame, "
          f"{100 * want[0] * a.hz / 500e3:.1f} .. {100 * want[1] * a.hz / 500e3:.1f} %")
    for nom_rate in (500e3, 2e6):
        lo = 100 * a.hz * (want[2][0] / nom_rate + want[2][1] / 2e6)
        hi = 100 * a.hz * (want[3][0] / nom_rate + want[3][1] / 2e6)
        print(f"  CAN FD {nom_rate / 1e3:.0f} kbit/s arbitration + 2 Mbit/s data: "
              f"{want[2][0]}+{want[2][1]}..{want[3][0]}+{want[3][1]} bits/frame, {lo:.1f} .. {hi:.1f} %")
    out = subprocess.run([a.bench, "--frames", "10", "--objects", str(n), "--hz", str(a.hz)], check=True,
                         capture_output=True, text=True).stdout
    m1 = re.search(r"classic +500 kbit/s: (\d+)\.\.(\d+) bits", out)
    m2 = re.search(r"CAN FD +500 kbit/s arbitration \+ 2 Mbit/s data: (\d+)\+(\d+)\.\.(\d+)\+(\d+) bits", out)
    got = [int(m1.group(1)), int(m1.group(2)), (int(m2.group(1)), int(m2.group(2))),
           (int(m2.group(3)), int(m2.group(4)))]
    if got != want:
        print(f"FAIL: good-bench-can (C layout) gives {got}, the DBC {want}")
        return 1
    print("good-bench-can (C layout) agrees with the DBC")
    return 0


if __name__ == "__main__":
    sys.exit(main())
