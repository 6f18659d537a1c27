#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Fault injection in replay (issue 8): good-replay --check --fault SPEC over the bundled KITTI log, one run
per fault, and what each fault must (and must not) do.

    check_faults.py BIN_DIR LOG [--table]

Every run must pass good-replay's --check (every frame's accounting identities, every accepted 3D and 2D
message fused or counted, zero heap calls in ingest, assembly, fuser and tracker), with the tracker and
without it. Without the tracker (the fuser keeps no state from frame to frame), the frames outside each
fault's window must equal the fault-free run line for line, and the counters must say what happened inside
it. --table prints the markdown table of docs/RELIABILITY.md."""
import os
import re
import subprocess
import sys
import tempfile

EMU = [a for a in os.environ.get("GOOD_EMULATOR", "").replace("|", ";").split(";") if a]
FRAMES = 150  # the bundled log: KITTI 0001 frames 0-149 at 10 Hz

# spec, first frame of the window, end of the window (exclusive), expected counters (name: value or callable)
FAULTS = [
    ("drop-cam=0@3-6", 30, 60, {"timeout": 30, "cameras missing": 30, "late": 0}),
    ("drop-cam=all@3-6", 30, 60, {"timeout": 30, "cameras missing": 30}),
    ("drop-lidar@3-6", 30, 60, {"frames": 120, "unmatched 2D": 30}),
    ("late-2d=30@3-6", 0, 0, {"timeout": 0, "late": 0}),
    ("late-2d=200@3-6", 30, 60, {"late": 30, "timeout": 30}),
    ("reorder-2d@3-6", 30, 60, {"late": lambda v, c: v > 0 and v == c["cameras missing"]}),
    ("time-jump=5@7", 0, 0, {"resets": 0, "late": 0}),
    ("time-jump=-5@7", 70, 71, {"resets": 1, "late": 1, "timeout": 1}),
    ("time-jump=-0.5@7", 70, 75, {"resets": 0, "late": 10, "frames": 145}),
    ("calib-change=1@5", 50, FRAMES, {"changed": lambda v, c: v > 0}),
    ("calib-bad@5", 0, 0, {"refused": 1}),
    ("nan-frame@4", 40, 41, {"frames": 150}),
]


def run(cmd):
    r = subprocess.run(EMU + cmd, capture_output=True, text=True)
    return r.returncode, r.stderr


def counters(err):
    c = {}
    m = re.search(r"(\d+) events, (\d+) frames .*?, (\d+) objects", err)
    if m:
        c["frames"], c["objects"] = int(m[2]), int(m[3])
    m = re.search(r"ingest: (.*)", err)
    if m:
        names = "invalid|unknown channel|late|duplicate|out of order|unmatched 2D|overflow|timeout|cameras missing"
        for name, v in re.findall(r"(" + names + r"|points incomplete) (\d+)", m[1]):
            c[name] = int(v)
    m = re.search(r"calibrations refused (\d+)", err)
    c["refused"] = int(m[1]) if m else -1
    m = re.search(r"clock resets (\d+)", err)
    c["resets"] = int(m[1]) if m else -1
    m = re.search(r"heap calls in ingest, assembly, fuser and tracker (\d+)", err)
    c["heap"] = int(m[1]) if m else -1
    return c


def by_frame(path):
    frames = {}
    for line in open(path).read().splitlines():
        frames.setdefault(int(line.split()[0]), []).append(line)
    return frames


def main():
    if len(sys.argv) < 3:
        print(__doc__)
        return 2
    bindir, log = sys.argv[1], sys.argv[2]
    table = "--table" in sys.argv[3:]
    replay = os.path.join(bindir, "tools", "good-replay")
    l2k = os.path.join(bindir, "tools", "lcm2kitti")
    bad = 0
    rows = []
    with tempfile.TemporaryDirectory() as d:
        j = lambda n: os.path.join(d, n)  # noqa: E731
        rc, err = run([replay, log, j("base.lcmlog"), "--check", "--no-track"])
        if rc != 0:
            print("fault-free run failed --check:\n" + err)
            return 1
        run([l2k, j("base.lcmlog"), j("base.txt")])
        base = by_frame(j("base.txt"))
        base_c = counters(err)
        for spec, f0, f1, expect in FAULTS:
            problems = []
            rc_t, err_t = run([replay, log, j("t.lcmlog"), "--check", "--fault", spec])
            if rc_t != 0:
                problems.append("--check failed with the tracker")
            rc, err = run([replay, log, j("f.lcmlog"), "--check", "--no-track", "--fault", spec])
            if rc != 0:
                problems.append("--check failed without the tracker")
            run([l2k, j("f.lcmlog"), j("f.txt")])
            got = by_frame(j("f.txt"))
            c = counters(err)
            outside = [f for f in range(FRAMES) if not (f0 <= f < f1)]
            differ_out = [f for f in outside if got.get(f, []) != base.get(f, [])]
            changed = [f for f in range(f0, f1) if got.get(f, []) != base.get(f, [])]
            c["changed"] = len(changed)
            if differ_out:
                problems.append(f"{len(differ_out)} frames outside [{f0}, {f1}) differ from the fault-free run "
                                f"(first: {differ_out[0]})")
            for name, want in expect.items():
                v = c.get(name)
                ok = want(v, c) if callable(want) else v == want
                if not ok:
                    problems.append(f"{name} = {v}, expected {want if not callable(want) else 'see FAULTS'}")
            if c["heap"] != 0:
                problems.append(f"heap calls {c['heap']}")
            n_obj_win = sum(len(got.get(f, [])) for f in range(f0, f1))
            n_base_win = sum(len(base.get(f, [])) for f in range(f0, f1))
            status = "ok" if not problems else "FAILED: " + "; ".join(problems)
            print(f"{spec}: frames {c.get('frames')}, window [{f0}, {f1}): {len(changed)} frames changed, objects "
                  f"{n_obj_win} vs {n_base_win}; late {c.get('late')} timeout {c.get('timeout')} cameras missing "
                  f"{c.get('cameras missing')} unmatched 2D {c.get('unmatched 2D')} resets {c.get('resets')}: {status}")
            rows.append((spec, f0, f1, len(changed), n_obj_win, n_base_win, c))
            bad += bool(problems)
    if table:
        print("\n| fault | window (frames) | frames fused | frames changed | objects in window (fault-free) | "
              "late | timeout | cameras missing | unmatched 2D | clock resets | frames outside the window |")
        print("|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---|")
        for spec, f0, f1, nch, no, nb, c in rows:
            win = f"{f0}-{f1 - 1}" if f1 > f0 else "none"
            print(f"| `{spec}` | {win} | {c.get('frames')} | {nch} | {no} ({nb}) | {c.get('late')} | "
                  f"{c.get('timeout')} | {c.get('cameras missing')} | {c.get('unmatched 2D')} | {c.get('resets')} | "
                  f"identical |")
    print(f"{len(FAULTS) - bad} of {len(FAULTS)} faults behave as documented (fault-free run: {base_c.get('frames')} "
          f"frames, {base_c.get('objects')} objects)")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
