#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Why does refine move a box, and is the box then closer to the object or further from it?

    refine_diag.py --good-kitti build/host-release/tools/good-kitti --root ../shared/data/kitti_tracking
                   --det3d pointrcnn|pointgnn [--args "EXTRA good-kitti ARGS"] [--work DIR] [--md OUT.md]
                   [--json OUT.json]

Runs good-kitti twice on every development sequence, both with --no-track (the refine stage alone):
with refine as configured (plus --args) and with --no-refine. Every refined object is paired with
its unrefined self (same frame, same 3D index) and with the ground-truth box of its class that overlaps
the unrefined box most in 3D (IoU >= 0.1; boxes without one are "false positives", counted apart). The
table counts, per cause, the refined boxes that got better (3D IoU to that ground truth up by more than
0.01), worse (down by more than 0.01) or stayed, with the median change.

Causes are what the fuser could know at run time (from the detections, not the labels):
  border      the 2D box touches the image border (within 2 px): truncated, its extent is not the object's
  occluded    more than 20 % of the 2D box is covered by the projected rectangles of nearer 3D detections
  loose2d     IoU of the 2D box with the detection's projected rectangle below 0.7 (the two disagree)
  ratio       |l/w - mu| > 0.3 for the detection (the shape prior pulls the size)
  far         the detection is more than 40 m away
  precise     (label-based, for the diagnosis only) the detection already has 3D IoU >= 0.7 with its object
