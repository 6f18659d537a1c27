#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Real-data check of good-kitti --layout object on ../shared/data/kitti_object: every frame of the list
gets its result file (and only those), --det3d none --no-add leaves every file empty, the counters of
every frame account for every input box (and add up to the run's totals), an added object always comes
from a 2D box of its own frame and class, a frame with no 2D box gets nothing added, the frames are
independent (another order or another frame's input changes no frame's output), the image size and its
source per frame, a frame without calib is refused before anything is written, and the tracker's flags
are refused. Prints kitti_eval.py's object-mode AP of the val run.

    check_kitti_object.py GOOD_KITTI DATA_DIR
Exit 77 (skipped) when DATA_DIR/kitti_object is absent, unless GOOD_NO_SKIP is set: then it fails.
"""
import os
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "tools", "common"))
sys.path.insert(0, os.path.join(HERE, "..", "tools", "eval"))
import shared_data  # noqa: E402
import kitti_eval  # noqa: E402

CLASS_OF_FPOINTNET = {1: "Pedestrian", 2: "Car", 3: "Cyclist"}
IN_3D = ("drop_3d_invalid", "drop_3d_class", "drop_3d_capacity", "n_refined", "n_matched_unrefined",
         "n_refine_skipped", "n_kept", "n_deleted", "drop_3d_output")
IN_2D = ("drop_2d_invalid", "drop_2d_class", "drop_2d_capacity", "drop_2d_camera", "drop_2d_outside",
         "n_matched_2d", "n_unmatched_2d")
UNMATCHED_2D = ("n_added", "add_off", "add_ineligible", "add_explained", "add_horizon", "add_no_points",
                "add_duplicate", "add_capacity")
OUT = ("n_refined", "n_matched_unrefined", "n_refine_skipped", "n_kept", "n_added")

failures = []


def check(ok, what):
    print(f"{'ok  ' if ok else 'FAIL'} {what}")
    if not ok:
        failures.append(what)


def run(exe, root, frames, det3d, out, extra=(), expect=0):
    """good-kitti --layout object; returns (totals, {frame: per-frame dict}, first line, stderr)."""
    st = out + ".stats"
    cmd = [exe, "--layout", "object", "--root", root, "--frames", frames, "--det3d", det3d, "--det2d", "fpointnet",
           "--out", out, "--stats", st, "--objects", out + ".obj"] + list(extra)
    p = subprocess.run(cmd, capture_output=True, text=True)
    if p.returncode != expect:
        raise SystemExit(f"FAIL {' '.join(cmd)}: exit {p.returncode}, expected {expect}\n{p.stderr}")
    if expect != 0:
        return None, None, None, p.stderr
    tot, per, head = {}, {}, None
    for line in open(st):
        t = line.split()
        if t[0] == "layout":
            head = dict(zip(t[0::2], t[1::2]))
        elif t[0] == "frame":  # frame ID image WxH SOURCE scan KIND det3d_file F name value ...
            d = {"image": t[3], "image_from": t[4], "scan": t[6], "det3d_file": t[8]}
            d.update({k: int(v) for k, v in zip(t[9::2], t[10::2])})
            per[int(t[1])] = d
        elif len(t) == 2 and t[1].isdigit():
            tot[t[0]] = int(t[1])
    return tot, per, head, p.stderr


def results(out, ids):
    return {i: open(os.path.join(out, f"{i:06d}.txt")).read() for i in ids}


def provenance(out):
    return [ln.split() for ln in open(out + ".obj") if not ln.startswith("#")]


def fpointnet_boxes(root):
    """frame -> [class, ...] of the 2D input boxes in the order good-kitti gives them (val file, then train)."""
    per = {}
    for name in ("rgb_detection_val.txt", "rgb_detection_train.txt"):
        with open(os.path.join(root, "detections", "fpointnet_rgb_2d", name)) as f:
            for line in f:
                p = line.split()
                if len(p) == 7:
                    per.setdefault(int(os.path.basename(p[0])[:6]), []).append(CLASS_OF_FPOINTNET[int(p[1])])
    return per


def check_accounting(name, tot, per):
    bad = []
    for fr, n in sorted(per.items()):
        if (n["n_in_3d"] != sum(n[k] for k in IN_3D) or n["n_in_2d"] != sum(n[k] for k in IN_2D)
                or n["n_unmatched_2d"] != sum(n[k] for k in UNMATCHED_2D) or n["n_out"] != sum(n[k] for k in OUT)):
            bad.append(fr)
    check(not bad, f"{name}: every frame's counters account for its inputs ({len(per)} frames"
                   + (f"; failing {bad}" if bad else "") + ")")
    sums_ok = all(tot[k] == sum(n[k] for n in per.values()) for k in IN_3D + IN_2D + UNMATCHED_2D + ("n_out",))
    check(sums_ok, f"{name}: the per-frame counters add up to the run's totals")


def check_files(name, out, ids, tot, per):
    files = sorted(f for f in os.listdir(out))
    check(files == sorted(f"{i:06d}.txt" for i in ids) and tot["frames"] == len(ids) and sorted(per) == sorted(ids),
          f"{name}: one result file and one stats line per frame of the list ({len(ids)}), nothing else")
    n_lines = sum(len(v.splitlines()) for v in results(out, ids).values())
    check(n_lines == tot["n_out"] == len(provenance(out)),
          f"{name}: result lines = n_out = --objects lines ({n_lines})")


def check_added(name, out, ids, per, boxes2d):
    prov = provenance(out)
    rows = []
    for i in ids:
        rows += [(i, ln.split()) for ln in open(os.path.join(out, f"{i:06d}.txt"))]
    bad = 0
    n_added = 0
    for (fr, r), p in zip(rows, prov):
        if p[1] != "added":
            continue
        n_added += 1
        idx = int(p[4])
        src = boxes2d.get(fr, [])
        if int(p[0]) != fr or not 0 <= idx < len(src) or src[idx] != r[0]:
            bad += 1
    empty = [i for i in ids if not boxes2d.get(i)]
    added_in_empty = sum(1 for p in prov if p[1] == "added" and int(p[0]) in empty)
    check(bad == 0 and n_added == sum(per[i]["n_added"] for i in ids),
          f"{name}: each of the {n_added} added objects comes from a 2D box of its frame and class")
    check(added_in_empty == 0, f"{name}: nothing added in the {len(empty)} frames without 2D boxes")
    return n_added


def main():
    exe, data = sys.argv[1], sys.argv[2]
    root = os.path.join(data, "kitti_object")
    rc = shared_data.missing(os.path.join(root, "training", "velodyne_reduced"))
    if rc is not None:
        return rc
    val, train = kitti_eval.object_frames(root, "val"), kitti_eval.object_frames(root, "train")
    every = kitti_eval.object_frames(root, "all")
    boxes2d = fpointnet_boxes(root)
    with tempfile.TemporaryDirectory() as tmp:
        o = lambda name: os.path.join(tmp, name)  # noqa: E731
        # the val run, with and without add; train and all without 3D detections
        tot, per, head, _ = run(exe, root, "val", "pointgnn", o("val"))
        check_files("val pointgnn", o("val"), val, tot, per)
        check_accounting("val pointgnn", tot, per)
        check(head["det3d_files_missing"] == "0" and all(per[i]["det3d_file"] == "ok" for i in val)
              and per[5]["n_in_3d"] == 0, "val pointgnn: every frame's 3D file read (000005's is empty)")
        n_val_added = check_added("val pointgnn", o("val"), val, per, boxes2d)
        check(n_val_added > 0, f"val pointgnn: something added ({n_val_added})")
        check(per[28]["image"] == "1224x370" and per[28]["image_from"] == "png" and per[6]["image"] == "1242x375"
              and per[6]["image_from"] == "default" and head["images_png"] == "2",
              "val: the image size from the PNG where there is one (000028: 1224x370), else the default 1242x375")
        check(all(per[i]["scan"] == "velodyne_reduced" for i in val), "val: every frame has its reduced scan")
        tot_n, per_n, _, _ = run(exe, root, "val", "pointgnn", o("val_no_add"), ["--no-add"])
        check_accounting("val pointgnn --no-add", tot_n, per_n)
        check(tot_n["n_added"] == 0 and tot_n["n_out"] == tot["n_out"] - tot["n_added"],
              "val pointgnn --no-add: the same objects less the added ones")
        tot_t, per_t, head_t, _ = run(exe, root, "train", "none", o("train"))
        check_files("train none", o("train"), train, tot_t, per_t)
        check_accounting("train none", tot_t, per_t)
        check(tot_t["n_in_3d"] == 0 and tot_t["n_out"] == tot_t["n_added"] and head_t["det3d_files_missing"] == "0"
              and all(per_t[i]["det3d_file"] == "none" for i in train), "train none: no 3D input, only added objects")
        check_added("train none", o("train"), train, per_t, boxes2d)
        tot_a, per_a, head_a, _ = run(exe, root, "all", "none", o("all_none"), ["--no-add"])
        check_files("all none --no-add", o("all_none"), every, tot_a, per_a)
        check(all(v == "" for v in results(o("all_none"), every).values()) and tot_a["n_out"] == 0,
              f"all none --no-add: {len(every)} empty files")
        check(per_a[0]["scan"] == "velodyne" and head_a["scans_full"] == "1" and head_a["scans_reduced"] == str(len(every) - 1),
              "all: 000000's full scan, the reduced scans elsewhere")
        tot_g, per_g, head_g, _ = run(exe, root, "train", "pointgnn", o("train_gnn"), ["--no-add"])
        check(head_g["det3d_files_missing"] == str(len(train)) and all(per_g[i]["det3d_file"] == "missing" for i in train)
              and tot_g["n_out"] == 0, "train pointgnn: no Point-GNN file for a train frame = no 3D detections, counted")
        # independence: the val frames in reverse order, one at a time, give the same files
        run(exe, root, ",".join(str(i) for i in reversed(val)), "pointgnn", o("val_rev"))
        same = results(o("val_rev"), val) == results(o("val"), val)
        for i in val:
            run(exe, root, str(i), "pointgnn", o(f"one_{i}"))
        alone = all(results(o(f"one_{i}"), [i])[i] == results(o("val"), [i])[i] for i in val)
        check(same and alone, "val: the same result per frame in reverse order and frame by frame (no state carried over)")
        # a frame whose 2D list is empty: 000021's F-PointNet lines dropped in a copy of the layout
        alt = o("alt_root")
        os.makedirs(os.path.join(alt, "detections", "fpointnet_rgb_2d"))
        os.symlink(os.path.join(os.path.abspath(root), "training"), os.path.join(alt, "training"))
        os.symlink(os.path.join(os.path.abspath(root), "detections", "pointgnn_car_val"),
                   os.path.join(alt, "detections", "pointgnn_car_val"))
        for name in ("rgb_detection_val.txt", "rgb_detection_train.txt"):
            with open(os.path.join(root, "detections", "fpointnet_rgb_2d", name)) as f, \
                    open(os.path.join(alt, "detections", "fpointnet_rgb_2d", name), "w") as g:
                g.writelines(ln for ln in f if "/000021." not in ln)
        check(per[21]["n_added"] > 0 or per[21]["n_unmatched_2d"] > 0, "val: 000021 has unmatched 2D boxes to drop")
        tot_e, per_e, _, _ = run(exe, alt, "val", "pointgnn", o("val_no21"))
        check_accounting("val without 000021's 2D boxes", tot_e, per_e)
        b2 = dict(boxes2d)
        b2.pop(21)
        check_added("val without 000021's 2D boxes", o("val_no21"), val, per_e, b2)
        a, b = results(o("val_no21"), val), results(o("val"), val)
        check(per_e[21]["n_in_2d"] == 0 and per_e[21]["n_added"] == 0 and all(a[i] == b[i] for i in val if i != 21),
              "val without 000021's 2D boxes: nothing added there, every other frame unchanged")
        # --image-size for the frames without a PNG
        _, per_s, head_s, _ = run(exe, root, "6,28", "pointgnn", o("size"), ["--image-size", "1238x374"])
        check(per_s[6]["image"] == "1238x374" and per_s[6]["image_from"] == "option" and per_s[28]["image_from"] == "png"
              and head_s["images_option"] == "1", "--image-size: the frames without a PNG only")
        # refused: a frame without calib (nothing written), the tracker's flags
        _, _, _, err = run(exe, root, "5,7475", "pointgnn", o("nocalib"), expect=1)
        check("007475 has no calibration" in err and not os.path.exists(o("nocalib")),
              "a frame without calib: an error naming it, nothing written")
        _, _, _, err = run(exe, root, "val", "pointgnn", o("track"), ["--track-coast", "2"], expect=2)
        check("no tracker" in err, "--track-*: refused in the object layout")
        # kitti_eval's object mode on the val runs (printed; the few GT cap R40: see docs/tools.md)
        for name in ("val", "val_no_add"):
            r = kitti_eval.evaluate_object(root, o(name), "val", warn=lambda m: None)
            print(f"     {name}: " + "; ".join(
                f"{c} 3D mod {kitti_eval._f(r['pooled'][c]['3d']['moderate']['ap'])} "
                f"(GT {r['pooled'][c]['3d']['moderate']['n_gt']}) BEV mod "
                f"{kitti_eval._f(r['pooled'][c]['bev']['moderate']['ap'])}" for c in kitti_eval.CLASSES))
    print(f"{len(failures)} failing checks")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
