#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""An AB3DMOT-equivalent tracker (reference for the C tracker, lib/track).

Written from the description of AB3DMOT v2 (Weng et al., xinshuoweng/AB3DMOT, model.py / kalman_filter.py;
nothing copied): one tracker per class; 10-state Kalman filter (x, y, z, yaw, l, w, h, dx, dy, dz) with a
constant velocity of one frame, P0 = 10 I with 1e4 on the velocity, Q = I with 0.01 on the velocity,
R = I (filterpy's Joseph-form update); AB3DMOT's orientation correction (a detection more than 90 degrees
from the track turns the track by pi); affinity giou_3d (or dist_3d) for every pair; Hungarian
(scipy.optimize.linear_sum_assignment on -affinity) or greedy, then pairs below the threshold dropped;
birth of every unmatched detection; output of the filtered box of tracks with time_since_update < max_age
and hits >= min_hits (or frame_count <= min_hits); death when time_since_update >= max_age. Per-class
settings are AB3DMOT's for KITTI PointRCNN: Car hungarian giou_3d -0.2 min_hits 3 max_age 2;
Pedestrian greedy giou_3d -0.4 1 4; Cyclist hungarian dist_3d 6 3 4.

Input: KITTI-tracking result files (18 columns, camera coordinates, e.g. good-kitti --no-track output);
output: the same format with track ids and the filtered boxes (2D box = the projected 3D box, clipped).

    ab3dmot_ref.py --root ../shared/data/kitti_tracking --dets DIR --out DIR [--seqs 0001,...]
                   [--classes Car,Pedestrian,Cyclist] [--assign default|greedy|hungarian] [--time]
"""
import argparse
import math
import os
import sys
import time

import numpy as np
from scipy.optimize import linear_sum_assignment
from shapely.geometry import MultiPoint, Polygon

PARAMS = {  # class: (assign, metric, threshold, min_hits, max_age)
    "Car": ("hungarian", "giou_3d", -0.2, 3, 2),
    "Pedestrian": ("greedy", "giou_3d", -0.4, 1, 4),
    "Cyclist": ("hungarian", "dist_3d", 6.0, 3, 4),
}


def wrap(a):
    a = math.fmod(a + math.pi, 2.0 * math.pi)
    if a < 0:
        a += 2.0 * math.pi
    return a - math.pi


class Calib:
    """KITTI calibration as tools/common/kitti_io.c reads it: P2, T_cam_lidar = R0_rect * Tr_velo_to_cam."""

    def __init__(self, path):
        kv = {}
        for line in open(path):
            if ":" in line:
                k, v = line.split(":", 1)
                kv[k.strip()] = np.array([float(x) for x in v.split()])
        self.P2 = kv["P2"].reshape(3, 4)
        R0 = np.eye(4)
        R0[:3, :3] = (kv.get("R0_rect") if "R0_rect" in kv else kv["R_rect"]).reshape(3, 3)
        Tr = np.eye(4)
        Tr[:3, :] = (kv.get("Tr_velo_to_cam") if "Tr_velo_to_cam" in kv else kv["Tr_velo_cam"]).reshape(3, 4)
        self.T_cam_lidar = R0 @ Tr
        self.T_lidar_cam = np.linalg.inv(self.T_cam_lidar)
        self.M = self.P2 @ self.T_cam_lidar  # pixels from the LiDAR frame

    # the conversions of kitti_cam_to_lidar / kitti_lidar_to_cam (tools/common/kitti_io.c)
    def cam_to_box(self, x, y, z, h, w, l, ry):
        p = self.T_lidar_cam @ np.array([x, y - 0.5 * h, z, 1.0])
        d = self.T_lidar_cam[:3, :3] @ np.array([math.cos(ry), 0.0, -math.sin(ry)])
        return np.array([p[0], p[1], p[2], wrap(math.atan2(d[1], d[0])), l, w, h])

    def box_to_cam(self, b):
        X, Y, Z, yaw, l, w, h = b
        p = self.T_cam_lidar @ np.array([X, Y, Z, 1.0])
        d = self.T_cam_lidar[:3, :3] @ np.array([math.cos(yaw), math.sin(yaw), 0.0])
        return p[0], p[1] + 0.5 * h, p[2], h, w, l, wrap(math.atan2(-d[2], d[0]))

    def project(self, b, w_img, h_img, w_near=0.1):
        """Image rectangle of the cuboid (LiDAR frame), the edges clipped at the near plane, clipped to the
        image; None when nothing is in front of the camera."""
        fp = footprint(b)
        z0, z1 = b[2] - b[6] / 2, b[2] + b[6] / 2
        corners = [np.array([x, y, z, 1.0]) for z in (z0, z1) for (x, y) in fp]
        q = [self.M @ c for c in corners]
        edges = [(0, 1), (1, 2), (2, 3), (3, 0), (4, 5), (5, 6), (6, 7), (7, 4), (0, 4), (1, 5), (2, 6), (3, 7)]
        pts = [p for p in q if p[2] >= w_near]
        for i, j in edges:
            a, c = q[i], q[j]
            if (a[2] - w_near) * (c[2] - w_near) < 0:
                t = (w_near - a[2]) / (c[2] - a[2])
                pts.append(a + t * (c - a))
        if not pts:
            return None
        us = [p[0] / p[2] for p in pts]
        vs = [p[1] / p[2] for p in pts]
        u0, v0 = max(min(us), 0.0), max(min(vs), 0.0)
        u1, v1 = min(max(us), w_img), min(max(vs), h_img)
        if u1 <= u0 or v1 <= v0:
            return None
        return u0, v0, u1, v1


def footprint(b):
    c, s = math.cos(b[3]), math.sin(b[3])
    hl, hw = b[4] / 2.0, b[5] / 2.0
    return [(b[0] + c * dx - s * dy, b[1] + s * dx + c * dy) for dx, dy in ((hl, hw), (-hl, hw), (-hl, -hw), (hl, -hw))]


def giou_3d(a, b, fa, fb):
    pa, pb = Polygon(fa), Polygon(fb)
    inter = pa.intersection(pb).area
    za0, za1 = a[2] - a[6] / 2, a[2] + a[6] / 2
    zb0, zb1 = b[2] - b[6] / 2, b[2] + b[6] / 2
    i3 = inter * max(0.0, min(za1, zb1) - max(za0, zb0))
    u3 = a[4] * a[5] * a[6] + b[4] * b[5] * b[6] - i3
    c3 = MultiPoint(fa + fb).convex_hull.area * (max(za1, zb1) - min(za0, zb0))
    return i3 / u3 - (c3 - u3) / c3


class KF:
    F = np.eye(10)
    F[0, 7] = F[1, 8] = F[2, 9] = 1.0
    H = np.eye(7, 10)
    Q = np.eye(10)
    Q[7:, 7:] *= 0.01
    R = np.eye(7)

    def __init__(self, z, tid, info):
        self.x = np.zeros(10)
        self.x[:7] = z
        self.P = np.eye(10)
        self.P[7:, 7:] *= 1000.0
        self.P *= 10.0
        self.id, self.info = tid, info
        self.hits, self.time_since_update = 1, 0

    def predict(self):
        self.x = self.F @ self.x
        self.P = self.F @ self.P @ self.F.T + self.Q
        self.x[3] = wrap(self.x[3])
        self.time_since_update += 1

    def update(self, z):
        z = z.copy()
        # AB3DMOT's orientation correction: keep the residual within 90 degrees
        tp, to = wrap(self.x[3]), wrap(z[3])
        if math.pi / 2 < abs(to - tp) < 3 * math.pi / 2:
            tp = wrap(tp + math.pi)
        if abs(to - tp) >= 3 * math.pi / 2:
            tp += 2 * math.pi if to > 0 else -2 * math.pi
        self.x[3], z[3] = tp, to
        y = z - self.H @ self.x
        S = self.H @ self.P @ self.H.T + self.R
        K = self.P @ self.H.T @ np.linalg.inv(S)
        self.x = self.x + K @ y
        I_KH = np.eye(10) - K @ self.H
        self.P = I_KH @ self.P @ I_KH.T + K @ self.R @ K.T
        self.x[3] = wrap(self.x[3])


def greedy(cost):
    """AB3DMOT's greedy matching: pairs in ascending cost, each row and column once."""
    order = np.argsort(cost, axis=None, kind="stable")
    used_r, used_c, out = set(), set(), []
    for k in order:
        r, c = divmod(int(k), cost.shape[1])
        if r not in used_r and c not in used_c:
            used_r.add(r)
            used_c.add(c)
            out.append((r, c))
    return out


class Tracker:
    def __init__(self, cls, assign=None):
        self.assign, self.metric, self.thr, self.min_hits, self.max_age = PARAMS[cls]
        if assign in ("greedy", "hungarian"):
            self.assign = assign
        self.trks, self.frame_count, self.next_id = [], 0, 1

    def affinity(self, dets, preds):
        A = np.zeros((len(dets), len(preds)))
        fd = [footprint(d) for d in dets]
        fp = [footprint(p) for p in preds]
        for i, d in enumerate(dets):
            for j, p in enumerate(preds):
                if self.metric == "giou_3d":
                    A[i, j] = giou_3d(d, p, fd[i], fp[j])
                else:
                    A[i, j] = -float(np.linalg.norm(d[:3] - p[:3]))
        return A

    def step(self, dets, infos):
        """dets: list of 7-vectors; returns [(box7, id, info)]"""
        self.frame_count += 1
        for t in self.trks:
            t.predict()
        preds = [t.x[:7].copy() for t in self.trks]
        matched = []
        if dets and preds:
            A = self.affinity(dets, preds)
            if self.assign == "hungarian":
                r, c = linear_sum_assignment(-A)
                pairs = list(zip(r.tolist(), c.tolist()))
            else:
                pairs = greedy(-A)
            thr = self.thr if self.metric != "dist_3d" else -self.thr
            matched = [(d, t) for d, t in pairs if A[d, t] >= thr]
        md = {d for d, _ in matched}
        for d, t in matched:
            self.trks[t].time_since_update = 0
            self.trks[t].hits += 1
            self.trks[t].update(dets[d])
            self.trks[t].info = infos[d]
        for d in range(len(dets)):
            if d not in md:
                self.trks.append(KF(dets[d], self.next_id, infos[d]))
                self.next_id += 1
        out = []
        for t in self.trks:
            if t.time_since_update < self.max_age and (t.hits >= self.min_hits or self.frame_count <= self.min_hits):
                out.append((t.x[:7].copy(), t.id, t.info))
        self.trks = [t for t in self.trks if t.time_since_update < self.max_age]
        return out


def read_results(path, calib):
    """{frame: [(cls, box7 in the LiDAR frame, score)]}"""
    per = {}
    if not os.path.exists(path):
        return per
    for line in open(path):
        f = line.split()
        if len(f) < 17:
            continue
        fr, cls = int(f[0]), f[2]
        h, w, l, x, y, z, ry = (float(v) for v in f[10:17])
        sc = float(f[17]) if len(f) > 17 else 1.0
        per.setdefault(fr, []).append((cls, calib.cam_to_box(x, y, z, h, w, l, ry), sc))
    return per


def n_frames(root, seq):
    for line in open(os.path.join(root, "seqmaps", "dev.seqmap")):
        p = line.split()
        if p and p[0] == seq:
            return int(p[3])
    raise ValueError(seq)


def run_seq(root, seq, det_dir, classes, assign):
    """Returns (lines, seconds spent in the trackers, frames)."""
    calib = Calib(os.path.join(root, "training", "calib", seq + ".txt"))
    dets = read_results(os.path.join(det_dir, seq + ".txt"), calib)
    nf = n_frames(root, seq)
    trackers = {c: Tracker(c, assign) for c in classes}
    lines, t_track = [], 0.0
    for fr in range(nf):
        rows = dets.get(fr, [])
        for c in classes:
            d = [r[1] for r in rows if r[0] == c]
            info = [r[2] for r in rows if r[0] == c]
            t0 = time.perf_counter()
            res = trackers[c].step(d, info)
            t_track += time.perf_counter() - t0
            for box, tid, sc in res:
                cam = calib.box_to_cam(box)
                r = calib.project(box, 1242.0, 375.0)  # good-kitti's size where no image is at hand
                x1, y1, x2, y2 = r if r is not None else (0.0, 0.0, 0.0, 0.0)
                alpha = wrap(cam[6] - math.atan2(cam[0], cam[2]))
                lines.append(f"{fr} {tid} {c} -1 -1 {alpha:.6f} {x1:.4f} {y1:.4f} {x2:.4f} {y2:.4f} "
                             f"{cam[3]:.6f} {cam[4]:.6f} {cam[5]:.6f} {cam[0]:.6f} {cam[1]:.6f} {cam[2]:.6f} "
                             f"{cam[6]:.6f} {sc:.9g}\n")
    return lines, t_track, nf


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--root", required=True)
    ap.add_argument("--dets", required=True, help="folder of SEQ.txt detections (KITTI tracking result format)")
    ap.add_argument("--out", required=True)
    ap.add_argument("--seqs")
    ap.add_argument("--classes", default="Car,Pedestrian,Cyclist")
    ap.add_argument("--assign", default="default", choices=["default", "greedy", "hungarian"])
    ap.add_argument("--time", action="store_true", help="print the tracking time per frame")
    a = ap.parse_args()
    seqs = a.seqs.split(",") if a.seqs else [l.split()[0] for l in open(os.path.join(a.root, "seqmaps", "dev.seqmap")) if l.strip()]
    os.makedirs(a.out, exist_ok=True)
    for s in seqs:
        lines, t, nf = run_seq(a.root, s, a.dets, a.classes.split(","), a.assign)
        with open(os.path.join(a.out, s + ".txt"), "w") as f:
            f.writelines(lines)
        if a.time:
            print(f"seq {s} frames {nf} track_ms_per_frame {1000.0 * t / nf:.4f}", flush=True)


if __name__ == "__main__":
    sys.exit(main())
