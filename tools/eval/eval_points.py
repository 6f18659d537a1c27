#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""The point-dependent stages (add, the ground term, the ground grid) rung by rung, on the frames with scans.

    eval_points.py GOOD_KITTI --data ../shared/data [--rungs NAME,...|all] [--sets NAME,...] [--out DIR]
                   [--md FILE] [--jobs 2] [--list]

Sets (each a fold of its own; a frame counts only where a LiDAR scan exists, velodyne/ or velodyne_reduced/):
  0000      KITTI tracking 0000, all 154 frames (reduced scans), PointRCNN + RRC
  0001      KITTI tracking 0001 frames 0-30 (full 64-beam scans), PointRCNN + RRC
  singles   KITTI tracking 0007 55/93/302, 0009 151, 0020 611/723 (reduced scans), PointRCNN + RRC
  obj-val   KITTI object val frames (8, reduced scans): Point-GNN Car (a Car-only 3D detector) + F-PointNet 2D
  obj-train KITTI object train frames (12, reduced scans): no 3D detections, F-PointNet 2D (add alone; the 2D
            detector was likely trained on these frames)
The whole sequence runs (the tracker needs none here: every rung has --no-track), and only the frames with a
scan are scored. Per rung, set and class (Car, Pedestrian, Cyclist): AP R40 3D / BEV moderate, centre-distance
AP (mean over 0.5/1/2/4 m), the recall reached at the class IoU (3D and BEV, moderate GT), the recall at 1 m and
0.5 m BEV centre distance (moderate GT, one-to-one, nearest first), the moderate GT count, and for the added
cuboids: how many, how many hit a GT box of their class (2D IoU >= 0.5), and their depth error (camera z, m)
median / p90. A rung's added cuboids are also paired with the 'no sweep' rung's (same frame and 2D box): the
depth error before and after the sweep on the same boxes.
"""
import argparse
import concurrent.futures
import json
import os
import subprocess
import sys
import tempfile

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
sys.path.insert(0, os.path.join(HERE, "..", "common"))
import crossval  # noqa: E402
import kitti_eval  # noqa: E402
import shared_data  # noqa: E402

CLASSES = ("Car", "Pedestrian", "Cyclist")
SETS = {
    "0000": ("pointrcnn", {"0000": None}),
    "0001": ("pointrcnn", {"0001": range(0, 31)}),
    "singles": ("pointrcnn", {"0007": (55, 93, 302), "0009": (151,), "0020": (611, 723)}),
    # KITTI object frames (good-kitti --layout object, F-PointNet 2D): val with Point-GNN Car, train with no 3D
    "obj-val": ("pointgnn", "val"),
    "obj-train": ("none", "train"),
}
# Every rung spelt out (--no-track: the stages alone), so that the names keep their meaning when defaults change.
# 'defaults' is today's default; 'add-no-sweep' is its initial cuboid (before the sweep).
DEF_ADD = ["--add-mode", "paper", "--add-z", "reseat", "--add-bottom-margin", "2", "--add-yaw-points", "0",
           "--add-score-scale", "0.5"]
RUNGS = {
    "no-add": ["--no-add"],
    "add-no-sweep": DEF_ADD + ["--add-mode", "none"],
    "defaults": DEF_ADD,
    "alg1-paper": ["--add-mode", "paper", "--add-z", "keep", "--add-bottom-margin", "-1", "--add-yaw-points", "0",
                   "--add-score-scale", "0.5"],
    "old-default": ["--add-mode", "paper", "--add-z", "reseat", "--add-bottom-margin", "-1", "--add-yaw-points", "0",
                    "--add-score-scale", "0.5"],
    "score-1": DEF_ADD + ["--add-score-scale", "1"],
    "no-trunc": DEF_ADD + ["--add-bottom-margin", "-1"],
    "yaw-points": DEF_ADD + ["--add-yaw-points", "30"],
    "yaw-points-score-1": DEF_ADD + ["--add-yaw-points", "30", "--add-score-scale", "1"],
    "both-ways": DEF_ADD + ["--add-mode", "both"],
    "ground-w0": DEF_ADD + ["--w-ground", "0"],
    "ground-w0.5": DEF_ADD + ["--w-ground", "0.5"],
    "ground-w1": DEF_ADD + ["--w-ground", "1"],
    "ground-w4": DEF_ADD + ["--w-ground", "4"],
    "ground-plane": DEF_ADD + ["--no-ground", "--refine-on-plane"],
    "no-refine": DEF_ADD + ["--no-refine"],
}
BASE = ["--no-track"]


def scan_frames(training, seq, frames, n_frames):
    cand = range(n_frames) if frames is None else frames
    return sorted(f for f in cand if shared_data.scan_path(training, seq, f)[0] is not None)


def is_object(set_name):
    return isinstance(SETS[set_name][1], str)


def run(good_kitti, root, seq, det3d, out_dir, flags):
    """One good-kitti run: a tracking sequence seq under root, or (seq = 'obj-...') an object frame list."""
    os.makedirs(out_dir, exist_ok=True)
    if seq.startswith("obj-"):
        cmd = [good_kitti, "--layout", "object", "--root", root, "--frames", SETS[seq][1], "--det3d", det3d,
               "--det2d", "fpointnet", "--out", os.path.join(out_dir, seq)]
    else:
        cmd = [good_kitti, "--root", root, "--seq", seq, "--det3d", det3d, "--det2d", "rrc",
               "--out", os.path.join(out_dir, f"{seq}.txt")]
    cmd += ["--objects", os.path.join(out_dir, f"{seq}.obj"), "--stats", os.path.join(out_dir, f"{seq}.stats")] + \
        BASE + flags
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode != 0:
        raise RuntimeError(" ".join(cmd) + "\n" + r.stderr)
    return crossval.read_stats(os.path.join(out_dir, f"{seq}.stats"))


def centre_recall(cd, dist):
    """Share of the moderate GT of a class (kitti_eval's own difficulty flags) with a detection of the class
    within dist (BEV, one-to-one, nearest first)."""
    g_ign, _ = cd.flags("moderate")
    gg, dd = cd.g.subset(g_ign == 0), cd.d
    hit = 0
    for k in np.unique(gg.key):
        gi = np.flatnonzero(gg.key == k)
        di = np.flatnonzero(dd.key == k)
        if len(di) == 0:
            continue
        dm = np.hypot(gg.xyz[gi, 0][:, None] - dd.xyz[di, 0][None, :], gg.xyz[gi, 2][:, None] - dd.xyz[di, 2][None, :])
        hit += len(kitti_eval.nearest_pairs(dm, dist))
    return (100.0 * hit / len(gg)) if len(gg) else None


def added_boxes(out_dir, seq, keep):
    """[(frame, idx_2d, class, box2d, cam z)] of the added cuboids in the scored frames."""
    res = []
    with open(os.path.join(out_dir, f"{seq}.txt")) as r, open(os.path.join(out_dir, f"{seq}.obj")) as o:
        objs = [line.split() for line in o if not line.startswith("#")]
        for line, ob in zip(r, objs):
            p = line.split()
            fr = int(p[0])
            if ob[1] != "added" or fr not in keep:
                continue
            res.append((fr, int(ob[4]), p[2], [float(x) for x in p[6:10]], float(p[15]), float(p[16])))
    return res


def gt_boxes(root, seq):
    gt = {}
    with open(os.path.join(root, "training", "label_02", f"{seq}.txt")) as f:
        for line in f:
            p = line.split()
            if len(p) >= 17 and p[2] in CLASSES:
                gt.setdefault(int(p[0]), []).append((p[2], [float(x) for x in p[6:10]], float(p[15]), float(p[16])))
    return gt


def depth_errors(added, gt):
    """{(frame, idx_2d): (class, |dz|, yaw error modulo pi)} for the added cuboids that hit a GT box of their
    class (2D IoU >= 0.5)."""
    out = {}
    for fr, j, c, b2, z, ry in added:
        best = max(((kitti_eval.iou2d(b2, g[1]), g) for g in gt.get(fr, []) if g[0] == c), default=(0.0, None))
        if best[0] >= 0.5:
            dy = abs((ry - best[1][3] + np.pi / 2) % np.pi - np.pi / 2)
            out[(fr, j)] = (c, abs(z - best[1][2]), float(np.degrees(dy)))
    return out


def object_rows(folder, ids):
    """The lines of folder/NNNNNN.txt for the object frames ids, as tracking-format columns (frame, -1, ...)."""
    rows = []
    for fr in ids:
        with open(os.path.join(folder, f"{fr:06d}.txt")) as f:
            rows += [[str(fr), "-1"] + line.split() for line in f if line.strip()]
    return rows


def set_boxes(data, set_name, rung_dir):
    """(seqmap, GT, detections, added cuboids, GT rows per key) of one set, truncation as a fraction."""
    det3d, seqs = SETS[set_name]
    if is_object(set_name):
        root = os.path.join(data, "kitti_object")
        ids = kitti_eval.object_frames(root, seqs)
        seqmap = kitti_eval.object_seqmap(ids)
        gt = kitti_eval.load_object_groundtruth(root, seqmap)
        det = kitti_eval.load_object_results(os.path.join(rung_dir, set_name), seqmap, warn=lambda m: None)
        rows = object_rows(os.path.join(rung_dir, set_name), ids)
        with open(os.path.join(rung_dir, f"{set_name}.obj")) as o:
            prov = [line.split() for line in o if not line.startswith("#")]
        if len(rows) != len(prov) or any(int(p[0]) != int(ob[0]) for p, ob in zip(rows, prov)):
            raise RuntimeError(f"{rung_dir}/{set_name}: the result lines and the --objects lines disagree")
        added = [(f"{set_name}/{int(p[0])}", int(ob[4]), p[2], [float(x) for x in p[6:10]], float(p[15]),
                  float(p[16])) for p, ob in zip(rows, prov) if ob[1] == "added"]
        gtr = {}
        for p in object_rows(os.path.join(root, "training", "label_2"), ids):
            if p[2] in CLASSES:
                gtr.setdefault(f"{set_name}/{int(p[0])}", []).append(
                    (p[2], [float(x) for x in p[6:10]], float(p[15]), float(p[16])))
        return seqmap, gt, det, added, gtr, len(ids)
    root = os.path.join(data, "kitti_tracking")
    training = os.path.join(root, "training")
    seqmap = kitti_eval.read_seqmap(root, list(seqs))
    keep = {s: set(scan_frames(training, s, seqs[s], b)) for s, a, b in seqmap}
    gt = kitti_eval.load_groundtruth(root, seqmap)
    det = kitti_eval.load_results(rung_dir, seqmap, warn=lambda m: None)

    def in_scan(b):
        return np.array([f in keep[seqmap[s][0]] for s, f in zip(b.seq.tolist(), b.frame.tolist())], bool) \
            if len(b) else np.zeros(0, bool)

    gt, det = gt.subset(in_scan(gt)), det.subset(in_scan(det))
    tm = kitti_eval.DEFAULT_TRUNC_MAP  # tracking levels -> fractions, as kitti_eval's tracking default
    gt.trunc = np.array([tm.get(t, 1.0) for t in gt.trunc.tolist()], dtype=float)
    added, gtr = [], {}
    for s in seqs:
        for fr, j, c, b2, z, ry in added_boxes(rung_dir, s, keep[s]):
            added.append((f"{s}/{fr}", j, c, b2, z, ry))
        for fr, g in gt_boxes(root, s).items():
            gtr[f"{s}/{fr}"] = g
    return seqmap, gt, det, added, gtr, sum(len(v) for v in keep.values())


def score_set(data, set_name, rung_dir):
    """Metrics of one set (or a list of sets, pooled) in one rung's output folder."""
    names = [set_name] if isinstance(set_name, str) else list(set_name)
    seqmap, gts, dets, added, gtr, n_frames = [], [], [], [], {}, 0
    for n in names:
        sm, g, d, ad, gr, nf = set_boxes(data, n, rung_dir)
        g.seq = g.seq + len(seqmap)
        d.seq = d.seq + len(seqmap)
        seqmap += [(f"{n}:{q}", a, b) for q, a, b in sm]
        gts.append(g)
        dets.append(d)
        added += ad
        gtr.update(gr)
        n_frames += nf
    gt, det = kitti_eval.Boxes.concat(gts), kitti_eval.Boxes.concat(dets)
    protocol = kitti_eval.Protocol(trunc_map=None)
    res = kitti_eval.evaluate_boxes(gt, det, seqmap, CLASSES, False, protocol)
    out = {"frames": n_frames, "classes": {}, "added": {}, "depth": {}}
    for c in CLASSES:
        r = res["pooled"][c]
        row = {"n_gt": r["3d"]["moderate"]["n_gt"]}
        for m in ("3d", "bev"):
            row[f"{m}_mod"] = r[m]["moderate"]["ap"]
            rec = r[m]["moderate"]["recall"]
            row[f"{m}_recall"] = 100.0 * max(rec) if row["n_gt"] else None
        row["cd"] = r["center_distance"]["mean"]
        cd = kitti_eval.ClassData(c, gt, det, protocol)
        row["r1m"] = centre_recall(cd, 1.0)
        row["r05m"] = centre_recall(cd, 0.5)
        out["classes"][c] = row
    for _, _, c, _, _, _ in added:
        out["added"][c] = out["added"].get(c, 0) + 1
    for (key, j), v in depth_errors(added, gtr).items():
        out["depth"][f"{key}/{j}"] = v
    return out


def render(a, names, sets, work):
    """The frame with the most added cuboids of each set, in the first rung that adds any, over the first rung."""
    os.makedirs(a.png, exist_ok=True)
    plot = os.path.join(HERE, "plot_kitti.py")
    for s in sets:
        for n in names:
            sm, _, _, added, _, _ = set_boxes(a.data, s, os.path.join(work, n))
            if not added:
                continue
            per = {}
            for key, *_ in added:
                per[key] = per.get(key, 0) + 1
            key = max(sorted(per), key=lambda k: per[k])
            q, fr = key.split("/")
            out = os.path.join(a.png, f"points_{s}_{q}_{int(fr):06d}.png")
            if is_object(s):
                cmd = [sys.executable, plot, "--layout", "object", "--root", os.path.join(a.data, "kitti_object"),
                       "--frame", fr, "--fused", os.path.join(work, n, s), "--objects",
                       os.path.join(work, n, f"{s}.obj"), "--baseline", os.path.join(work, names[0], s)]
            else:
                cmd = [sys.executable, plot, "--root", os.path.join(a.data, "kitti_tracking"), "--seq", q,
                       "--frame", fr, "--fused", os.path.join(work, n, f"{q}.txt"), "--objects",
                       os.path.join(work, n, f"{q}.obj"), "--baseline", os.path.join(work, names[0], f"{q}.txt")]
            subprocess.run(cmd + ["--out", out], check=True, capture_output=True)
            print(f"eval_points: {out} ({per[key]} added, rung {n})")
            break


def set_score(r):
    vals = []
    for c in CLASSES:
        row = r["classes"][c]
        if row["n_gt"] and None not in (row["3d_mod"], row["bev_mod"], row["cd"]):
            vals.append((row["3d_mod"] + row["bev_mod"] + row["cd"]) / 3.0)
    return float(np.mean(vals)) if vals else None


def pct(vals, q):
    return float(np.percentile(vals, q)) if len(vals) else None


def fmt(x, nd=2):
    return "n/a" if x is None else f"{x:.{nd}f}"


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("good_kitti")
    ap.add_argument("--data", required=True)
    ap.add_argument("--rungs", default="all", help="comma-separated rung names, or all (see --list)")
    ap.add_argument("--sets", default=",".join(SETS))
    ap.add_argument("--extra", default="", help="more good-kitti arguments for every rung")
    ap.add_argument("--rung", action="append", default=[], metavar="NAME=ARGS",
                    help="an extra rung (repeatable): NAME=good-kitti arguments")
    ap.add_argument("--out", help="work folder (default: a temporary one)")
    ap.add_argument("--md", help="also write the tables to this file")
    ap.add_argument("--thresholds", choices=("official", "spaced"), default="official",
                    help="AP's score thresholds: the official rule (default), or a diagnostic that does not "
                         "force the last TP's score in (kitti_eval.get_thresholds_spaced; not a KITTI figure)")
    ap.add_argument("--json", help="write every figure to this file")
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--png", metavar="DIR", help="render, per set, the frame with the most added cuboids of the "
                                                "first rung that adds (plot_kitti.py; the first rung as baseline)")
    ap.add_argument("--list", action="store_true", help="print the rungs and exit")
    ap.add_argument("--choose", metavar="R1,R2,...",
                    help="leave-one-set-out choice among these rungs (the first is the reference, it wins ties): "
                         "per fold the rung with the best pooled score on the other sets, scored on the held-out "
                         "one; score = mean over the classes with GT of (3D mod + BEV mod + CD AP) / 3; a rung "
                         "competes only if it is not below the reference on any leave-one-more-out subset of the "
                         "training sets (the stability rule of crossval.py)")
    ap.add_argument("--no-stable", action="store_true", help="--choose without the stability rule")
    ap.add_argument("--allow-harm", action="store_true",
                    help="--choose without the no-harm rule (a rung competes only if no class's 3D or BEV moderate "
                         "AP, pooled over the training sets, is below the reference's by more than --harm-tol)")
    ap.add_argument("--harm-tol", type=float, default=0.05, help="AP points (default 0.05)")
    a = ap.parse_args()
    if a.thresholds == "spaced":
        kitti_eval.get_thresholds = kitti_eval.get_thresholds_spaced
        print("eval_points: --thresholds spaced: a diagnostic, not the official AP", file=sys.stderr)
    rungs = dict(RUNGS)
    for spec in a.rung:
        name, _, args = spec.partition("=")
        rungs[name] = args.split()
    if a.list:
        for k, v in rungs.items():
            print(f"{k}: {' '.join(BASE + v)}")
        return 0
    rc = shared_data.missing(os.path.join(a.data, "kitti_tracking", "training", "velodyne_reduced"))
    if rc is not None:
        return rc
    names = list(rungs) if a.rungs == "all" else a.rungs.split(",")
    names += [s.partition("=")[0] for s in a.rung if s.partition("=")[0] not in names]
    sets = a.sets.split(",")
    work = a.out or tempfile.mkdtemp(prefix="good_points_")
    extra = a.extra.split()
    jobs = []
    for n in names:
        for s in sets:
            det3d, seqs = SETS[s]
            for q in ([s] if is_object(s) else seqs):
                jobs.append((n, s, q, det3d))
    print(f"eval_points: {len(names)} rungs x {len(sets)} sets ({len(jobs)} good-kitti runs) in {work}", flush=True)
    with concurrent.futures.ThreadPoolExecutor(max_workers=a.jobs) as ex:
        futs = {ex.submit(run, a.good_kitti, os.path.join(a.data, "kitti_object" if q.startswith("obj-") else
                                                          "kitti_tracking"), q, det3d,
                          os.path.join(work, n), rungs[n] + extra): (n, q) for n, s, q, det3d in jobs}
        for k, fu in enumerate(concurrent.futures.as_completed(futs), 1):
            fu.result()
            if k % 10 == 0 or k == len(futs):
                print(f"  {k}/{len(futs)} runs done", flush=True)
    res = {n: {s: score_set(a.data, s, os.path.join(work, n)) for s in sets} for n in names}
    if len(sets) > 1:
        for n in names:
            res[n]["pooled"] = score_set(a.data, sets, os.path.join(work, n))
    lines = []
    for s in sets + (["pooled"] if len(sets) > 1 else []):
        fr = res[names[0]][s]["frames"]
        lines.append(f"### {s} ({fr} frames with a scan)\n")
        lines.append("| rung | class | GT mod | 3D mod | BEV mod | CD AP | 3D recall | BEV recall | <=1 m | <=0.5 m "
                     "| added | hit GT | depth err med / p90 (m) | yaw err med (deg) |")
        lines.append("|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---|---:|")
        for c in CLASSES:
            for n in names:
                r = res[n][s]
                row = r["classes"][c]
                if not row["n_gt"]:
                    continue
                de = [v[1] for v in r["depth"].values() if v[0] == c]
                ye = [v[2] for v in r["depth"].values() if v[0] == c]
                lines.append(f"| {n} | {c} | {row['n_gt']} | {fmt(row['3d_mod'])} | {fmt(row['bev_mod'])} | "
                             f"{fmt(row['cd'])} | {fmt(row['3d_recall'])} | {fmt(row['bev_recall'])} | "
                             f"{fmt(row['r1m'])} | {fmt(row['r05m'])} | {r['added'].get(c, 0)} | {len(de)} | "
                             f"{fmt(pct(de, 50))} / {fmt(pct(de, 90))} | {fmt(pct(ye, 50), 1)} |")
        lines.append("")
    if "add-no-sweep" in names:
        lines.append("### Depth error of the same added cuboids before (add-no-sweep) and after each rung's sweep\n")
        lines.append("| rung | class | paired | before med / p90 (m) | after med / p90 (m) |")
        lines.append("|---|---|---:|---|---|")
        for n in names:
            if n in ("no-add", "add-no-sweep"):
                continue
            for c in CLASSES:
                b, t = [], []
                for s in sets:
                    d0, d1 = res["add-no-sweep"][s]["depth"], res[n][s]["depth"]
                    for k in d1:
                        if k in d0 and d1[k][0] == c:  # (class, depth error, yaw error)
                            b.append(d0[k][1])
                            t.append(d1[k][1])
                if b:
                    lines.append(f"| {n} | {c} | {len(b)} | {fmt(pct(b, 50))} / {fmt(pct(b, 90))} | "
                                 f"{fmt(pct(t, 50))} / {fmt(pct(t, 90))} |")
        lines.append("")
    if a.choose:
        cands = a.choose.split(",")
        lines.append("### Leave-one-set-out choice (score: mean over classes of (3D mod + BEV mod + CD AP) / 3"
                     + ("" if a.no_stable else "; stability rule") + ("" if a.allow_harm else
                                                                      f"; no-harm rule, {a.harm_tol} AP") + ")\n")
        lines.append("| held out | chosen on the others | held-out score | reference's | gain |")
        lines.append("|---|---|---:|---:|---:|")
        for held in sets:
            train = [s for s in sets if s != held]
            tr = {n: set_score(score_set(a.data, train, os.path.join(work, n))) for n in cands}
            ok = set(cands)
            if not a.no_stable:  # the stability rule of crossval.py: not below the reference on any
                for t in train:  # leave-one-more-out subset of the training sets
                    sub = [x for x in train if x != t]
                    sc = {n: set_score(score_set(a.data, sub, os.path.join(work, n))) for n in cands}
                    ok = {n for n in ok if n == cands[0] or (sc[n] or 0.0) >= (sc[cands[0]] or 0.0)}
            if not a.allow_harm:  # no class's 3D or BEV moderate AP below the reference's on the training sets
                ref = score_set(a.data, train, os.path.join(work, cands[0]))["classes"]
                for n in list(ok):
                    if n == cands[0]:
                        continue
                    cl = score_set(a.data, train, os.path.join(work, n))["classes"]
                    if any(ref[c]["n_gt"] and (cl[c][m] or 0.0) < (ref[c][m] or 0.0) - a.harm_tol
                           for c in CLASSES for m in ("3d_mod", "bev_mod")):
                        ok.discard(n)
            best = max(sorted(ok, key=cands.index),
                       key=lambda n: (tr[n] if tr[n] is not None else -1, -cands.index(n)))
            hs, hr = set_score(res[best][held]), set_score(res[cands[0]][held])
            lines.append(f"| {held} | {best} | {fmt(hs)} | {fmt(hr)} | "
                         f"{fmt(None if hs is None or hr is None else hs - hr)} |")
        lines.append("")
    if a.png:
        render(a, names, sets, work)
    text = "\n".join(lines)
    print(text)
    if a.md:
        with open(a.md, "w") as f:
            f.write(text + "\n")
    if a.json:
        with open(a.json, "w") as f:
            json.dump({"rungs": {n: rungs[n] for n in names}, "results": res}, f, indent=1)
    return 0


if __name__ == "__main__":
    sys.exit(main())
