#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""The tracker's velocities against velocities derived from the ground-truth tracks (issue 14, item 3).

    eval_velocity.py GOOD_KITTI --root ../shared/data/kitti_tracking [--seqs A,B] [--det3d pointrcnn]
                     [--extra "ARGS"] [--half-window K] [--out DIR]

Runs good-kitti per sequence (the tracker on, as by default) with --can-ref, whose lines give each output
object's track id and its velocity on the LiDAR axes, as encoded before the CAN scaling (NaN while not valid). The reference:
each labelled track's geometric centre in the LiDAR frame (label_02 bottom centre + h / 2, through
calib's R0_rect * Tr_velo_to_cam inverse), differentiated over the frame times (10 Hz) by a central
difference over +-K frames (K = 2: smoothed over 5 frames; one-sided where the track starts or ends; no
velocity for a track seen in one frame). good-kitti runs with --oxts auto: where the KITTI tree has the
sequence's oxts (ROOT/training/oxts/SEQ.txt) the tracker gets a pose per frame, written by --poses-out, and
both are over ground on the sensor's axes (the reference's positions differentiated in the fixed frame). The
KITTI in ../shared has no oxts, so there both are relative to the moving sensor. A tracked object is paired
with the nearest labelled object of its class in its frame within 2 m (bird's-eye centre, one-to-one,
nearest first; Car also takes Van). Per class: the paired count, the speed error |v - v_gt| median and p95
(m/s), and over every reported velocity the count above the physical limit (Car 60, Pedestrian 10, Cyclist 20 m/s), how many of those have
no labelled object beside them (paired, 2 m) whose reference speed is over the limit too (a ghost: in the
sensor frame a pedestrian passed at 12 m/s is real), the labelled objects over the limit, and the largest.
Only valid velocities are reported (can-ref gives NaN until the track has estimated its velocity).
"""
import argparse
import os
import subprocess
import sys
import tempfile

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import ab3dmot_ref  # noqa: E402  (its Calib: the LiDAR box of a label, as kitti_io.c converts it)
import kitti_eval  # noqa: E402

CLASS_OF = {0: "Car", 1: "Pedestrian", 2: "Cyclist"}  # good_class_t
GT_NAMES = {"Car": ("Car", "Van"), "Pedestrian": ("Pedestrian",), "Cyclist": ("Cyclist",)}
LIMIT = {"Car": 60.0, "Pedestrian": 10.0, "Cyclist": 20.0}
DT = 0.1  # s, KITTI tracking frames


def read_poses(path):
    """{frame: (R 3x3, t 3)} of good-kitti's --poses-out file (LiDAR(i) -> LiDAR(0)); {} when it has none."""
    out = {}
    if os.path.exists(path):
        for line in open(path):
            p = line.split()
            if len(p) == 13:
                v = np.array([float(x) for x in p[1:]])
                out[int(p[0])] = (v[:9].reshape(3, 3), v[9:])
    return out


def gt_velocities(root, seq, k, poses=None):
    """{frame: [(class, x, y, vx, vy)]} of the labelled objects with a velocity, LiDAR frame. With poses
    ({frame: (R, t)}, LiDAR(i) -> a fixed frame): the velocity over ground, on the sensor's axes of the frame
    (the positions go to the fixed frame, are differentiated there, and the difference is turned back by R^T);
    a frame whose differentiation needs a frame without a pose has none."""
    calib = ab3dmot_ref.Calib(os.path.join(root, "training", "calib", f"{seq}.txt"))
    tracks = {}
    for line in open(os.path.join(root, "training", "label_02", f"{seq}.txt")):
        p = line.split()
        if len(p) < 17 or int(p[1]) < 0:
            continue
        cls = next((c for c, names in GT_NAMES.items() if p[2] in names), None)
        if cls is None:
            continue
        x, y, z, h, w, l, ry = (float(p[i]) for i in (13, 14, 15, 10, 11, 12, 16))
        tracks.setdefault(int(p[1]), (cls, {}))[1][int(p[0])] = calib.cam_to_box(x, y, z, h, w, l, ry)[:3]
    out = {}
    for cls, pos in tracks.values():
        frames = sorted(pos)
        for f in frames:
            a = max((g for g in frames if f - k <= g < f), default=None, key=lambda g: f - g)
            b = max((g for g in frames if f < g <= f + k), default=None, key=lambda g: g - f)
            lo, hi = (a if a is not None else f), (b if b is not None else f)
            if hi == lo:
                continue
            if poses is not None:
                if lo not in poses or hi not in poses or f not in poses:
                    continue
                w_lo = poses[lo][0] @ pos[lo] + poses[lo][1]
                w_hi = poses[hi][0] @ pos[hi] + poses[hi][1]
                v = poses[f][0].T @ ((w_hi - w_lo) / ((hi - lo) * DT))
            else:
                v = (pos[hi] - pos[lo]) / ((hi - lo) * DT)
            out.setdefault(f, []).append((cls, pos[f][0], pos[f][1], v[0], v[1]))
    return out


