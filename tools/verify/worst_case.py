#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Worst-case time and instruction count per frame over every development frame (docs/PERFORMANCE.md).

  tools/verify/worst_case.py --bin build/host-release --root ../shared/data/kitti_tracking
                      [--aarch64 build/aarch64] [--top 10] [--passes 5]

1. host, native: good-soak --worst (fuser + tracker of every frame, the minimum over the passes: the
   frame's own cost without the shared machine's noise, and the maximum);
2. host, valgrind --tool=callgrind: good-soak --callgrind, one dump per frame: the instructions (Ir)
   of the fuser + tracker calls of every frame, exact and repeatable;
3. aarch64 (optional): the cross-built good-soak --worst under qemu-user (emulated time: an order
   comparison between frames, not the time on an ARM board), and --callgrind under qemu-user with
   the plugin tools/verify/qemu_insn.c (compiled here with cc): the guest (aarch64) instructions per frame.
Each part prints its worst frames, with the frames with and without a LiDAR scan apart (KITTI has
full scans for 0001 frames 0-30 and reduced ones for every frame of 0000
and single frames of 0007 / 0009 / 0020 here), and the worst frame with a full 64-beam scan on its own
(native: with its ground and add stage times; with --aarch64: its aarch64 instructions)."""
import argparse
import glob
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time


def soak(cmd_prefix, exe, root, extra):
    cmd = cmd_prefix + [exe, "--root", root] + extra
    t0 = time.time()
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode != 0:
        print(" ".join(cmd))
        print(r.stdout[-3000:], r.stderr[-3000:])
        sys.exit(1)
    return r.stdout, time.time() - t0


def worst_table(out):
    i = out.index("worst-case frames:")
    return out[i:].strip()


def worst_of_kind(out, what="a full scan"):
    """(seq, frame, line) of good-soak's 'worst frame with ...' line, or None."""
    m = re.search(r"^worst frame with " + re.escape(what) + r" \S+: (\S+) (\d+), .*$", out, re.M)
    return (m[1], int(m[2]), m[0]) if m else None


def scan_kind(root, seq, frame):
    """"full" (velodyne/), "reduced" (velodyne_reduced/, the points inside the image) or "" (no scan)."""
    for kind, sub in (("full", "velodyne"), ("reduced", "velodyne_reduced")):
        if os.path.exists(os.path.join(root, "training", sub, seq, f"{frame:06d}.bin")):
            return kind
    return ""