and the labels' own truncation (> 0) and occlusion (>= 1) as a cross-check of the first two.
Each box counts in every cause it has; "none" has none of the run-time causes.
"""
import argparse
import json
import os
import shlex
import struct
import sys

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import crossval as cv  # noqa: E402
import kitti_eval as ke  # noqa: E402

MU_LW = {"car": 2.40, "pedestrian": 1.18, "cyclist": 2.51}  # good_refine_config_default()


def png_size(path, default=(1242, 375)):
    try:
        with open(path, "rb") as f:
            head = f.read(24)
        return struct.unpack(">II", head[16:24])
    except (OSError, struct.error):
        return default


def read_objects(path):
    rows = []
    for ln in open(path):
        if ln.startswith("#") or not ln.strip():
            continue
        p = ln.split()
        rows.append((int(p[0]), p[1], int(p[2]), int(p[3]), int(p[4]), int(p[8])))
    return rows


def read_rrc(root, seq):
    """The 2D boxes per frame in the order good-kitti hands them to the fuser (Car file, then Pedestrian)."""
    per = {}
    for cls in ("Car", "Pedestrian"):
        path = os.path.join(root, "detections", "rrc", cls, seq + ".txt")
        if not os.path.exists(path):
            continue
        for ln in open(path):
            p = ln.replace(",", " ").split()
            if len(p) != 6:
                continue
            per.setdefault(int(p[0]), []).append([float(v) for v in p[1:5]])
    return per


def iou2d(a, b):
    iw = max(0.0, min(a[2], b[2]) - max(a[0], b[0]))
    ih = max(0.0, min(a[3], b[3]) - max(a[1], b[1]))
    inter = iw * ih
    ua = (a[2] - a[0]) * (a[3] - a[1]) + (b[2] - b[0]) * (b[3] - b[1]) - inter
    return inter / ua if ua > 0 else 0.0


def covered_share(box, others):
    """Share of box covered by the union of others (a 1-px raster: exact enough for a cause split)."""
    u0, v0, u1, v1 = (int(np.floor(box[0])), int(np.floor(box[1])), int(np.ceil(box[2])), int(np.ceil(box[3])))
    if u1 <= u0 or v1 <= v0 or not others:
        return 0.0
    m = np.zeros((v1 - v0, u1 - u0), bool)
    for o in others:
        a0, b0 = max(u0, int(np.floor(o[0]))), max(v0, int(np.floor(o[1])))
        a1, b1 = min(u1, int(np.ceil(o[2]))), min(v1, int(np.ceil(o[3])))
        if a1 > a0 and b1 > b0:
            m[b0 - v0:b1 - v0, a0 - u0:a1 - u0] = True
    return float(m.mean())


def analyse(a, seqs, d_ref, d_raw):
    recs = []
    for si, s in enumerate(seqs):
        ref = ke.read_kitti_file(os.path.join(d_ref, s + ".txt"), si, True)
        raw = ke.read_kitti_file(os.path.join(d_raw, s + ".txt"), si, True)
        o_ref = read_objects(os.path.join(d_ref, s + ".obj"))
        o_raw = read_objects(os.path.join(d_raw, s + ".obj"))
        gt = ke.read_kitti_file(os.path.join(a.root, "training", "label_02", s + ".txt"), si, False)
        rrc = read_rrc(a.root, s)
        w, h = png_size(os.path.join(a.root, "training", "image_02", s, "000000.png"))
        raw_at = {(fr, i3): k for k, (fr, prov, _c, i3, _i2, _rs) in enumerate(o_raw) if i3 >= 0}
        gt_by_frame = {}
        for k in range(len(gt)):
            gt_by_frame.setdefault(int(gt.frame[k]), []).append(k)
        raw_by_frame = {}
        for k in range(len(raw)):
            raw_by_frame.setdefault(int(raw.frame[k]), []).append(k)
        for k, (fr, prov, cam, i3, i2, rs) in enumerate(o_ref):
            if prov != "refined" or rs != 1:
                continue
            kb = raw_at.get((fr, i3))
            if kb is None:
                continue
            typ = ref.type[k]
            box2 = rrc.get(fr, [])[i2] if 0 <= i2 < len(rrc.get(fr, [])) else None
            if box2 is None:
                continue
            rect = raw.box2d[kb]
            depth = raw.xyz[kb][2]
            nearer = [raw.box2d[j] for j in raw_by_frame.get(fr, []) if j != kb and raw.xyz[j][2] < depth
                      and raw.box2d[j][2] > raw.box2d[j][0]]
            hh, ww, ll = raw.hwl[kb]
            rec = {"seq": s, "frame": fr, "type": typ,
                   "border": bool(box2[0] <= 2 or box2[1] <= 2 or box2[2] >= w - 3 or box2[3] >= h - 3),
                   "occluded": covered_share(box2, nearer) > 0.2,
                   "loose2d": iou2d(rect, box2) < 0.7,
                   "ratio": abs(ll / ww - MU_LW.get(typ, 0.0)) > 0.3 if typ in MU_LW else False,
                   "far": float(np.hypot(raw.xyz[kb][0], raw.xyz[kb][2])) > 40.0,
                   "iou2d_before": iou2d(rect, box2)}
            # the object: the ground truth of the class overlapping the unrefined box most
            cand = [g for g in gt_by_frame.get(fr, []) if gt.type[g] == typ]
            best, bi = -1, 0.0
            if cand:
                n = len(cand)
                _, i_raw = ke.pair_overlaps(np.repeat(raw.xyz[kb:kb + 1], n, 0), np.repeat(raw.hwl[kb:kb + 1], n, 0),
                                            np.repeat(raw.ry[kb:kb + 1], n, 0), gt.xyz[cand], gt.hwl[cand], gt.ry[cand])
                j = int(np.argmax(i_raw))
                if i_raw[j] >= 0.1:
                    best, bi = cand[j], float(i_raw[j])
            if best < 0:
                rec["fp"] = True
                recs.append(rec)
                continue
            _, i_ref = ke.pair_overlaps(ref.xyz[k:k + 1], ref.hwl[k:k + 1], ref.ry[k:k + 1],
                                        gt.xyz[best:best + 1], gt.hwl[best:best + 1], gt.ry[best:best + 1])
            rec.update({"fp": False, "iou_before": bi, "iou_after": float(i_ref[0]),
                        "precise": bi >= 0.7, "gt_trunc": float(gt.trunc[best]) > 0, "gt_occ": int(gt.occ[best]) >= 1,
                        "dxy": float(np.hypot(*(ref.xyz[k][[0, 2]] - raw.xyz[kb][[0, 2]]))),
                        "dyaw": float(abs(ke_wrap(ref.ry[k] - raw.ry[kb]))),
                        "dl_rel": float(ref.hwl[k][2] / ll - 1.0),
                        "err_xy_before": float(np.hypot(*(raw.xyz[kb][[0, 2]] - gt.xyz[best][[0, 2]]))),
                        "err_xy_after": float(np.hypot(*(ref.xyz[k][[0, 2]] - gt.xyz[best][[0, 2]])))})
            recs.append(rec)
    return recs


def ke_wrap(x):
    return (x + np.pi) % (2 * np.pi) - np.pi


CAUSES = ("border", "occluded", "loose2d", "ratio", "far", "precise", "gt_trunc", "gt_occ")


def summarise(recs, typ):
    rows = []
    tp = [r for r in recs if not r["fp"] and r["type"] == typ]
    subsets = [("all", tp)] + [(c, [r for r in tp if r.get(c)]) for c in CAUSES] + \
        [("none", [r for r in tp if not any(r.get(c) for c in ("border", "occluded", "loose2d", "ratio", "far"))])]
    for name, sub in subsets:
        if not sub:
            rows.append((name, 0, 0, 0, 0, None, None))
            continue
        d = np.array([r["iou_after"] - r["iou_before"] for r in sub])
        rows.append((name, len(sub), int((d > 0.01).sum()), int((d < -0.01).sum()), int((np.abs(d) <= 0.01).sum()),
                     float(np.median(d)), float(d.mean())))
    return rows, len([r for r in recs if r["fp"] and r["type"] == typ])


def extent_bias(root, seqs):
    """RRC's 2D boxes against the labels' 2D boxes (the annotated extent) of the same class, IoU >= 0.7:
    the median ratio of width and height (1: RRC neither looser nor tighter than the object's extent)."""
    out = {}
    for typ in ("car", "pedestrian"):
        rw, rh, du, dv = [], [], [], []
        for si, s in enumerate(seqs):
            gt = ke.read_kitti_file(os.path.join(root, "training", "label_02", s + ".txt"), si, False)
            cls = "Car" if typ == "car" else "Pedestrian"
            path = os.path.join(root, "detections", "rrc", cls, s + ".txt")
            if not os.path.exists(path):
                continue
            by = {}
            for k in range(len(gt)):
                if gt.type[k] == typ:
                    by.setdefault(int(gt.frame[k]), []).append(gt.box2d[k])
            for ln in open(path):
                p = ln.replace(",", " ").split()
                if len(p) != 6 or float(p[5]) < 0.5:
                    continue
                b = [float(v) for v in p[1:5]]
                best, bi = None, 0.7
                for g in by.get(int(p[0]), []):
                    i = iou2d(b, g)
                    if i >= bi:
                        best, bi = g, i
                if best is None:
                    continue
                rw.append((b[2] - b[0]) / max(best[2] - best[0], 1e-3))
                rh.append((b[3] - b[1]) / max(best[3] - best[1], 1e-3))
                du.append(0.5 * (b[0] + b[2] - best[0] - best[2]))
                dv.append(0.5 * (b[1] + b[3] - best[1] - best[3]))
        if rw:
            out[typ] = {"n": len(rw), "width_ratio_median": float(np.median(rw)),
                        "height_ratio_median": float(np.median(rh)),
                        "width_ratio_p10_p90": [float(np.percentile(rw, 10)), float(np.percentile(rw, 90))],
                        "height_ratio_p10_p90": [float(np.percentile(rh, 10)), float(np.percentile(rh, 90))],
                        "centre_du_median_px": float(np.median(du)), "centre_dv_median_px": float(np.median(dv))}
    return out


IOU_TH = {"car": 0.7, "pedestrian": 0.5}


def agreement_rows(recs, typ):
    """By the IoU of the 2D box with the detection's projected rectangle (what the gate reads): boxes, mean
    change of 3D IoU, and the boxes the refine pushed across the class's AP threshold, up and down."""
    tp = [r for r in recs if not r["fp"] and r["type"] == typ]
    th = IOU_TH.get(typ, 0.5)
    rows = []
    for lo, hi in ((0.0, 0.5), (0.5, 0.7), (0.7, 0.8), (0.8, 0.9), (0.9, 1.01)):
        sub = [r for r in tp if lo <= r["iou2d_before"] < hi]
        if not sub:
            continue
        d = np.array([r["iou_after"] - r["iou_before"] for r in sub])
        up = sum(1 for r in sub if r["iou_before"] < th <= r["iou_after"])
        down = sum(1 for r in sub if r["iou_after"] < th <= r["iou_before"])
        rows.append((f"[{lo:.1f}, {min(hi, 1.0):.1f}{']' if hi > 1 else ')'}", len(sub), float(d.mean()), up, down))
    return rows


def markdown(det, recs, args_txt):
    out = [f"### refine on {det} (good-kitti {args_txt or 'defaults'}, --no-track vs --no-track --no-refine)", ""]
    for typ in ("car", "pedestrian"):
        rows, n_fp = summarise(recs, typ)
        if rows[0][1] == 0:
            continue
        out += [f"{typ.capitalize()}: {rows[0][1]} refined boxes with a ground-truth object, {n_fp} without one", "",
                "| cause | boxes | better | worse | same | median dIoU3D | mean dIoU3D |", "|---|---:|---:|---:|---:|---:|---:|"]
        for name, n, b, w, sm, med, mean in rows:
            if n == 0:
                out.append(f"| {name} | 0 | | | | | |")
            else:
                out.append(f"| {name} | {n} | {b} | {w} | {sm} | {med:+.4f} | {mean:+.4f} |")
        out += ["", f"{typ.capitalize()} by the agreement of the 2D box with the detection's projection (IoU2D), "
                f"and the boxes pushed across the AP threshold (3D IoU {IOU_TH.get(typ, 0.5)}):", "",
                "| IoU2D | boxes | mean dIoU3D | pushed above | pushed below |", "|---|---:|---:|---:|---:|"]
        for rng, n, mean, up, down in agreement_rows(recs, typ):
            out.append(f"| {rng} | {n} | {mean:+.4f} | {up} | {down} |")
        out.append("")
    return "\n".join(out)


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--good-kitti", required=True)
    p.add_argument("--root", required=True)
    p.add_argument("--det3d", default="pointrcnn")
    p.add_argument("--args", default="", help="extra good-kitti arguments for the refined run")
    p.add_argument("--work", default="/tmp/good-refine-diag")
    p.add_argument("--md")
    p.add_argument("--json")
    a = p.parse_args(argv)
    seqs = cv.seqs_of(a.root)
    extra = shlex.split(a.args)
    tag = "ref" if not extra else "ref_" + "_".join(x.strip("-") for x in extra)
    d_ref = cv.run_candidate(a, a.det3d, tag, ["--no-track"] + extra, seqs, objects=True)
    # the same run without refine: the same matching and keep-or-delete, so every refined box has its unrefined self
    d_raw = cv.run_candidate(a, a.det3d, "raw" + tag[3:], ["--no-track"] + extra + ["--no-refine"], seqs, objects=True)
    recs = analyse(a, seqs, d_ref, d_raw)
    md = markdown(a.det3d, recs, a.args)
    eb = extent_bias(a.root, seqs)
    md += "\n\nRRC's 2D boxes (score >= 0.5) against the labels' 2D boxes (IoU >= 0.7), medians (p10-p90):\n\n" + \
        "| class | pairs | width ratio | height ratio | centre du, dv (px) |\n|---|---:|---|---|---|\n" + \
        "".join(f"| {t} | {v['n']} | {v['width_ratio_median']:.3f} ({v['width_ratio_p10_p90'][0]:.3f}-"
                f"{v['width_ratio_p10_p90'][1]:.3f}) | {v['height_ratio_median']:.3f} "
                f"({v['height_ratio_p10_p90'][0]:.3f}-{v['height_ratio_p10_p90'][1]:.3f}) | "
                f"{v['centre_du_median_px']:+.2f}, {v['centre_dv_median_px']:+.2f} |\n" for t, v in eb.items())
    print(md)
    if a.md:
        open(a.md, "w").write(md + "\n")
    if a.json:
        json.dump(recs, open(a.json, "w"), default=lambda v: v.item() if hasattr(v, "item") else str(v))
    return 0


if __name__ == "__main__":
    sys.exit(main())