def tracked(ref_path):
    """{frame: [(class, x, y, vx, vy, var)]} of the output objects with a velocity (track id != 0); var the
    tracker's variance per horizontal component ((m/s)^2; None where the file has no such column)."""
    out = {}
    for line in open(ref_path):
        p = line.split()
        if len(p) < 15 or p[0].startswith("#") or int(p[4]) == 0 or int(p[2]) not in CLASS_OF:
            continue
        vx, vy = float(p[8]), float(p[9])
        if np.isnan(vx) or np.isnan(vy):
            continue
        var = float(p[15]) if len(p) > 15 else None
        out.setdefault(int(p[0]), []).append((CLASS_OF[int(p[2])], float(p[5]), float(p[6]), vx, vy, var))
    return out


def pair(est, gt, cls, dist=2.0, with_ref=False):
    """Speed errors of the class's tracked objects paired with its labelled ones; with_ref: (error, estimated
    speed, reference speed, error^2 / variance or None) tuples."""
    e = [o for o in est if o[0] == cls]
    g = [o for o in gt if o[0] == cls]
    if not e or not g:
        return []
    d = np.hypot(np.array([o[1] for o in e])[:, None] - np.array([o[1] for o in g])[None, :],
                 np.array([o[2] for o in e])[:, None] - np.array([o[2] for o in g])[None, :])
    out = []
    for i, j in kitti_eval.nearest_pairs(d, dist):
        err = float(np.hypot(e[i][3] - g[j][3], e[i][4] - g[j][4]))
        var = e[i][5] if len(e[i]) > 5 else None
        nees = err * err / var if var is not None and var > 0 else None
        out.append((err, float(np.hypot(e[i][3], e[i][4])), float(np.hypot(g[j][3], g[j][4])), nees)
                   if with_ref else err)
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("good_kitti")
    ap.add_argument("--root", help="the KITTI tracking root (required unless --ref-only)")
    ap.add_argument("--seqs", help="comma-separated (default: seqmaps/dev.seqmap)")
    ap.add_argument("--det3d", default="pointrcnn")
    ap.add_argument("--extra", default="", help="more good-kitti arguments")
    ap.add_argument("--half-window", type=int, default=2, help="K of the reference's central difference")
    ap.add_argument("--out", help="work folder (default: a temporary one)")
    ap.add_argument("--ref-only", metavar="CAN_REF",
                    help="only count the reported speeds of a --can-ref file (e.g. good-replay's on the bundled "
                         "log) per class against the limits; no reference")
    a = ap.parse_args()
    if a.ref_only:
        speeds = {c: [] for c in LIMIT}
        for objs in tracked(a.ref_only).values():
            for o in objs:
                speeds[o[0]].append(float(np.hypot(o[3], o[4])))
        print(f"eval_velocity: {a.ref_only}: reported velocities per class\n")
        print("| class | reported | over the limit | largest (m/s) |")
        print("|---|---:|---|---:|")
        for c in LIMIT:
            sp = np.array(speeds[c])
            print(f"| {c} | {len(sp)} | {int((sp > LIMIT[c]).sum())} (> {LIMIT[c]:g} m/s) | "
                  f"{sp.max() if len(sp) else float('nan'):.1f} |")
        return 0
    if a.root is None:
        ap.error("--root is required (or --ref-only)")
    if not os.path.isdir(a.root):
        print(f"SKIPPED: {a.root} not found")
        return 77
    seqs = [s for s, _, _ in kitti_eval.read_seqmap(a.root, a.seqs.split(",") if a.seqs else None)]
    work = a.out or tempfile.mkdtemp(prefix="good_vel_")
    os.makedirs(work, exist_ok=True)
    err = {c: [] for c in LIMIT}
    speeds = {c: [] for c in LIMIT}
    over = {c: {} for c in LIMIT}
    ghosts = {c: 0 for c in LIMIT}     # over the limit, and no labelled object beside it is over it
    nees = {c: [] for c in LIMIT}      # error^2 / the tracker's variance per component, paired objects
    ref_over = {c: 0 for c in LIMIT}   # labelled objects whose reference speed is over the limit
    with_poses = []                    # the sequences with oxts poses: velocities over ground
    for s in seqs:
        ref = os.path.join(work, f"{s}.ref")
        pose_path = os.path.join(work, f"{s}.poses")
        cmd = [a.good_kitti, "--root", a.root, "--seq", s, "--det3d", a.det3d, "--det2d", "rrc",
               "--out", os.path.join(work, f"{s}.txt"), "--can-ref", ref, "--oxts", "auto", "--poses-out", pose_path,
               "--quiet"] + a.extra.split()
        r = subprocess.run(cmd, capture_output=True, text=True)
        if r.returncode != 0:
            print(" ".join(cmd), r.stderr, sep="\n")
            return 1
        poses = read_poses(pose_path)  # the oxts where ROOT/training/oxts/SEQ.txt exists
        if poses:
            with_poses.append(s)
        est, gt = tracked(ref), gt_velocities(a.root, s, a.half_window, poses or None)
        for f, objs in gt.items():
            for o in objs:
                ref_over[o[0]] += float(np.hypot(o[3], o[4])) > LIMIT[o[0]]
        for f, objs in est.items():
            for c in LIMIT:
                trip = pair(objs, gt.get(f, []), c, with_ref=True)
                err[c] += [t[0] for t in trip]
                nees[c] += [t[3] for t in trip if t[3] is not None]
                n_over = sum(1 for o in objs if o[0] == c and np.hypot(o[3], o[4]) > LIMIT[c])
                ghosts[c] += n_over - sum(1 for t in trip if t[1] > LIMIT[c] and t[2] > LIMIT[c])
            for o in objs:
                sp = float(np.hypot(o[3], o[4]))
                speeds[o[0]].append(sp)
                if sp > LIMIT[o[0]]:
                    over[o[0]][s] = over[o[0]].get(s, 0) + 1
    frame = ("sensor frame" if not with_poses else "over ground" if len(with_poses) == len(seqs) else
             f"over ground on {','.join(with_poses)} (oxts), else the sensor frame")
    print(f"eval_velocity: {len(seqs)} sequences, {a.det3d} + rrc, reference: central difference over "
          f"+-{a.half_window} frames of the labelled tracks ({frame})\n")
    calib = []
    print("| class | paired | speed error median (m/s) | p95 | reported | over the limit | of them with no labelled "
          "object over it beside | reference over the limit | largest (m/s) |")
    print("|---|---:|---:|---:|---:|---|---:|---:|---:|")
    for c in LIMIT:
        e, sp = np.array(err[c]), np.array(speeds[c])
        n_over = sum(over[c].values())
        nz = np.array(nees[c])
        calib.append(f"| {c} | {len(nz)} | {100.0 * (nz <= 5.991).mean() if len(nz) else float('nan'):.1f} % | "
                     f"{np.median(nz) if len(nz) else float('nan'):.2f} |")
        where = ", ".join(f"{s} {n}" for s, n in sorted(over[c].items()))
        print(f"| {c} | {len(e)} | {np.median(e) if len(e) else float('nan'):.2f} | "
              f"{np.percentile(e, 95) if len(e) else float('nan'):.2f} | {len(sp)} | "
              f"{n_over} (> {LIMIT[c]:g} m/s){': ' + where if where else ''} | {ghosts[c]} | {ref_over[c]} | "
              f"{sp.max() if len(sp) else float('nan'):.1f} |")
    print("\nThe variance the tracker reports (velocity_var, per component) against the paired errors: a calibrated "
          "2D Gaussian puts 95 % of |v - v_ref|^2 / var within 5.991 (chi-square, 2 degrees of freedom; the "
          "reference's own error adds to it), with median 1.39.\n")
    print("| class | paired with a variance | within the 95 % ellipse | median error^2 / var |")
    print("|---|---:|---:|---:|")
    print("\n".join(calib))
    return 0


if __name__ == "__main__":
    sys.exit(main())