def has_scan(root, seq, frame):
    return scan_kind(root, seq, frame) != ""


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--bin", required=True, help="host build (release: build/host-release)")
    ap.add_argument("--root", required=True)
    ap.add_argument("--aarch64", help="aarch64 build folder (build/aarch64)")
    ap.add_argument("--top", type=int, default=10)
    ap.add_argument("--passes", type=int, default=5)
    a = ap.parse_args()
    exe = os.path.join(a.bin, "tools", "good-soak")
    if not os.path.isdir(a.root):
        print(f"SKIPPED: {a.root} not found")
        return 77

    print(f"## 1. host, native ({a.passes} passes)\n")
    out, dt = soak([], exe, a.root, ["--passes", str(a.passes), "--worst", str(a.top), "--every", "1000"])
    print(worst_table(out), f"\n\n({dt:.0f} s)\n")
    full = worst_of_kind(out)
    if full:
        print(f"**{full[2]}** (issue 16 target: under 1.5 ms on this host)\n")
    out, dt = soak([], exe, a.root, ["--passes", str(a.passes), "--worst", str(a.top), "--every", "1000",
                                     "--no-scans"])
    print("without the LiDAR scans (every frame as the 4,516 dev frames without one are):\n")
    print(worst_table(out), f"\n\n({dt:.0f} s)\n")

    order = []
    print("## 2. host, callgrind (instructions of good_fuser_step + good_track_step per frame)\n")
    if shutil.which("valgrind") is None:
        print("valgrind not found: skipped")
    else:
        with tempfile.TemporaryDirectory() as d:
            cg = os.path.join(d, "cg.out")
            t0 = time.time()
            r = subprocess.run(["valgrind", "--tool=callgrind", "--collect-atstart=no", "--dump-instr=no",
                                f"--callgrind-out-file={cg}", exe, "--root", a.root, "--passes", "1",
                                "--every", "1000", "--callgrind"], capture_output=True, text=True)
            if r.returncode != 0:
                print(r.stdout[-2000:], r.stderr[-2000:])
                return 1
            rows = []
            order = []
            for f in sorted(glob.glob(cg + ".*"), key=lambda p: int(p.rsplit(".", 1)[1]) if p.rsplit(".", 1)[1].isdigit() else -1):
                label = ir = None
                with open(f) as fh:
                    for line in fh:
                        if line.startswith("desc: Trigger: Client Request: "):
                            label = line[len("desc: Trigger: Client Request: "):].strip()
                        elif line.startswith("summary: "):
                            ir = int(line.split()[1])
                            break
                m = re.fullmatch(r"(\S+) (\d+)", label or "")
                if m and ir is not None:
                    rows.append((ir, m[1], int(m[2])))
                    order.append((m[1], int(m[2])))
            dt = time.time() - t0
        rows.sort(reverse=True)
        total = sum(r[0] for r in rows)
        print(f"{len(rows)} frames, {total:,} instructions, mean {total / max(len(rows), 1):,.0f} per frame "
              f"({dt:.0f} s under valgrind)\n")
        for title, sel in (("all frames", rows),
                           ("frames with a full scan", [r for r in rows if scan_kind(a.root, r[1], r[2]) == "full"]),
                           ("frames without a scan", [r for r in rows if not has_scan(a.root, r[1], r[2])])):
            print(f"{title}:\n\n| rank | sequence | frame | instructions | scan |\n|---:|---|---:|---:|---|")
            for k, (ir, seq, fr) in enumerate(sel[:a.top]):
                print(f"| {k + 1} | {seq} | {fr} | {ir:,} | {scan_kind(a.root, seq, fr) or 'no'} |")
            print()

    if a.aarch64:
        print("## 3. aarch64 under qemu-user (emulated time)\n")
        ctest = open(os.path.join(a.aarch64, "tests", "CTestTestfile.cmake")).read()
        m = re.search(r'add_test\(\[=\[test_core\]=\] ((?:"[^"]*" )+)"[^"]*test_core"', ctest)
        emu = re.findall(r'"([^"]*)"', m[1]) if m else []
        exe_a = os.path.join(a.aarch64, "tools", "good-soak")
        out, dt = soak(emu, exe_a, a.root, ["--passes", "2", "--worst", str(a.top), "--every", "1000"])
        print(worst_table(out), f"\n\n({dt:.0f} s; emulator: {' '.join(emu[:3])} ...)\n")
        qemu = shutil.which(os.path.basename(emu[0]).replace("-static", "")) if emu else None
        if qemu is None or shutil.which("cc") is None:
            print("aarch64 instructions: no dynamic qemu-aarch64 or no cc: skipped")
            return 0
        with tempfile.TemporaryDirectory() as d:
            so, txt = os.path.join(d, "qemu-insn.so"), os.path.join(d, "insn.txt")
            subprocess.run(["cc", "-O2", "-shared", "-fPIC", "-fvisibility=hidden", "-o", so,
                            os.path.join(os.path.dirname(os.path.abspath(__file__)), "qemu_insn.c")], check=True)
            t0 = time.time()
            soak([qemu, "-plugin", f"{so},out={txt}"] + emu[1:], exe_a, a.root,
                 ["--passes", "1", "--every", "1000", "--callgrind"])
            counts = [int(x) for x in open(txt).read().split()]
            dt = time.time() - t0
        print(f"aarch64 instructions (qemu plugin tools/verify/qemu_insn.c), {len(counts)} frames, mean "
              f"{sum(counts) / max(len(counts), 1):,.0f} per frame ({dt:.0f} s):\n")
        if len(counts) != len(order):
            print(f"(frame order unknown: {len(order)} frames under callgrind)")
            return 1
        arows = sorted(zip(counts, [o[0] for o in order], [o[1] for o in order]), reverse=True)
        for title, sel in (("all frames", arows),
                           ("frames with a full scan", [r for r in arows if scan_kind(a.root, r[1], r[2]) == "full"]),
                           ("frames without a scan", [r for r in arows if not has_scan(a.root, r[1], r[2])])):
            print(f"{title}:\n\n| rank | sequence | frame | aarch64 instructions | scan |\n|---:|---|---:|---:|---|")
            for k, (ir, seq, fr) in enumerate(sel[:a.top]):
                print(f"| {k + 1} | {seq} | {fr} | {ir:,} | {scan_kind(a.root, seq, fr) or 'no'} |")
            print()
        if full:
            by_frame = {(seq, fr): ir for ir, seq, fr in arows}
            ir = by_frame.get((full[0], full[1]))
            if ir is not None:
                print(f"**aarch64 instructions of the worst full-scan frame on the host ({full[0]} frame {full[1]}): "
                      f"{ir:,}**\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
