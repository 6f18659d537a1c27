#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""The ground grid on real scans with ground truth: KITTI tracking 0001 frames 0-30 and KITTI object
000000. For each scan: the share of the points inside ground-truth boxes (the lowest 0.1 m of each box
excluded: wheels touch the road) whose height above the local ground exceeds --thr, and the error
between each box's bottom and z_ground under its centre; with --patchwork the same figures from
Patchwork++ (PyPI pypatchworkpp) and both times per scan.

    eval_ground.py GOOD_GROUND --data ../shared/data [--thr 0.2] [--patchwork]
"""
import argparse
import os
import subprocess
import sys
import tempfile
import time

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from plot_kitti import read_calib  # noqa: E402  (P2, T_cam_lidar, T_lidar_cam)


def boxes(label_path, T_lidar_cam, frame=None):
    out = []
    for line in open(label_path):
        f = line.split()
        if frame is not None:
            if int(f[0]) != frame:
                continue
            f = f[2:]
        if f[0] not in ("Car", "Van", "Truck", "Pedestrian", "Cyclist", "Tram"):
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


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("good_ground")
    ap.add_argument("--data", required=True)
    ap.add_argument("--thr", type=float, default=0.1, help="non-ground: height above the local ground (m)")
    ap.add_argument("--patchwork", action="store_true")
    ap.add_argument("--extra", default="", help="more good-ground arguments, e.g. '--slope 0.15 --tol 0.1'")
    ap.add_argument("--check", action="store_true",
                    help="exit 1 unless >= 99 %% of the in-box points are non-ground and the median error <= 0.08 m; "
                         "exit 77 (skipped) without the data unless GOOD_NO_SKIP is set")
    a = ap.parse_args()
    if a.check:
        sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "common"))
        import shared_data
        rc = shared_data.missing(os.path.join(a.data, "kitti_tracking", "training", "velodyne"))
        if rc is not None:
            return rc
    tr = os.path.join(a.data, "kitti_tracking", "training")
    scans = [(os.path.join(tr, "velodyne", "0001", f"{i:06d}.bin"), os.path.join(tr, "label_02", "0001.txt"),
              os.path.join(tr, "calib", "0001.txt"), i) for i in range(31)]
    ob = os.path.join(a.data, "kitti_object", "training")
    scans.append((os.path.join(ob, "velodyne", "000000.bin"), os.path.join(ob, "label_2", "000000.txt"),
                  os.path.join(ob, "calib", "000000.txt"), None))
    pw = None
    if a.patchwork:
        import pypatchworkpp
        params = pypatchworkpp.Parameters()
        params.verbose = False
        pw = pypatchworkpp.patchworkpp(params)
    res = {"good": dict(n_in=0, n_ng=0, err=[], t=[]), "patchwork++": dict(n_in=0, n_ng=0, err=[], t=[])}
    with tempfile.TemporaryDirectory() as tmp:
        for scan, label, cal, frame in scans:
            pts = np.fromfile(scan, dtype=np.float32).reshape(-1, 4)
            T = read_calib(cal)[2]
            bx = boxes(label, T, frame)
            q = os.path.join(tmp, "q.txt")
            with open(q, "w") as fq:
                for b in bx:
                    fq.write(f"{b['c'][0]} {b['c'][1]}\n")
            hp = os.path.join(tmp, "h.f32")
            t0 = time.perf_counter()
            out = subprocess.run([a.good_ground, "--points", scan, "--query", q, "--heights", hp, "--bench", "5"] + a.extra.split(),
                                 capture_output=True, text=True, check=True)
            ms = float(out.stderr.split("grid ")[1].split(" ms")[0])
            res["good"]["t"].append(ms)
            zg = np.array([float(x) for x in out.stdout.split()]) if bx else np.zeros(0)
            h = np.fromfile(hp, dtype=np.float32)
            for b, z in zip(bx, zg):
                res["good"]["err"].append(abs(b["c"][2] - z))
                m = inside(pts, b)
                res["good"]["n_in"] += int(m.sum())
                res["good"]["n_ng"] += int((h[m] > a.thr).sum())
            if pw is not None:
                t0 = time.perf_counter()
                pw.estimateGround(pts)
                res["patchwork++"]["t"].append((time.perf_counter() - t0) * 1e3)
                ground = pw.getGround()
                # ground points as a set: a point is non-ground unless Patchwork++ returned it as ground
                gset = set(map(tuple, np.round(ground[:, :3], 4)))
                is_ground = np.array([tuple(p) in gset for p in np.round(pts[:, :3], 4)])
                for b in bx:
                    m = inside(pts, b)
                    res["patchwork++"]["n_in"] += int(m.sum())
                    res["patchwork++"]["n_ng"] += int((~is_ground[m]).sum())
                    near = ground[(np.hypot(ground[:, 0] - b["c"][0], ground[:, 1] - b["c"][1]) < 2.0)]
                    if len(near):
                        res["patchwork++"]["err"].append(abs(b["c"][2] - np.median(near[:, 2])))
    print(f"{len(scans)} scans (KITTI tracking 0001 frames 0-30, KITTI object 000000), non-ground threshold "
          f"{a.thr} m above the local ground, the lowest 0.1 m of each box excluded")
    print("| method | points in GT boxes | classified non-ground | box bottom vs ground: median / p90 (m) | ms per scan |")
    print("|---|---:|---:|---:|---:|")
    for k, r in res.items():
        if not r["t"]:
            continue
        e = np.array(r["err"])
        print(f"| {k} | {r['n_in']} | {100.0 * r['n_ng'] / max(r['n_in'], 1):.2f} % | "
              f"{np.median(e):.3f} / {np.percentile(e, 90):.3f} | {np.mean(r['t']):.2f} |")
    if a.check:
        g = res["good"]
        share = 100.0 * g["n_ng"] / max(g["n_in"], 1)
        med = float(np.median(np.array(g["err"])))
        ok = share >= 99.0 and med <= 0.08
        print(f"{'ok' if ok else 'FAIL'}: non-ground {share:.2f} % (>= 99), median error {med:.3f} m (<= 0.08)")
        return 0 if ok else 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
