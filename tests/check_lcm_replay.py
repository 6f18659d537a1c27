#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""good-replay over a converted KITTI sequence gives the same objects as good-kitti on that sequence, and the
same log gives the same output bytes twice.

    check_lcm_replay.py BIN_DIR DATA_DIR [--seq 0001] [flags for both tools ...]

kitti2lcm (points included where the sequence has scans) -> good-replay -> lcm2kitti --calib, against
good-kitti --objects: the result lines and the provenance lines must be identical, byte for byte."""
import filecmp
import os
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "tools", "common"))
from shared_data import missing  # noqa: E402


# GOOD_EMULATOR: a command prefix for cross-built tools (e.g. "qemu-aarch64-static;-L;/"), as CMake's
# CMAKE_CROSSCOMPILING_EMULATOR list
# ('|' also separates, for ctest's ENVIRONMENT property, itself a ';' list)
EMU = [a for a in os.environ.get("GOOD_EMULATOR", "").replace("|", ";").split(";") if a]


def run(cmd):
    r = subprocess.run(EMU + cmd, capture_output=True, text=True)
    if r.returncode != 0:
        print(" ".join(cmd))
        print(r.stdout, r.stderr)
        sys.exit(1)
    return r.stderr


def main():
    bin_dir, data = sys.argv[1], sys.argv[2]
    rest = sys.argv[3:]
    seq = "0001"
    if rest[:1] == ["--seq"]:
        seq, rest = rest[1], rest[2:]
    root = os.path.join(data, "kitti_tracking")
    code = missing(root)
    if code is not None:
        return code
    t = lambda name: os.path.join(bin_dir, "tools", name)  # noqa: E731
    with tempfile.TemporaryDirectory() as d:
        j = lambda name: os.path.join(d, name)  # noqa: E731
        det = ["--det3d", "pointrcnn", "--det2d", "rrc"]
        print(run([t("kitti2lcm"), "--root", root, "--seq", seq, *det, "--out", j("in.lcmlog")]).strip())
        print(run([t("good-replay"), j("in.lcmlog"), j("out.lcmlog"), "--det3d", "pointrcnn", *rest]).strip())
        run([t("good-replay"), j("in.lcmlog"), j("out2.lcmlog"), "--det3d", "pointrcnn", "--quiet", *rest])
        run([t("lcm2kitti"), j("out.lcmlog"), j("replay.txt"), "--calib",
             os.path.join(root, "training", "calib", seq + ".txt"), "--objects", j("replay.obj")])
        run([t("good-kitti"), "--root", root, "--seq", seq, *det, "--out", j("kitti.txt"), "--objects",
             j("kitti.obj"), "--quiet", *rest])
        ok = True
        if not filecmp.cmp(j("out.lcmlog"), j("out2.lcmlog"), shallow=False):
            print("FAIL: two replays of the same log differ")
            ok = False
        for a, b in (("kitti.txt", "replay.txt"), ("kitti.obj", "replay.obj")):
            la, lb = open(j(a)).read().splitlines(), open(j(b)).read().splitlines()
            if la != lb:
                diff = next((i for i, (x, y) in enumerate(zip(la, lb)) if x != y), min(len(la), len(lb)))
                print(f"FAIL: {a} ({len(la)} lines) != {b} ({len(lb)} lines), first difference at line {diff + 1}")
                print("  good-kitti:", la[diff] if diff < len(la) else "<end>")
                print("  replay:    ", lb[diff] if diff < len(lb) else "<end>")
                ok = False
            else:
                print(f"{a} == {b}: {len(la)} lines")
        if not ok:
            return 1
    print(f"seq {seq}: good-replay == good-kitti, and deterministic")
    return 0


if __name__ == "__main__":
    sys.exit(main())
