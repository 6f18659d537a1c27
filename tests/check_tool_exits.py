#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Every tool's command line and input checks (issue 15; docs/tools.md "Exit codes").

    check_tool_exits.py BIN_DIR SRC_DIR [DATA_DIR]

For each built tool: --help and --version print on stdout and exit 0; an unknown flag and a bad number
(`2x`) exit 2 with a message naming the flag or the value; an empty, a truncated and a random input file
(where the tool takes one) exit 1 with a message naming the file and how much of it was read (bytes,
events, lines, detections). Tools that are not built (no LCM, no nuScenes library) are listed and left out.
With DATA_DIR/kitti_tracking: good-kitti on a copy of one sequence without seqmaps/ (the frame count from
the labels, then from the detections) writes the same bytes as with the seqmap (without it: skipped, or
a failure under GOOD_NO_SKIP)."""
import filecmp
import os
import random
import re
import shutil
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "tools", "common"))
from shared_data import missing  # noqa: E402

# what a message about an input says it read
def header_version():
    """GOOD_VERSION_STRING of include/good/good_types.h (the library the tools print at run time)."""
    path = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "include", "good", "good_types.h")
    with open(path, encoding="utf-8") as f:
        m = re.search(r'#define GOOD_VERSION_STRING "(\d+\.\d+\.\d+)"', f.read())
    if m is None:
        sys.exit(f"check_tool_exits: no GOOD_VERSION_STRING in {path}")
    return m.group(1)


VERSION = header_version()
AMOUNT = re.compile(r"\b(bytes?|events?|lines?|detections?|points?|pairs?)\b")
FAILS = []
N_CASES = [0]


def run(cmd, stdin=b""):
    """(exit code, stdout, stderr); a tool still running after 60 s (e.g. good-node waiting on the bus for a
    flag it did not refuse) is stopped: exit code None."""
    try:
        r = subprocess.run(cmd, input=stdin, capture_output=True, timeout=60)
    except subprocess.TimeoutExpired:
        return None, "", f"timed out: {' '.join(cmd)}"
    return r.returncode, r.stdout.decode("utf-8", "replace"), r.stderr.decode("utf-8", "replace")


def check(name, ok, what, out=""):
    N_CASES[0] += 1
    if not ok:
        FAILS.append(f"{name}: {what}")
        print(f"FAIL {name}: {what}\n    {out.strip()[:400]}")


def std_flags(tool, exe, prefix=()):
    for flag in ("--help", "--version"):
        rc, out, err = run([exe, *prefix, flag])
        check(tool, rc == 0 and out.strip() != "", f"{flag}: exit {rc}, expected 0 with text on stdout", err)
    rc, out, _ = run([exe, "--version"])
    check(tool, out == f"{tool} (good) {VERSION}\n",
          f"--version prints {out!r}, expected '{tool} (good) {VERSION}' (GOOD_VERSION_STRING)")
    rc, out, _ = run([exe, "--help"])
    check(tool, "usage" in out, "--help: no usage on stdout", out)


def usage_error(tool, cmd, needle, what):
    rc, out, err = run(cmd)
    check(tool, rc == 2 and needle in err, f"{what}: exit {rc}, expected 2 and '{needle}' in the message",
          err or out)


def bad_input(tool, cmd, path, what, stdin=b""):
    rc, out, err = run(cmd, stdin)
    name = os.path.basename(path) if path else ""
    check(tool, rc == 1, f"{what}: exit {rc}, expected 1", err or out)
    if rc == 1:
        check(tool, name in err and AMOUNT.search(err) is not None,
              f"{what}: the message does not name {name or 'the input'} and how much was read", err)


def files(d, good, stem):
    """An empty, a truncated (half of `good`, cut inside a record) and a random file: [(what, path)]."""
    rnd = random.Random(15)
    out = []
    for what, data in (("empty", b""), ("truncated", good[: len(good) // 2 + 3]),
                       ("random", bytes(rnd.randrange(256) for _ in range(4099)))):
        p = os.path.join(d, f"{stem}_{what}")
        with open(p, "wb") as f:
            f.write(data)
        out.append((what, p))
    return out


def kitti_tree(d, src, name, det_bytes=None, calib_bytes=None):
    """A copy of examples/data/kitti_0001 (sequence 0001: calibration, labels, RRC 2D detections, one scan)
    with the Car RRC file or the calibration replaced."""
    root = os.path.join(d, name)
    shutil.copytree(os.path.join(src, "examples", "data", "kitti_0001"), root,
                    ignore=shutil.ignore_patterns("*.lcmlog"))
    # the excerpt bundles no 3D detection files; good-kitti wants the detector's folder (an empty one: no 3D
    # detections in any frame), so that the check reaches the file under test
    os.makedirs(os.path.join(root, "detections", "pointrcnn"), exist_ok=True)
    if det_bytes is not None:
        with open(os.path.join(root, "detections", "rrc", "Car", "0001.txt"), "wb") as f:
            f.write(det_bytes)
    if calib_bytes is not None:
        with open(os.path.join(root, "training", "calib", "0001.txt"), "wb") as f:
            f.write(calib_bytes)
    return root


def kitti_cases(d, src):
    """[(what, root, the bad file)] for the KITTI tree readers: an empty calibration, a truncated and a
    random detection file."""
    car = open(os.path.join(src, "examples", "data", "kitti_0001", "detections", "rrc", "Car", "0001.txt"),
               "rb").read()
    rnd = random.Random(16)
    cases = []
    r = kitti_tree(d, src, "empty_calib", calib_bytes=b"")
    cases.append(("empty calibration", r, os.path.join(r, "training", "calib", "0001.txt")))
    r = kitti_tree(d, src, "trunc_det", det_bytes=car[: len(car) // 2 + 3])
    cases.append(("truncated detections", r, os.path.join(r, "detections", "rrc", "Car", "0001.txt")))
    r = kitti_tree(d, src, "rand_det", det_bytes=bytes(rnd.randrange(256) for _ in range(4099)))
    cases.append(("random detections", r, os.path.join(r, "detections", "rrc", "Car", "0001.txt")))
    return cases


def scene_text():
    """A small good-multicam scene: two cameras and three boxes (the format of nuscenes_scene.py)."""
    lines = []
    for name, yaw in (("CAM_FRONT", 0.0), ("CAM_BACK", 3.14159)):
        P = "1266 0 816 0 0 1266 491 0 0 0 1 0"
        R = "0 -1 0 0 0 -1 1 0 0" if yaw == 0.0 else "0 1 0 0 0 -1 -1 0 0"
        lines.append(f"camera {name} {P} {R} 0 0 0 1600 900")
    for i, (x, y) in enumerate(((10, 0), (20, 3), (-12, 1))):
        lines.append(f"box {i} 0 {x} {y} -0.8 4.2 1.8 1.6 0.1")
    return ("\n".join(lines) + "\n").encode()


def oxts_cases(exe, d, src):
    """good-kitti --oxts on the bundled sequence with a made-up oxts file (the KITTI trees here have none): with
    --oxts auto a pose per frame in --stats and --poses-out (the IMU moving 1e-5 degrees of longitude per
    frame: 0.73 m at 49 degrees north, so every step is 0.73 m long), a short file (the rest in the sensor frame, said), a
    missing one (exit 1), a calibration without Tr_imu_to_velo (exit 1); the default (none) and --oxts auto
    without an oxts file: 0 poses."""
    root = kitti_tree(d, src, "oxts_root")
    os.makedirs(os.path.join(root, "training", "oxts"))
    oxts = os.path.join(root, "training", "oxts", "0001.txt")
    with open(oxts, "w") as f:
        for i in range(200):
            f.write(f"49.011 {8.4233 + i * 1e-5:.9f} 112.9 0.02 -0.01 1.2" + " 0" * 24 + "\n")
    base = [exe, "--root", root, "--seq", "0001", "--det3d", "pointrcnn", "--det2d", "rrc", "--out",
            os.path.join(d, "ox.txt"), "--stats", os.path.join(d, "ox.stats")]

    def poses(extra):
        rc, _, err = run(base + extra)
        st = open(os.path.join(d, "ox.stats")).read() if rc == 0 else ""
        m, fr = re.search(r"^poses (\d+)", st, re.M), re.search(r"^frames (\d+)", st, re.M)
        return rc, err, int(m.group(1)) if m else None, int(fr.group(1)) if fr else None

    pf = os.path.join(d, "ox.poses")
    rc, err, n, _ = poses([])
    check("good-kitti", rc == 0 and n == 0, f"oxts present, no --oxts (default none): exit {rc}, poses {n}", err)
    rc, err, n, frames = poses(["--oxts", "auto", "--poses-out", pf])
    steps = []
    if rc == 0:
        t = [[float(x) for x in ln.split()[10:13]] for ln in open(pf)]
        steps = [((b[0] - a[0]) ** 2 + (b[1] - a[1]) ** 2 + (b[2] - a[2]) ** 2) ** 0.5 for a, b in zip(t, t[1:])]
    check("good-kitti", rc == 0 and n == frames and frames == 150 and len(steps) == 149 and
          all(abs(x - 0.7297) < 0.002 for x in steps), f"--oxts auto: exit {rc}, poses {n} of {frames} frames, "
          f"steps {min(steps) if steps else None}..{max(steps) if steps else None} m (0.7297 expected)", err)
    short = os.path.join(d, "oxts_short.txt")
    with open(short, "w") as f:
        f.writelines(open(oxts).readlines()[:10] + ["49.011 8.4 112\n"])
    rc, err, n, _ = poses(["--oxts", short])
    check("good-kitti", rc == 0 and n == 10 and short in err and "sensor frame" in err,
          f"a short oxts file: exit {rc}, poses {n} (10 expected), the file and the fallback named on stderr", err)
    rc, _, err = run(base + ["--oxts", os.path.join(d, "no_such_oxts.txt")])
    check("good-kitti", rc == 1 and "no_such_oxts.txt" in err, f"a missing --oxts file: exit {rc}, expected 1 and "
          "the file named", err)
    calib = os.path.join(root, "training", "calib", "0001.txt")
    lines = open(calib).read().splitlines(True)
    with open(calib, "w") as f:
        f.writelines(ln for ln in lines if not ln.startswith("Tr_imu"))
    rc, _, err = run(base + ["--oxts", "auto"])
    check("good-kitti", rc == 1 and "Tr_imu_to_velo" in err and "0001.txt" in err,
          f"oxts without Tr_imu_to_velo in the calibration: exit {rc}, expected 1 and the key named", err)
    os.remove(oxts)
    rc, err, n, _ = poses(["--oxts", "auto"])
    check("good-kitti", rc == 0 and n == 0, f"--oxts auto without an oxts file: exit {rc}, poses {n}", err)


def main():
    bin_dir, src = sys.argv[1], sys.argv[2]
    data = sys.argv[3] if len(sys.argv) > 3 else None
    tools = {}
    for name in ("good-kitti", "good-replay", "good-nusc", "good-multicam", "good-ground", "good-iou",
                 "kitti2lcm", "lcm2kitti", "good-bench-iou", "good-bench-track", "good-bench-fusion",
                 "good-bench-add", "good-bench-can", "good-soak", "good-memreport"):
        p = os.path.join(bin_dir, "tools", name)
        if os.path.exists(p):
            tools[name] = p
    node = os.path.join(bin_dir, "examples", "good-node")
    if os.path.exists(node):
        tools["good-node"] = node
    absent = sorted(set(("good-replay", "kitti2lcm", "lcm2kitti", "good-nusc", "good-node")) - set(tools))
    if absent:
        print("not built here (left out):", " ".join(absent))
    log = open(os.path.join(src, "examples", "data", "kitti_0001", "0001_0-149.lcmlog"), "rb").read()

    with tempfile.TemporaryDirectory() as d:
        for tool, exe in tools.items():
            std_flags(tool, exe)
            usage_error(tool, [exe, "--no-such-flag"], "--no-such-flag", "an unknown flag")
        # ---- bad numbers (the flag and the value named)
        t = tools
        scan = os.path.join(d, "scan.bin")
        with open(scan, "wb") as f:
            f.write(bytes(16 * 100))
        numbers = [
            ("good-ground", [t.get("good-ground"), "--points", scan, "--bench", "1", "--cell", "2x"], "--cell"),
            ("good-ground", [t.get("good-ground"), "--points", scan, "--bench", "1", "--radius", "99"], "--radius"),
            ("good-ground", [t.get("good-ground"), "--points", scan, "--bench", "1", "--area", "1,0,0"], "--area"),
            ("good-ground", [t.get("good-ground"), "--points", scan, "--bench", "1", "--area", "60,70,0,1"], "--area"),
            ("good-multicam", [t.get("good-multicam"), scan, "--trials", "2x"], "--trials"),
            ("good-multicam", [t.get("good-multicam"), scan, "--gate-iou", "nan"], "--gate-iou"),
            ("kitti2lcm", [t.get("kitti2lcm"), "--root", d, "--seq", "0001", "--det3d", "pointrcnn", "--det2d",
                           "rrc", "--out", os.path.join(d, "x.lcm"), "--decimate", "2x"], "--decimate"),
            ("kitti2lcm", [t.get("kitti2lcm"), "--root", d, "--seq", "0001", "--det3d", "pointrcnn", "--det2d",
                           "rrc", "--out", os.path.join(d, "x.lcm"), "--frames", "1:x"], "--frames"),
            ("good-nusc", [t.get("good-nusc"), "--pack", d, "--det3d", "centerpoint", "--cam-det", "fastbev",
                           "--out", os.path.join(d, "x.json"), "--cam-min-score", "2x"], "--cam-min-score"),
            ("good-bench-iou", [t.get("good-bench-iou"), scan, d, "2x"], "REPEATS"),
            ("good-bench-track", [t.get("good-bench-track"), "--reps", "2x"], "--reps"),
            ("good-bench-fusion", [t.get("good-bench-fusion"), "--root", d, "--passes", "2x"], "--passes"),
            ("good-bench-add", [t.get("good-bench-add"), "--root", d, "--passes", "0"], "--passes"),
            ("good-bench-can", [t.get("good-bench-can"), "--objects", "2x"], "--objects"),
            ("good-soak", [t.get("good-soak"), "--root", d, "--passes", "2x"], "--passes"),
            # the shared fusion flags and the LCM tools' own (tools/common/fuse_cli.c, good-replay, good-node)
            ("good-kitti", [t.get("good-kitti"), "--root", d, "--seq", "0001", "--det3d", "pointrcnn", "--det2d",
                            "rrc", "--out", os.path.join(d, "x.txt"), "--alpha", "2x"], "--alpha"),
            ("good-replay", [t.get("good-replay"), scan, os.path.join(d, "x.lcm"), "--cameras", "2x"], "--cameras"),
            ("good-node", [t.get("good-node"), "--max-seconds", "1", "--cameras", "2x"], "--cameras"),
            ("good-node", [t.get("good-node"), "--max-seconds", "1x"], "--max-seconds"),
        ]
        for tool, cmd, flag in numbers:
            if cmd[0] is not None:
                usage_error(tool, cmd, flag, f"a bad number for {flag}")
        usage_error("good-multicam", [t["good-multicam"], scan, "--matching", "both"], "--matching",
                    "a bad --matching")

        # ---- input files
        if "good-ground" in t:
            pts = bytes(16 * 64)
            for what, p in files(d, pts, "scan"):
                bad_input("good-ground", [t["good-ground"], "--points", p, "--bench", "1"], p, f"{what} scan")
            q = os.path.join(d, "xy_empty")
            open(q, "w").close()
            bad_input("good-ground", [t["good-ground"], "--points", scan, "--query", q], q, "empty query")
        if "good-iou" in t:
            pairs = b"0 0 4 2 0 1 0 4 2 0\n1 1 4 2 0.3 1 0 4 2 0\n"
            for what, p in files(d, pairs[:21], "pairs"):
                bad_input("good-iou", [t["good-iou"]], "", f"{what} input", stdin=open(p, "rb").read())
            rc, out, err = run([t["good-iou"]], pairs + b"1 2 3\n")  # some lines bad: exit 0, counted
            check("good-iou", rc == 0 and "1 of 3 lines" in err and out.count("\n") == 3,
                  f"one parse error among pairs: exit {rc}, expected 0 and '1 of 3 lines' on stderr", err)
        if "good-multicam" in t:
            for what, p in files(d, scene_text(), "scene"):
                bad_input("good-multicam", [t["good-multicam"], p, "--trials", "2"], p, f"{what} scene")
            good = os.path.join(d, "scene_ok")
            with open(good, "wb") as f:
                f.write(scene_text())
            rc, out, err = run([t["good-multicam"], good, "--trials", "2"])
            check("good-multicam", rc == 0 and "2 cameras" in out, f"a valid scene: exit {rc}", err)
        if "good-bench-iou" in t:
            rec = bytes(80 * 4)
            for what, p in files(d, rec, "pairs_f64"):
                bad_input("good-bench-iou", [t["good-bench-iou"], p, d, "1"], p, f"{what} PAIRS.f64")
        for tool in ("good-replay", "lcm2kitti"):
            if tool in t:
                for what, p in files(d, log, "log"):
                    cmd = [t[tool], p, os.path.join(d, "out_" + tool)]
                    bad_input(tool, cmd, p, f"{what} LCM log")
                # garbage between two events: the event reader must not skip it
                p = os.path.join(d, "log_garbage")
                with open(p, "wb") as f:
                    f.write(log[:200000] + bytes(37) + log[200000:])
                bad_input(tool, [t[tool], p, os.path.join(d, "out_" + tool)], p, "garbage inside an LCM log")
        if "lcm2kitti" in t:  # a complete log without objects (the input of good-replay): nothing to convert
            p = os.path.join(d, "log_input")
            with open(p, "wb") as f:
                f.write(log)
            rc, out, err = run([t["lcm2kitti"], p, os.path.join(d, "o.txt")])
            check("lcm2kitti", rc == 1 and "no GOOD_OBJECTS message" in err, f"a log without objects: exit {rc}", err)
        if "good-nusc" in t:
            pack = os.path.join(d, "pack")
            os.makedirs(os.path.join(pack, "detections"))
            for n in ("centerpoint", "fastbev"):
                open(os.path.join(pack, "detections", n + ".json"), "w").close()
            samples = b'[{"token": "t0", "scene": "s0", "timestamp": 1}, {"token": "t1"}]'
            for what, p in files(d, samples, "samples"):
                shutil.copy(p, os.path.join(pack, "samples.json"))
                bad_input("good-nusc", [t["good-nusc"], "--pack", pack, "--det3d", "centerpoint", "--cam-det",
                                        "fastbev", "--out", os.path.join(d, "r.json")],
                          os.path.join(pack, "samples.json"), f"{what} samples.json")
        kc = kitti_cases(d, src)
        out = os.path.join(d, "o")
        for what, root, bad in kc:
            seq = ["--root", root, "--seq", "0001", "--det3d", "pointrcnn", "--det2d", "rrc"]
            for tool, cmd in (("good-kitti", [*seq, "--out", out + ".txt"]),
                              ("kitti2lcm", [*seq, "--out", out + ".lcm"]),
                              ("good-bench-fusion", ["--root", root, "--seqs", "0001", "--passes", "1"]),
                              ("good-bench-add", ["--root", root, "--seq", "0001", "--passes", "1"]),
                              ("good-soak", ["--root", root, "--seqs", "0001", "--passes", "2"])):
                if tool in t:
                    bad_input(tool, [t[tool], *cmd], bad, what)
        if "good-kitti" in t:
            oxts_cases(t["good-kitti"], d, src)
        if "good-bench-track" in t:
            root = kitti_tree(d, src, "track_root")
            res = b"0 1 Car 0 0 -1.5 100 150 300 250 1.5 1.6 4.0 2.0 1.6 15.0 -1.5 5.0\n" * 4
            for what, p in files(d, res, "results"):
                bad_input("good-bench-track", [t["good-bench-track"], "--root", root, "--seq", "0001", "--dets", p,
                                               "--reps", "1"], p, f"{what} result file")

        # ---- the seqmap is optional (a standard KITTI tracking tree has none)
        rc_data = 0
        if "good-kitti" in t and data is not None:
            real = os.path.join(data, "kitti_tracking")
            code = missing(real)
            if code is not None:
                rc_data = code if code != 77 else 0
            else:
                rc_data = seqmap_optional(t["good-kitti"], real, d)
    print(f"{N_CASES[0]} cases, {len(FAILS)} failed")
    return 1 if FAILS or rc_data else 0


def seqmap_optional(exe, real, d, seq="0004"):
    """good-kitti on a symlink tree of one sequence without seqmaps/ == good-kitti on the real tree."""
    tree = os.path.join(d, "no_seqmap")
    real = os.path.abspath(real)  # the links point at it from elsewhere
    for sub in ("training/calib", "training/label_02"):
        os.makedirs(os.path.join(tree, sub))
        os.symlink(os.path.join(real, sub, seq + ".txt"), os.path.join(tree, sub, seq + ".txt"))
    for det, classes in (("pointrcnn", ("Car", "Pedestrian", "Cyclist")), ("rrc", ("Car", "Pedestrian"))):
        for c in classes:
            os.makedirs(os.path.join(tree, "detections", det, c))
            src = os.path.join(real, "detections", det, c, seq + ".txt")
            if os.path.exists(src):
                os.symlink(src, os.path.join(tree, "detections", det, c, seq + ".txt"))
    args = ["--seq", seq, "--det3d", "pointrcnn", "--det2d", "rrc"]

    def fuse(root, tag):
        o = os.path.join(d, f"sm_{tag}")
        rc, _, err = run([exe, "--root", root, *args, "--out", o + ".txt", "--objects", o + ".obj", "--stats",
                          o + ".stats"])
        frames_from = re.search(r"^frames_from (\S+)", open(o + ".stats").read(), re.M) if rc == 0 else None
        return rc, err, o, frames_from.group(1) if frames_from else None

    rc, err, ref, src_ref = fuse(real, "seqmap")
    check("good-kitti", rc == 0 and src_ref == "seqmap", f"sequence {seq} with the seqmap: exit {rc}, {src_ref}", err)
    for tag, drop in (("labels", None), ("detections", os.path.join(tree, "training", "label_02", seq + ".txt"))):
        if drop is not None:
            os.remove(drop)
        rc, err, o, got = fuse(tree, tag)
        same = rc == 0 and all(filecmp.cmp(ref + e, o + e, shallow=False) for e in (".txt", ".obj"))
        check("good-kitti", same and got == tag,
              f"sequence {seq} without seqmaps/ (frames from {got}, expected {tag}): output differs or exit {rc}",
              err)
        if same:
            print(f"good-kitti {seq} without seqmaps/, frames from {tag}: results and --objects identical")
    return 0


if __name__ == "__main__":
    sys.exit(main())
