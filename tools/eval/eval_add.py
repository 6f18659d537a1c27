#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""The add stage on the frames with LiDAR: KITTI tracking 0001 frames 0-30 and KITTI object 000000.

    eval_add.py GOOD_KITTI --data ../shared/data [--out DIR] [--md FILE] [--extra "ARGS"] [--check]

Runs good-kitti with and without --no-add (PointRCNN + RRC on 0001; on object 000000, `--layout object
--det3d none --det2d fpointnet`: no 3D detections, the Frustum-PointNets RGB 2D boxes, the frame's own
calib, full scan and image size; evaluated with kitti_eval.py's object mode against label_2),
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


def run(good_kitti, case, out_dir, extra):
    """good-kitti on one case (tracking: SEQ.txt; object: results/NNNNNN.txt) with --objects and --stats."""
    os.makedirs(out_dir, exist_ok=True)
    if case["layout"] == "tracking":
        cmd = [good_kitti, "--root", case["root"], "--seq", case["seq"], "--det3d", case["det3d"], "--det2d", "rrc",
               "--out", os.path.join(out_dir, f"{case['seq']}.txt"), "--no-track"]
    else:  # independent frames: this layout has no tracker
        cmd = [good_kitti, "--layout", "object", "--root", case["root"], "--frames", case["frames"],
               "--det3d", case["det3d"], "--det2d", "fpointnet", "--out", os.path.join(out_dir, "results")]
    cmd += ["--objects", os.path.join(out_dir, "run.obj"), "--stats", os.path.join(out_dir, "run.stats")] + extra
    subprocess.run(cmd, check=True)
    stats = {}
    with open(os.path.join(out_dir, "run.stats")) as f:
        for line in f:
            p = line.split()
            if len(p) == 2:
                stats[p[0]] = p[1]
    return stats


def evaluate(case, out_dir):
    if case["layout"] == "tracking":
        return kitti_eval.evaluate(case["root"], out_dir, [case["seq"]], list(CLASSES), False, kitti_eval.Protocol(),
                                   warn=lambda m: None, frames=case["range"])
    return kitti_eval.evaluate_object(case["root"], os.path.join(out_dir, "results"), case["frames"], list(CLASSES),
                                      warn=lambda m: None)


def object_rows(root, frames, folder, fmt):
    """The lines of folder/NNNNNN.txt for the frames, as tracking-format columns (frame, track -1, ...)."""
    rows = []
    for fr in kitti_eval.object_frames(root, frames):
        with open(os.path.join(folder, fmt.format(fr))) as f:
            rows += [[str(fr), "-1"] + line.split() for line in f if line.strip()]
    return rows


def result_rows(case, out_dir):
    """(frame, tracking-format columns, provenance) of every result line of a run, in the --objects order."""
    with open(os.path.join(out_dir, "run.obj")) as o:
        prov = [line.split() for line in o if not line.startswith("#")]
    if case["layout"] == "tracking":
        with open(os.path.join(out_dir, f"{case['seq']}.txt")) as r:
            rows = [line.split() for line in r]
    else:  # no frame column in the object files: the frames in list order, as the --objects file has them
        rows = object_rows(case["root"], case["frames"], os.path.join(out_dir, "results"), "{:06d}.txt")
    if len(rows) != len(prov) or any(int(p[0]) != int(ob[0]) for p, ob in zip(rows, prov)):
        raise RuntimeError(f"{out_dir}: the result lines and the --objects lines disagree")
    return [(int(p[0]), p, ob[1]) for p, ob in zip(rows, prov)]


def gt_boxes(case):
    """frame -> [(class, 2D box, x, z)] of the evaluated classes."""
    if case["layout"] == "tracking":
        with open(os.path.join(case["root"], "training", "label_02", f"{case['seq']}.txt")) as f:
            rows = [line.split() for line in f]
    else:
        rows = object_rows(case["root"], case["frames"], os.path.join(case["root"], "training", "label_2"),
                           "{:06d}.txt")
    gt = {}
    for p in rows:
        if len(p) >= 17 and p[2] in CLASSES:
            gt.setdefault(int(p[0]), []).append((p[2], [float(x) for x in p[6:10]], float(p[13]), float(p[15])))
    return gt


def in_range(case, fr):
    lo, hi = case.get("range", (0, 1 << 30))
    return lo <= fr < hi


def added_depth_errors(case, out_dir):
    """(class, depth error m, lateral error m, GT depth m) of each added cuboid that hits a GT box."""
    gt = gt_boxes(case)
    res, n_added = [], {c: 0 for c in CLASSES}
    for fr, p, prov in result_rows(case, out_dir):
        if prov != "added" or not in_range(case, fr) or p[2] not in CLASSES:
            continue
        n_added[p[2]] += 1
        box = [float(x) for x in p[6:10]]
        best = max(((kitti_eval.iou2d(box, g[1]), g) for g in gt.get(fr, []) if g[0] == p[2]), default=(0, None))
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
        for need in (os.path.join("kitti_tracking", "training", "velodyne"),
                     os.path.join("kitti_object", "training", "velodyne")):
            rc = shared_data.missing(os.path.join(a.data, need))
            if rc is not None:
                return rc
    work = a.out or tempfile.mkdtemp(prefix="good_add_")
    cases = [dict(title="KITTI tracking 0001 frames 0-30", layout="tracking",
                  root=os.path.join(a.data, "kitti_tracking"), seq="0001", det3d="pointrcnn", range=(0, 31)),
             dict(title="KITTI object 000000 (2D only)", layout="object", root=os.path.join(a.data, "kitti_object"),
                  frames="000000", det3d="none")]
    lines, failures = [], []
    extra = a.extra.split()
    for case in cases:
        title = case["title"]
        rows = {}
        for name, flags in (("without add", ["--no-add"]), ("with add", extra)):
            od = os.path.join(work, title.split()[1] + "_" + name.replace(" ", "_"))
            stats = run(a.good_kitti, case, od, flags)
            res = evaluate(case, od)
            rows[name] = ({c: summary(res, c, name) for c in CLASSES}, stats, od)
        errs, n_added = added_depth_errors(case, rows["with add"][2])
        if a.png and case["layout"] != "tracking":
            print(f"(--png: plot_kitti.py draws tracking frames only; no PNG for {title})")
        elif a.png:
            os.makedirs(a.png, exist_ok=True)
            od_w, od_n, seq = rows["with add"][2], rows["without add"][2], case["seq"]
            per = {}
            for fr, _, pv in result_rows(case, od_w):
                if pv == "added" and in_range(case, fr):
                    per[fr] = per.get(fr, 0) + 1
            if per:
                fr = max(sorted(per), key=lambda k: per[k])
                png = os.path.join(a.png, f"add_{seq}_{fr:06d}.png")
                subprocess.run([sys.executable, os.path.join(os.path.dirname(os.path.abspath(__file__)),
                                                             "plot_kitti.py"), "--root", case["root"], "--seq", seq,
                                "--frame", str(fr), "--fused", os.path.join(od_w, f"{seq}.txt"), "--objects",
                                os.path.join(od_w, "run.obj"), "--baseline", os.path.join(od_n, f"{seq}.txt"),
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
