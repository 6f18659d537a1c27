#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""The add stage on the frames with LiDAR: KITTI tracking 0001 frames 0-30 and KITTI object 000000.

    eval_add.py GOOD_KITTI --data ../shared/data [--out DIR] [--md FILE] [--extra "ARGS"] [--check]

Runs good-kitti with and without --no-add (PointRCNN + RRC on 0001; no 3D detections and the
Frustum-PointNets RGB 2D boxes on object 000000, converted to a one-frame tracking layout in DIR),
then prints per class: AP R40 (3D / BEV, moderate and hard), the recall reached (3D and BEV at the
class IoU, and BEV centre distance within 2 m), and for the added cuboids the depth error against the
ground truth they hit (same class, 2D IoU of the projected cuboid with the GT box >= 0.5).
--check fails (exit 1) when add lowers a recall, lowers an AP by more than 0.1 point, adds nothing,
or the median depth error of the cuboids that hit a GT box is over 1 m.
"""
import argparse
import os
import subprocess
import sys
import tempfile

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import kitti_eval  # noqa: E402

CLASSES = ("Car", "Pedestrian")


def object_as_tracking(data, dst):
    """KITTI object 000000 as sequence 0000 of a tracking layout (one frame, no 3D detections)."""
    src = os.path.join(data, "kitti_object")
    for d in ("seqmaps", "training/calib", "training/label_02", "training/velodyne/0000",
              "training/image_02/0000", "detections/pointrcnn/Car", "detections/pointrcnn/Pedestrian",
              "detections/pointrcnn/Cyclist", "detections/rrc/Car", "detections/rrc/Pedestrian"):
        os.makedirs(os.path.join(dst, d), exist_ok=True)
    with open(os.path.join(dst, "seqmaps", "dev.seqmap"), "w") as f:
        f.write("0000 empty 000000 000001\n")
    with open(os.path.join(src, "training/calib/000000.txt")) as f, \
            open(os.path.join(dst, "training/calib/0000.txt"), "w") as g:
        g.write(f.read())
    with open(os.path.join(src, "training/label_2/000000.txt")) as f, \
            open(os.path.join(dst, "training/label_02/0000.txt"), "w") as g:
        for i, line in enumerate(f):
            if line.strip():
                g.write(f"0 {i} {line.strip()}\n")
    for name, sub in (("velodyne/000000.bin", "training/velodyne/0000/000000.bin"),
                      ("image_2/000000.png", "training/image_02/0000/000000.png")):
        link = os.path.join(dst, sub)
        if not os.path.exists(link):
            os.symlink(os.path.join(src, "training", name), link)
    for c in ("Car", "Pedestrian", "Cyclist"):
        open(os.path.join(dst, "detections/pointrcnn", c, "0000.txt"), "w").close()  # no 3D detections
    names = {1: "Pedestrian", 2: "Car"}
    out = {c: open(os.path.join(dst, "detections/rrc", c, "0000.txt"), "w") for c in names.values()}
    with open(os.path.join(src, "detections/fpointnet_rgb_2d/rgb_detection_000000.txt")) as f:
        for line in f:
            p = line.split()
            if len(p) == 7 and int(p[1]) in names:
                out[names[int(p[1])]].write(f"0,{p[3]},{p[4]},{p[5]},{p[6]},{p[2]}\n")
    for h in out.values():
        h.close()


def run(good_kitti, root, seq, det3d, out_dir, extra):
    os.makedirs(out_dir, exist_ok=True)
    cmd = [good_kitti, "--root", root, "--seq", seq, "--det3d", det3d, "--det2d", "rrc",
           "--out", os.path.join(out_dir, f"{seq}.txt"), "--objects", os.path.join(out_dir, f"{seq}.obj"),
           "--stats", os.path.join(out_dir, f"{seq}.stats"), "--no-track"] + extra
    subprocess.run(cmd, check=True)
    stats = {}
    with open(os.path.join(out_dir, f"{seq}.stats")) as f:
        for line in f:
            p = line.split()
            if len(p) == 2:
                stats[p[0]] = p[1]
    return stats


def iou2d(a, b):
    iw = min(a[2], b[2]) - max(a[0], b[0])
    ih = min(a[3], b[3]) - max(a[1], b[1])
    if iw <= 0 or ih <= 0:
        return 0.0
    inter = iw * ih
    return inter / ((a[2] - a[0]) * (a[3] - a[1]) + (b[2] - b[0]) * (b[3] - b[1]) - inter)


def added_depth_errors(root, seq, out_dir, frames):
    """(class, depth error m, lateral error m, GT depth m) of each added cuboid that hits a GT box."""
    gt = {}
    with open(os.path.join(root, "training", "label_02", f"{seq}.txt")) as f:
        for line in f:
            p = line.split()
            if len(p) >= 17 and p[2] in CLASSES:
                gt.setdefault(int(p[0]), []).append((p[2], [float(x) for x in p[6:10]], float(p[13]),
                                                     float(p[15])))
    res, n_added = [], {c: 0 for c in CLASSES}
    with open(os.path.join(out_dir, f"{seq}.txt")) as r, open(os.path.join(out_dir, f"{seq}.obj")) as o:
        objs = [line.split() for line in o if not line.startswith("#")]
        for line, ob in zip(r, objs):
            p = line.split()
            fr = int(p[0])
            if ob[1] != "added" or not frames[0] <= fr < frames[1] or p[2] not in CLASSES:
                continue
            n_added[p[2]] += 1
            box = [float(x) for x in p[6:10]]
            best = max(((iou2d(box, g[1]), g) for g in gt.get(fr, []) if g[0] == p[2]), default=(0, None))
            if best[0] >= 0.5:
                g = best[1]
                res.append((p[2], abs(float(p[15]) - g[3]), abs(float(p[13]) - g[2]), g[3]))
    return res, n_added


def summary(res, c, mode):
    r = res["pooled"][c]
    out = {}
    for m in ("3d", "bev"):
        for d in ("moderate", "hard"):
            out[f"{m}_{d}"] = r[m][d]["ap"]
        rec = r[m]["hard"].get("recall") or [0.0]
        out[f"{m}_recall"] = 100.0 * max(rec) if r[m]["hard"]["n_gt"] else None
    cd = r["center_distance"]
    out["cd_mean"] = cd.get("mean")
    out["n_gt"] = r["3d"]["hard"]["n_gt"]
    return out


def fmt(x):
    return "n/a" if x is None else f"{x:.2f}"


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("good_kitti")
    ap.add_argument("--data", required=True)
    ap.add_argument("--out", help="work folder (default: a temporary one)")
    ap.add_argument("--md", help="also write the tables to this file")
    ap.add_argument("--extra", default="", help="more good-kitti arguments for the with-add run")
    ap.add_argument("--check", action="store_true")
    ap.add_argument("--png", metavar="DIR", help="render, per case, the frame with the most added cuboids (plot_kitti)")
    a = ap.parse_args()
    if a.check:  # exit 77 (skipped) without the data unless GOOD_NO_SKIP is set
        sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "common"))
        import shared_data
        rc = shared_data.missing(os.path.join(a.data, "kitti_tracking", "training", "velodyne"))
        if rc is not None:
            return rc
    work = a.out or tempfile.mkdtemp(prefix="good_add_")
    trk = os.path.join(a.data, "kitti_tracking")
    obj_root = os.path.join(work, "object_as_tracking")
    object_as_tracking(a.data, obj_root)
    cases = [("KITTI tracking 0001 frames 0-30", trk, "0001", "pointrcnn", (0, 31)),
             ("KITTI object 000000 (2D only)", obj_root, "0000", "pointrcnn", (0, 1))]
    lines, failures = [], []
    extra = a.extra.split()
    for title, root, seq, det3d, frames in cases:
        rows = {}
        for name, flags in (("without add", ["--no-add"]), ("with add", extra)):
            od = os.path.join(work, title.split()[1] + "_" + name.replace(" ", "_"))
            stats = run(a.good_kitti, root, seq, det3d, od, flags)
            res = kitti_eval.evaluate(root, od, [seq], list(CLASSES), False, kitti_eval.Protocol(),
                                      warn=lambda m: None, frames=frames)
            rows[name] = ({c: summary(res, c, name) for c in CLASSES}, stats, od)
        errs, n_added = added_depth_errors(root, seq, rows["with add"][2], frames)
        if a.png:
            os.makedirs(a.png, exist_ok=True)
            od_w, od_n = rows["with add"][2], rows["without add"][2]
            with open(os.path.join(od_w, f"{seq}.txt")) as r, open(os.path.join(od_w, f"{seq}.obj")) as o:
                prov = [ln.split()[1] for ln in o if not ln.startswith("#")]
                per = {}
                for line, pv in zip(r, prov):
                    fr = int(line.split()[0])
                    if pv == "added" and frames[0] <= fr < frames[1]:
                        per[fr] = per.get(fr, 0) + 1
            if per:
                fr = max(sorted(per), key=lambda k: per[k])
                png = os.path.join(a.png, f"add_{seq}_{fr:06d}.png")
                subprocess.run([sys.executable, os.path.join(os.path.dirname(os.path.abspath(__file__)),
                                                             "plot_kitti.py"), "--root", root, "--seq", seq,
                                "--frame", str(fr), "--fused", os.path.join(od_w, f"{seq}.txt"), "--objects",
                                os.path.join(od_w, f"{seq}.obj"), "--baseline", os.path.join(od_n, f"{seq}.txt"),
                                "--min-score", "0.3", "--out", png], check=True)
        st = rows["with add"][1]
        lines.append(f"### {title}\n")
        lines.append("| class | run | 3D mod | 3D hard | BEV mod | BEV hard | 3D recall | BEV recall | GT |")
        lines.append("|---|---|---:|---:|---:|---:|---:|---:|---:|")
        for c in CLASSES:
            for name in ("without add", "with add"):
                s = rows[name][0][c]
                if s["n_gt"] == 0:
                    continue
                lines.append(f"| {c} | {name} | {fmt(s['3d_moderate'])} | {fmt(s['3d_hard'])} | "
                             f"{fmt(s['bev_moderate'])} | {fmt(s['bev_hard'])} | {fmt(s['3d_recall'])} | "
                             f"{fmt(s['bev_recall'])} | {s['n_gt']} |")
            w, o = rows["without add"][0][c], rows["with add"][0][c]
            for k in ("3d_moderate", "3d_hard", "bev_moderate", "bev_hard", "3d_recall", "bev_recall"):
                tol = 1e-9 if k.endswith("recall") else 0.1
                if w[k] is not None and o[k] is not None and o[k] < w[k] - tol:
                    failures.append(f"{title} {c} {k}: {o[k]:.2f} < {w[k]:.2f} without add")
        lines.append("")
        lines.append(f"Added in these frames: " + ", ".join(f"{c} {n_added[c]}" for c in CLASSES)
                     + f" (whole run: n_added {st.get('n_added')}, horizon {st.get('add_horizon')}, "
                     f"no points {st.get('add_no_points')}, explained {st.get('add_explained')}, "
                     f"duplicate {st.get('add_duplicate')}, ineligible {st.get('add_ineligible')}).")
        if errs:
            d = np.array([e[1] for e in errs])
            lat = np.array([e[2] for e in errs])
            lines.append(f"Added cuboids that hit a GT box (2D IoU >= 0.5): {len(errs)}; depth error median "
                         f"{np.median(d):.2f} m, max {d.max():.2f} m (GT depths "
                         + ", ".join(f"{e[3]:.1f}" for e in errs) + f"); lateral error median "
                         f"{np.median(lat):.2f} m.")
            if np.median(d) > 1.0:
                failures.append(f"{title}: median depth error {np.median(d):.2f} m > 1 m")
        else:
            lines.append("Added cuboids that hit a GT box (2D IoU >= 0.5): none.")
        lines.append("")
        if sum(n_added.values()) == 0:
            failures.append(f"{title}: nothing added")
    text = "\n".join(lines)
    print(text)
    if a.md:
        with open(a.md, "w") as f:
            f.write(text + "\n")
    if a.check and failures:
        print("FAILED:\n" + "\n".join(failures))
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
