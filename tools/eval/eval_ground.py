#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""The ground grid on every real scan with ground truth: KITTI tracking (velodyne/: 0001 frames 0-30, full
64-beam scans; velodyne_reduced/: 0000 every frame, 0007 / 0009 / 0020 single frames, the points inside the
left image only) and KITTI object (velodyne/000000, velodyne_reduced/ for 20 frames). Each frame's scan is
the full one where it exists, else the reduced one (shared_data.scan_path). For each scan: the share of the
points inside ground-truth boxes (the lowest 0.1 m of each box excluded: wheels touch the road) whose
height above the local ground exceeds --thr, and the error between each box's bottom and z_ground under its
centre; with --patchwork the same figures from Patchwork++ (PyPI pypatchworkpp) and both times per scan.
Figures per set (tracking / object) and scan kind (full / reduced), and per kind over both sets.

    eval_ground.py GOOD_GROUND --data ../shared/data [--thr 0.1] [--patchwork] [--check]
"""
import argparse
import glob
import os
import subprocess
import sys
import tempfile
import time

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "common"))
from plot_kitti import read_calib  # noqa: E402  (P2, T_cam_lidar, T_lidar_cam)
import shared_data  # noqa: E402

KIND = {"velodyne": "full", "velodyne_reduced": "reduced"}
CLASSES = ("Car", "Van", "Truck", "Pedestrian", "Cyclist", "Tram")
# --check: per scan kind, the least share of in-box points classified non-ground (%) and the largest
# median box-bottom error (m). Measured 2026-12-17 (docs/stages/ground.md): full scans 99.74 % / 0.065 m,
# reduced 99.63 % / 0.035 m; the limits leave a margin of about 0.25 point and 0.01 m (the issue's
# targets, 99 % and 0.08 m, are looser).
CHECK = {"full": (99.5, 0.075), "reduced": (99.4, 0.045)}


def boxes(label_path, T_lidar_cam, frame=None):
    out = []
    for line in open(label_path):  # text mode: CRLF files read as LF
        f = line.split()
        if not f:
            continue
        if frame is not None:
            if int(f[0]) != frame:
                continue
            f = f[2:]
        if f[0] not in CLASSES:
            continue
        h, w, l = map(float, f[8:11])
        x, y, z, ry = map(float, f[11:15])
        bottom = T_lidar_cam @ np.array([x, y, z, 1.0])
        d = T_lidar_cam[:3, :3] @ np.array([np.cos(ry), 0, -np.sin(ry)])
        out.append(dict(c=bottom[:3], l=l, w=w, h=h, yaw=np.arctan2(d[1], d[0])))
    return out


def inside(pts, b, skip_bottom=0.1):
    dx, dy = pts[:, 0] - b["c"][0], pts[:, 1] - b["c"][1]
    c, s = np.cos(b["yaw"]), np.sin(b["yaw"])
    lx, ly = c * dx + s * dy, -s * dx + c * dy
    dz = pts[:, 2] - b["c"][2]
    return (np.abs(lx) <= b["l"] / 2) & (np.abs(ly) <= b["w"] / 2) & (dz >= skip_bottom) & (dz <= b["h"])


def frames_in(folder):
    return sorted(int(os.path.basename(p)[:-4]) for p in glob.glob(os.path.join(folder, "*.bin")))


def all_scans(data):
    """(set, kind, scan, label, calib, frame filter for the label file or None, name) of every scan with
    ground truth: tracking sequences then object frames, full scans first per frame."""
    out = []
    tr = os.path.join(data, "kitti_tracking", "training")
    seqs = sorted({os.path.basename(p) for k in ("velodyne", "velodyne_reduced")
                   for p in glob.glob(os.path.join(tr, k, "*")) if os.path.isdir(p)})
    for seq in seqs:
        label, cal = os.path.join(tr, "label_02", f"{seq}.txt"), os.path.join(tr, "calib", f"{seq}.txt")
        if not (os.path.exists(label) and os.path.exists(cal)):
            continue
        frames = sorted(set(frames_in(os.path.join(tr, "velodyne", seq))) |
                        set(frames_in(os.path.join(tr, "velodyne_reduced", seq))))
        for f in frames:
            path, kind = shared_data.scan_path(tr, seq, f)
            out.append(("tracking", KIND[kind], path, label, cal, f, f"{seq}/{f:06d}"))
    ob = os.path.join(data, "kitti_object", "training")
    frames = sorted(set(frames_in(os.path.join(ob, "velodyne"))) | set(frames_in(os.path.join(ob, "velodyne_reduced"))))
    for f in frames:
        path, kind = shared_data.scan_path(ob, None, f)
        label, cal = os.path.join(ob, "label_2", f"{f:06d}.txt"), os.path.join(ob, "calib", f"{f:06d}.txt")
        if os.path.exists(label) and os.path.exists(cal):
            out.append(("object", KIND[kind], path, label, cal, None, f"{f:06d}"))
    return out


def new_stats():
    return dict(n_scan=0, n_box=0, n_in=0, n_ng=0, err=[], t=[])


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("good_ground")
    ap.add_argument("--data", required=True)
    ap.add_argument("--thr", type=float, default=0.1, help="non-ground: height above the local ground (m)")
    ap.add_argument("--patchwork", action="store_true")
    ap.add_argument("--extra", default="", help="more good-ground arguments, e.g. '--slope 0.15 --tol 0.1'")
    ap.add_argument("--kind", choices=("full", "reduced"), help="only the scans of this kind")
    ap.add_argument("--check", action="store_true",
                    help="exit 1 unless, per scan kind, the non-ground share and the median error are within "
                         + ", ".join(f"{k}: >= {v[0]} %% / <= {v[1]} m" for k, v in CHECK.items())
                         + "; exit 77 (skipped) without the data unless GOOD_NO_SKIP is set")
    a = ap.parse_args()
    if a.check:
        rc = shared_data.missing(os.path.join(a.data, "kitti_tracking", "training", "velodyne"))
        if rc is not None:
            return rc
    scans = [s for s in all_scans(a.data) if a.kind is None or s[1] == a.kind]
    pw = None
    methods = ["good"]
    if a.patchwork:
        import pypatchworkpp
        params = pypatchworkpp.Parameters()
        params.verbose = False
        pw = pypatchworkpp.patchworkpp(params)
        methods.append("patchwork++")
    res = {m: {} for m in methods}  # method -> (set, kind) -> stats
    with tempfile.TemporaryDirectory() as tmp:
        q, hp = os.path.join(tmp, "q.txt"), os.path.join(tmp, "h.f32")
        for set_, kind, scan, label, cal, frame, _name in scans:
            pts = np.fromfile(scan, dtype=np.float32).reshape(-1, 4)
            bx = boxes(label, read_calib(cal)[2], frame)
            masks = [inside(pts, b) for b in bx]
            with open(q, "w") as fq:
                for b in bx:
                    fq.write(f"{b['c'][0]} {b['c'][1]}\n")
            out = subprocess.run([a.good_ground, "--points", scan, "--query", q, "--heights", hp, "--bench", "5"]
                                 + a.extra.split(), capture_output=True, text=True, check=True)
            g = res["good"].setdefault((set_, kind), new_stats())
            g["t"].append(float(out.stderr.split("grid ")[1].split(" ms")[0]))
            g["n_scan"] += 1
            g["n_box"] += len(bx)
            zg = np.array([float(x) for x in out.stdout.split()]) if bx else np.zeros(0)
            h = np.fromfile(hp, dtype=np.float32)
            for b, z, m in zip(bx, zg, masks):
                g["err"].append(abs(b["c"][2] - z))
                g["n_in"] += int(m.sum())
                g["n_ng"] += int((h[m] > a.thr).sum())
            if pw is not None:
                r = res["patchwork++"].setdefault((set_, kind), new_stats())
                t0 = time.perf_counter()
                pw.estimateGround(pts)
                r["t"].append((time.perf_counter() - t0) * 1e3)
                r["n_scan"] += 1
                r["n_box"] += len(bx)
                ground = pw.getGround()
                # ground points as a set: a point is non-ground unless Patchwork++ returned it as ground
                gset = set(map(tuple, np.round(ground[:, :3], 4)))
                is_ground = np.array([tuple(p) in gset for p in np.round(pts[:, :3], 4)])
                for b, m in zip(bx, masks):
                    r["n_in"] += int(m.sum())
                    r["n_ng"] += int((~is_ground[m]).sum())
                    near = ground[(np.hypot(ground[:, 0] - b["c"][0], ground[:, 1] - b["c"][1]) < 2.0)]
                    if len(near):
                        r["err"].append(abs(b["c"][2] - np.median(near[:, 2])))

    def merged(m, kind):
        s = new_stats()
        for (_set, k), v in res[m].items():
            if kind is None or k == kind:
                for f in ("n_scan", "n_box", "n_in", "n_ng"):
                    s[f] += v[f]
                s["err"] += v["err"]
                s["t"] += v["t"]
        return s

    groups = [(f"{s} {k}", (s, k)) for s in ("tracking", "object") for k in ("full", "reduced")
              if (s, k) in res["good"]]
    groups += [(f"all {k}", k) for k in ("full", "reduced") if any(g[1] == k for g in res["good"])]
    print(f"{len(scans)} scans, non-ground threshold {a.thr} m above the local ground, the lowest 0.1 m of each "
          "box excluded; ms per scan: good-ground --bench 5 (mean of 5 builds), Patchwork++ one call")
    print("| scans | method | scans | GT boxes | points in GT boxes | classified non-ground | "
          "box bottom vs ground: median / p90 (m) | ms per scan |")
    print("|---|---|---:|---:|---:|---:|---:|---:|")
    summary = {}
    for title, key in groups:
        for m in methods:
            r = res[m][key] if isinstance(key, tuple) else merged(m, key)
            if not r["t"]:
                continue
            e = np.array(r["err"]) if r["err"] else np.array([np.nan])
            share = 100.0 * r["n_ng"] / max(r["n_in"], 1)
            summary[(title, m)] = (share, float(np.median(e)), float(np.mean(r["t"])))
            print(f"| {title} | {m} | {r['n_scan']} | {r['n_box']} | {r['n_in']} | {share:.2f} % | "
                  f"{np.median(e):.3f} / {np.percentile(e, 90):.3f} | {np.mean(r['t']):.2f} |")
    if pw is not None:
        for title, _key in groups:
            if (title, "good") in summary and (title, "patchwork++") in summary:
                tg, tp = summary[(title, "good")][2], summary[(title, "patchwork++")][2]
                print(f"{title}: good {tg:.3f} ms, Patchwork++ {tp:.2f} ms per scan: {tp / tg:.1f}x")
    if a.check:
        ok = True
        for kind, (min_share, max_med) in CHECK.items():
            if (f"all {kind}", "good") not in summary:
                continue
            share, med, _t = summary[(f"all {kind}", "good")]
            good = share >= min_share and med <= max_med
            ok = ok and good
            print(f"{'ok' if good else 'FAIL'}: {kind} scans: non-ground {share:.2f} % (>= {min_share}), "
                  f"median error {med:.3f} m (<= {max_med})")
        return 0 if ok else 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
