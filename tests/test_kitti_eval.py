# SPDX-License-Identifier: MIT
"""Tests of tools/eval/kitti_eval.py:  .venv/bin/python -m pytest -q tests/test_kitti_eval.py  (from /work/main)

Known answers built by hand, the protocol rules one by one, an independent literal per-threshold
implementation of the official eval_class (slow, here only) compared with the fast evaluator on random
scenes and on real data, and the real KITTI tracking labels fed back as detections. Tests that need
../shared/data skip when it is absent; the public-implementation comparison skips unless its package
is importable (see docs/evaluator.md)."""
import importlib.util
import json
import math
import os
import sys
import types

import numpy as np
import pytest
from shapely.geometry import Polygon

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "tools", "eval"))
import kitti_eval as ke  # noqa: E402

ROOT = os.environ.get("KITTI_TRACKING_ROOT")          # default: ../shared/data beside the repository
if ROOT is None:
    ROOT = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "shared", "data",
                                         "kitti_tracking"))
HAVE_DATA = os.path.isfile(os.path.join(ROOT, "seqmaps", "dev.seqmap"))
needs_data = pytest.mark.skipif(not HAVE_DATA, reason=f"KITTI tracking data not found at {ROOT} "
                                "(set KITTI_TRACKING_ROOT); real-data tests skipped")
PRCNN = os.path.join(ROOT, "detections", "pointrcnn")


# ------------------------------------------------------------------------------------------------
# helpers: a tiny synthetic dataset on disk
# ------------------------------------------------------------------------------------------------

def box(frame, x, z, typ="Car", score=1.0, ry=0.0, h=1.5, w=1.6, l=3.9, y=1.6, h2d=60.0, y1=150.0,
        x1=100.0, x2=200.0, trunc=0, occ=0, tid=0):
    return dict(frame=frame, tid=tid, type=typ, trunc=trunc, occ=occ, box2d=(x1, y1, x2, y1 + h2d),
                hwl=(h, w, l), xyz=(x, y, z), ry=ry, score=score)


def dontcare(frame, x1, y1, x2, y2):
    return dict(frame=frame, tid=-1, type="DontCare", trunc=-1, occ=-1, box2d=(x1, y1, x2, y2),
                hwl=(-1000, -1000, -1000), xyz=(-10, -1, -1), ry=-1, score=1.0)


def _line(r, with_score):
    v = [r["frame"], r["tid"], r["type"], r["trunc"], r["occ"], -10, *r["box2d"], *r["hwl"], *r["xyz"], r["ry"]]
    if with_score:
        v.append(r["score"])
    return " ".join(str(x) for x in v) + "\n"


def make_dataset(tmp, gt_rows, det_rows, n_frames=None, seq="0000"):
    """Writes root/seqmaps/dev.seqmap, root/training/label_02/SEQ.txt and res/SEQ.txt; returns (root, res)."""
    root, res = os.path.join(tmp, "root"), os.path.join(tmp, "res")
    os.makedirs(os.path.join(root, "seqmaps"), exist_ok=True)
    os.makedirs(os.path.join(root, "training", "label_02"), exist_ok=True)
    os.makedirs(res, exist_ok=True)
    if n_frames is None:
        n_frames = 1 + max([r["frame"] for r in gt_rows + det_rows] + [0])
    with open(os.path.join(root, "seqmaps", "dev.seqmap"), "w") as f:
        f.write(f"{seq} empty 000000 {n_frames:06d}\n")
    with open(os.path.join(root, "training", "label_02", f"{seq}.txt"), "w") as f:
        f.writelines(_line(r, False) for r in gt_rows)
    with open(os.path.join(res, f"{seq}.txt"), "w") as f:
        f.writelines(_line(r, True) for r in det_rows)
    return root, res


def run(tmp, gt_rows, det_rows, classes=("Car",), **kw):
    root, res = make_dataset(str(tmp), gt_rows, det_rows, kw.pop("n_frames", None))
    return ke.evaluate(root, res, classes=classes, warn=lambda m: None, **kw)


def ap(r, cls="Car", metric="3d", diff="moderate"):
    return r["pooled"][cls][metric][diff]["ap"]


# ------------------------------------------------------------------------------------------------
# geometry
# ------------------------------------------------------------------------------------------------

def iou(a, b):
    """a, b: (x, y, z, h, w, l, ry) -> (bev, 3d)."""
    a, b = np.array([a], float), np.array([b], float)
    bev, d3 = ke.pair_overlaps(a[:, 0:3], a[:, 3:6], a[:, 6], b[:, 0:3], b[:, 3:6], b[:, 6])
    return float(bev[0]), float(d3[0])


def test_iou_self_is_one_and_90_degrees_is_one_third():
    b = (1.0, 1.6, 20.0, 1.5, 2.0, 4.0, 0.3)
    assert iou(b, b) == pytest.approx((1.0, 1.0), abs=1e-12)
    # 4 x 2 footprint and the same turned by 90 deg: intersection 2 x 2 = 4, union 8 + 8 - 4 = 12
    r = (1.0, 1.6, 20.0, 1.5, 2.0, 4.0, 0.3 + math.pi / 2)
    assert iou(b, r) == pytest.approx((1 / 3, 1 / 3), abs=1e-12)
    # same footprint, shifted down by h/2 (y down): height overlap h/2 -> 0.5 / (2 - 0.5)
    s = (1.0, 1.6 + 0.75, 20.0, 1.5, 2.0, 4.0, 0.3)
    assert iou(b, s) == pytest.approx((1.0, 1 / 3), abs=1e-12)


def test_rotation_sign_convention():
    # rotation_y = 0: the length lies along camera +x (a shift of 1 m along x keeps 3/4 of a 4 m box)
    b = (0.0, 1.0, 10.0, 1.5, 1.0, 4.0, 0.0)
    assert iou(b, (1.0, 1.0, 10.0, 1.5, 1.0, 4.0, 0.0))[0] == pytest.approx(3 / 5)
    assert iou(b, (0.0, 1.0, 11.0, 1.5, 1.0, 4.0, 0.0))[0] == pytest.approx(0.0)
    # rotation_y = +45 deg turns about y (down): heading (cos ry, -sin ry) in (x, z), i.e. towards +x, -z.
    # A twin shifted by sqrt(2) m along that heading overlaps (4 - sqrt 2) x 1; with the opposite sign
    # the shift would be across the 1 m width and the boxes would not touch.
    q = math.pi / 4
    a = (0.0, 1.0, 10.0, 1.5, 1.0, 4.0, q)
    inter = 4 - math.sqrt(2)
    assert iou(a, (1.0, 1.0, 9.0, 1.5, 1.0, 4.0, q))[0] == pytest.approx(inter / (8 - inter), abs=1e-12)
    assert iou(a, (1.0, 1.0, 11.0, 1.5, 1.0, 4.0, q))[0] == pytest.approx(0.0, abs=1e-12)
    # the corners themselves: ry = +90 deg puts the length along -z / +z
    c = ke.bev_corners(np.array([[0.0, 0.0]]), np.array([4.0]), np.array([2.0]), np.array([math.pi / 2]))[0]
    assert np.ptp(c[:, 0]) == pytest.approx(2.0) and np.ptp(c[:, 1]) == pytest.approx(4.0)
    assert c[0] == pytest.approx([1.0, -2.0])     # the front-left corner (l/2, w/2) goes to -z


def _clip(subject, clipper):
    """Sutherland-Hodgman clip of a convex polygon by a convex counter-clockwise polygon."""
    def inside(p, a, b):
        return (b[0] - a[0]) * (p[1] - a[1]) - (b[1] - a[1]) * (p[0] - a[0]) >= 0

    def cross(p, q, a, b):
        d1, d2 = (q[0] - p[0], q[1] - p[1]), (b[0] - a[0], b[1] - a[1])
        den = d1[0] * d2[1] - d1[1] * d2[0]
        t = ((a[0] - p[0]) * d2[1] - (a[1] - p[1]) * d2[0]) / den
        return (p[0] + t * d1[0], p[1] + t * d1[1])

    out = list(subject)
    for i in range(len(clipper)):
        a, b = clipper[i], clipper[(i + 1) % len(clipper)]
        inp, out = out, []
        for j in range(len(inp)):
            p, q = inp[j], inp[(j + 1) % len(inp)]
            if inside(q, a, b):
                if not inside(p, a, b):
                    out.append(cross(p, q, a, b))
                out.append(q)
            elif inside(p, a, b):
                out.append(cross(p, q, a, b))
        if not out:
            return 0.0
    return 0.5 * abs(sum(out[i][0] * out[(i + 1) % len(out)][1] - out[(i + 1) % len(out)][0] * out[i][1]
                         for i in range(len(out))))


def _corners_ref(x, z, l, w, ry):
    """Written independently: R_y(ry) applied to the local corner (dx, 0, dz), kept counter-clockwise."""
    R = np.array([[math.cos(ry), math.sin(ry)], [-math.sin(ry), math.cos(ry)]])
    loc = [(l / 2, w / 2), (-l / 2, w / 2), (-l / 2, -w / 2), (l / 2, -w / 2)]
    pts = [tuple(R @ np.array(p) + np.array([x, z])) for p in loc]
    area2 = sum(pts[i][0] * pts[(i + 1) % 4][1] - pts[(i + 1) % 4][0] * pts[i][1] for i in range(4))
    return pts if area2 > 0 else pts[::-1]


def test_iou_against_independent_clipping():
    rng = np.random.default_rng(7)
    for _ in range(300):
        a = (rng.uniform(-2, 2), rng.uniform(0, 2), rng.uniform(8, 12), rng.uniform(0.5, 2), rng.uniform(0.5, 2.5),
             rng.uniform(0.5, 5), rng.uniform(-4, 4))
        b = (a[0] + rng.uniform(-2, 2), a[1] + rng.uniform(-1, 1), a[2] + rng.uniform(-2, 2), rng.uniform(0.5, 2),
             rng.uniform(0.5, 2.5), rng.uniform(0.5, 5), rng.uniform(-4, 4))
        inter = _clip(_corners_ref(a[0], a[2], a[5], a[4], a[6]), _corners_ref(b[0], b[2], b[5], b[4], b[6]))
        bev = inter / (a[4] * a[5] + b[4] * b[5] - inter)
        yo = max(0.0, min(a[1], b[1]) - max(a[1] - a[3], b[1] - b[3]))
        v3 = inter * yo / (a[3] * a[4] * a[5] + b[3] * b[4] * b[5] - inter * yo)
        assert iou(a, b) == pytest.approx((bev, v3), abs=1e-9)


def test_group_pairs():
    ia, jb = ke.group_pairs(np.array([3, 1, 3, 5]), np.array([3, 3, 1, 7, 3]))
    assert list(zip(ia.tolist(), jb.tolist())) == [(0, 0), (0, 1), (0, 4), (1, 2), (2, 0), (2, 1), (2, 4)]


# ------------------------------------------------------------------------------------------------
# known answers
# ------------------------------------------------------------------------------------------------

def test_known_answer_four_cars(tmp_path):
    # One frame, 4 valid GT cars far apart. Detections: 2 TPs with high scores (0.9 on car 0, 0.8 on
    # car 1), 1 FP scoring in between (0.85, nowhere near a car), a TP with a low score (0.3, car 2);
    # car 3 is missed.
    gt = [box(0, x, 20.0) for x in (-12.0, -4.0, 4.0, 12.0)]
    det = [box(0, -12.0, 20.0, score=0.9), box(0, 0.0, 40.0, score=0.85), box(0, -4.0, 20.0, score=0.8),
           box(0, 4.0, 20.0, score=0.3)]
    r = run(tmp_path, gt, det)
    # TP scores v = [0.9, 0.8, 0.3], n_gt = 4. get_thresholds (recall grid 0, 1/40, ...):
    #   i=0: l=1/4, r=2/4, current=0:     (2/4 - 0) < (0 - 1/4)?          no  -> keep 0.9, current = 1/40
    #   i=1: l=2/4, r=3/4, current=1/40:  (3/4 - 1/40) < (1/40 - 2/4)?    no  -> keep 0.8, current = 2/40
    #   i=2: the last one                                                    -> keep 0.3
    # t=0.9: active {0.9}:             tp=1 fp=0 fn=3 -> precision 1
    # t=0.8: active {0.9, 0.85, 0.8}:  tp=2 fp=1 fn=2 -> precision 2/3
    # t=0.3: all active:               tp=3 fp=1 fn=1 -> precision 3/4
    # envelope p[i] = max(p[i:]): p[0] = 1, p[1] = 3/4, p[2] = 3/4, p[3..40] = 0.
    # R40 = (p[1] + ... + p[40]) / 40 * 100 = (3/4 + 3/4) / 40 * 100 = 3.75
    expected = (0.75 + 0.75) / 40 * 100
    assert expected == pytest.approx(3.75)
    for m in ("3d", "bev"):
        for d in ke.DIFFICULTIES:
            res = r["pooled"]["Car"][m][d]
            assert res["thresholds"] == [0.9, 0.8, 0.3]
            assert (res["tp"], res["fp"], res["fn"]) == ([1, 2, 3], [0, 1, 1], [3, 2, 1])
            assert res["precision"][:4] == pytest.approx([1.0, 0.75, 0.75, 0.0])
            assert res["ap"] == pytest.approx(expected, abs=1e-6)


def _one_car_per_frame(n, score0=1.0, step=0.01):
    """n frames, one valid GT car each, its exact copy as a detection with score score0 - i*step."""
    gt = [box(i, 0.0, 20.0) for i in range(n)]
    det = [box(i, 0.0, 20.0, score=score0 - i * step) for i in range(n)]
    return gt, det


def test_known_answer_r40_few_gt_quirk(tmp_path):
    # 10 GT, all found, no FP: every TP score becomes a threshold (recall 0.1, 0.2, ... 1.0 sit on
    # positions 0..9 since the recall step 1/10 outruns 1/40), precision 1 at positions 0..9, 0 beyond:
    # R40 = (p[1] + ... + p[9]) / 40 = 9/40 = 22.5 %, as the official code gives.
    gt, det = _one_car_per_frame(10)
    assert ap(run(tmp_path, gt, det)) == pytest.approx(22.5, abs=1e-9)


def test_known_answer_half_recall(tmp_path):
    # 80 GT (one per frame); the first 40 are found (scores 1.00 ... 0.61), plus 40 FPs with scores
    # below every TP. TP scores v (40) with n_gt = 80: recall step 1/80 is half the 1/40 grid, so
    # get_thresholds keeps i = 0 (current 0 -> 1/40), then i = 1 (l = 2/80 = 1/40), skips i = 2
    # ((3/80 - 2/40) = -1/80 < (2/40 - 3/80) = 1/80), keeps i = 3, ... : i = 0, 1, 3, 5, ..., 39, that is
    # 21 thresholds. At each of them no FP is above the threshold: precision 1 at positions 0..20.
    # R40 = 20 / 40 = 50 %.
    gt = [box(i, 0.0, 20.0) for i in range(80)]
    tps = [box(i, 0.0, 20.0, score=1.0 - i * 0.01) for i in range(40)]
    fps = [box(i, 0.0, 50.0, score=0.5 - i * 0.001) for i in range(40, 80)]
    r = run(tmp_path, gt, tps + fps)
    res = r["pooled"]["Car"]["3d"]["moderate"]
    assert len(res["thresholds"]) == 21
    assert ap(r) == pytest.approx(50.0, abs=1e-9)
    # Now 10 more FPs scoring above every TP: at the threshold of TP i the precision is
    # (i + 1) / (i + 11), largest at the last TP (40 / 50 = 0.8), so the envelope is 0.8 at
    # positions 0..20: R40 = 20 * 0.8 / 40 = 40 %.
    high = [box(i, 0.0, 50.0, score=2.0 + i * 0.01) for i in range(10)]
    assert ap(run(tmp_path, gt, tps + fps + high)) == pytest.approx(40.0, abs=1e-9)


def test_known_answer_last_tp_forced(tmp_path, monkeypatch):
    # The official getThresholds always takes the last TP's score. 160 GT (one per frame), TPs in frames
    # 0-4 with scores 0.9, 0.8, 0.79, 0.78, 0.77, no FP. Recall step 1/160, grid 1/40 = 4/160:
    #   0.9 kept (current 0 -> 4/160); 0.8 (l = 2/160) and 0.79 (3/160) skipped; 0.78 (l = 4/160) kept
    #   (current -> 8/160); 0.77, the last, kept although its recall 5/160 is 3/160 short of the grid.
    # Precision 1 at positions 0..2: R40 = 2 / 40 = 5 %.
    gt = [box(i, 0.0, 20.0) for i in range(160)]
    tps = [box(i, 0.0, 20.0, score=s) for i, s in enumerate((0.9, 0.8, 0.79, 0.78, 0.77))]
    r = run(tmp_path, gt, tps)
    assert r["pooled"]["Car"]["3d"]["moderate"]["thresholds"] == [0.9, 0.78, 0.77]
    assert ap(r) == pytest.approx(5.0, abs=1e-9)
    # One more TP (frame 5, 0.4) below 10 FPs (0.5): 0.77 is no longer last and is skipped (its recall 5/160
    # is further from 8/160 than 6/160), 0.4 is taken with precision 6 / 16: R40 = (1 + 0.375) / 40 = 3.4375 %,
    # lower with one more TP and no FP above any earlier TP (docs/stages/add.md, "Car not below").
    fps = [box(i, 0.0, 50.0, score=0.5) for i in range(10, 20)]
    r = run(tmp_path, gt, tps + fps + [box(5, 0.0, 20.0, score=0.4)])
    assert r["pooled"]["Car"]["3d"]["moderate"]["thresholds"] == [0.9, 0.78, 0.4]
    assert ap(r) == pytest.approx(3.4375, abs=1e-9)
    # The diagnostic get_thresholds_spaced applies the spacing rule to the last TP too: without the tail TP,
    # 0.77 (3/160 from the grid, more than half a step) is not taken: R40 = 1 / 40 = 2.5 %.
    monkeypatch.setattr(ke, "get_thresholds", ke.get_thresholds_spaced)
    r = run(tmp_path, gt, tps)
    assert r["pooled"]["Car"]["3d"]["moderate"]["thresholds"] == [0.9, 0.78]
    assert ap(r) == pytest.approx(2.5, abs=1e-9)


# ------------------------------------------------------------------------------------------------
# protocol rules
# ------------------------------------------------------------------------------------------------

def test_perfect_detections_give_100(tmp_path):
    gt, det = _one_car_per_frame(80)
    r = run(tmp_path, gt, det)
    for m in ("3d", "bev"):
        for d in ke.DIFFICULTIES:
            assert r["pooled"]["Car"][m][d]["ap"] == pytest.approx(100.0, abs=1e-9)


def test_shifted_detection_below_iou_is_fp(tmp_path):
    # shift 1.5 m along the 3.9 m length: BEV IoU = 2.4 / (7.8 - 2.4) = 0.44 < 0.7
    gt = [box(i, 0.0, 20.0) for i in range(80)]
    det = [box(i, 1.5, 20.0, score=1.0 - i * 0.01) for i in range(80)]
    r = run(tmp_path, gt, det)
    for m in ("3d", "bev"):
        res = r["pooled"]["Car"][m]["moderate"]
        assert res["ap"] == 0.0 and res["thresholds"] == []
    # ... while a 0.3 m shift (IoU 3.6 / 4.2 = 0.857) is a TP
    det = [box(i, 0.3, 20.0, score=1.0 - i * 0.01) for i in range(80)]
    assert ap(run(tmp_path, gt, det)) == pytest.approx(100.0)


def test_van_detected_as_car_is_ignored(tmp_path):
    gt, det = _one_car_per_frame(80)
    vans = [box(i, 8.0, 30.0, typ="Van") for i in range(0, 80, 4)]
    van_dets = [box(i, 8.0, 30.0, score=5.0) for i in range(0, 80, 4)]   # labelled Car, on the Van
    assert ap(run(tmp_path, gt + vans, det + van_dets)) == pytest.approx(100.0)
    # control: the same boxes labelled Truck are not a neighbouring class, so these 20 are FPs scoring
    # above every TP: the precision envelope is 80 / 100 everywhere -> 80 %
    trucks = [dict(v, type="Truck") for v in vans]
    assert ap(run(tmp_path, gt + trucks, det + van_dets)) == pytest.approx(80.0)
    # and a Van GT is not a FN when missed
    assert ap(run(tmp_path, gt + vans, det)) == pytest.approx(100.0)


def test_detection_in_dontcare_is_not_fp(tmp_path):
    gt, det = _one_car_per_frame(80)
    # a Car detection far from every GT, its image box inside a DontCare region
    junk = [box(i, -8.0, 45.0, score=5.0, x1=600, x2=640, y1=170, h2d=30) for i in range(0, 80, 2)]
    dcs = [dontcare(i, 590, 160, 650, 210) for i in range(0, 80, 2)]
    assert ap(run(tmp_path, gt + dcs, det + junk)) == pytest.approx(100.0)
    # without the regions: 40 FPs above every TP, precision envelope 80 / 120 -> 66.67 %
    assert ap(run(tmp_path, gt, det + junk)) == pytest.approx(200 / 3)
    assert ap(run(tmp_path, gt + dcs, det + junk, protocol=ke.Protocol(dontcare="off"))) == pytest.approx(200 / 3)
    # official criterion: intersection over the detection's own area > class threshold (0.7 for Car):
    # a box half inside (ratio 0.5) stays a FP for Car
    half = [box(i, -8.0, 45.0, score=5.0, x1=620, x2=680, y1=170, h2d=30) for i in range(0, 80, 2)]
    assert ap(run(tmp_path, gt + dcs, det + half)) == pytest.approx(200 / 3)
    # with --dontcare-thresh 0.4 it is suppressed again
    p = ke.Protocol(dontcare_thresh=0.4)
    assert ap(run(tmp_path, gt + dcs, det + half, protocol=p)) == pytest.approx(100.0)


def test_too_small_detection_is_ignored(tmp_path):
    gt, det = _one_car_per_frame(80)
    tiny = [box(i, -8.0, 45.0, score=5.0, h2d=20.0) for i in range(80)]   # 20 px < 25 px: all levels
    r = run(tmp_path, gt, det + tiny)
    for d in ke.DIFFICULTIES:
        assert ap(r, diff=d) == pytest.approx(100.0)
    mid = [box(i, -8.0, 45.0, score=5.0, h2d=30.0) for i in range(80)]    # 30 px: ignored in easy only
    r = run(tmp_path, gt, det + mid)
    assert ap(r, diff="easy") == pytest.approx(100.0)
    assert ap(r, diff="moderate") == pytest.approx(50.0) and ap(r, diff="hard") == pytest.approx(50.0)


def test_gt_difficulty_filters(tmp_path):
    gt, det = _one_car_per_frame(80)
    extra = [box(i, 8.0, 30.0, h2d=30.0) for i in range(80)]             # small: counts from moderate on
    r = run(tmp_path, gt + extra, det)
    assert ap(r, diff="easy") == pytest.approx(100.0)
    assert r["pooled"]["Car"]["3d"]["moderate"]["n_gt"] == 160
    assert ap(r, diff="moderate") == pytest.approx(50.0)          # recall 1/2, as the half-recall case
    occ = [box(i, 8.0, 30.0, occ=2) for i in range(80)]                  # occluded 2: hard only
    r = run(tmp_path, gt + occ, det)
    assert [r["pooled"]["Car"]["3d"][d]["n_gt"] for d in ke.DIFFICULTIES] == [80, 80, 160]
    unk = [box(i, 8.0, 30.0, occ=3) for i in range(80)]                  # occlusion unknown: never
    r = run(tmp_path, gt + unk, det)
    assert [r["pooled"]["Car"]["3d"][d]["n_gt"] for d in ke.DIFFICULTIES] == [80, 80, 80]
    # truncation levels: by default only level 0 is evaluated; the map 1 -> 0.3 counts level 1 from moderate on
    tr = [box(i, 8.0, 30.0, trunc=1) for i in range(80)] + [box(i, -8.0, 30.0, trunc=2) for i in range(80)]
    r = run(tmp_path, gt + tr, det)
    assert [r["pooled"]["Car"]["3d"][d]["n_gt"] for d in ke.DIFFICULTIES] == [80, 80, 80]
    p = ke.Protocol(trunc_map={0: 0.0, 1: 0.3, 2: 1.0})
    r = run(tmp_path, gt + tr, det, protocol=p)
    assert [r["pooled"]["Car"]["3d"][d]["n_gt"] for d in ke.DIFFICULTIES] == [80, 160, 160]


def test_min_height_boundary(tmp_path):
    # eval.cpp ignores a GT when height < min; the python ports when height <= min
    gt = [box(i, 0.0, 20.0, h2d=40.0) for i in range(80)]
    det = [box(i, 0.0, 20.0, score=1 - i * 0.01, h2d=40.0) for i in range(80)]
    assert run(tmp_path, gt, det)["pooled"]["Car"]["3d"]["easy"]["n_gt"] == 80
    p = ke.Protocol(gt_height_inclusive=True)
    assert run(tmp_path, gt, det, protocol=p)["pooled"]["Car"]["3d"]["easy"]["n_gt"] == 0


# ------------------------------------------------------------------------------------------------
# centre distance
# ------------------------------------------------------------------------------------------------

def test_center_distance_perfect_and_offset(tmp_path):
    gt, det = _one_car_per_frame(20)
    r = run(tmp_path, gt, det)
    cd = r["pooled"]["Car"]["center_distance"]
    assert cd["mean"] == pytest.approx(100.0) and r["center_distance_mAP"] == pytest.approx(100.0)
    # 1.5 m off (in x and z together: 0.9^2 + 1.2^2 = 1.5^2): a match at 2 m and 4 m only
    off = [dict(d, xyz=(d["xyz"][0] + 0.9, d["xyz"][1], d["xyz"][2] + 1.2)) for d in det]
    cd = run(tmp_path, gt, off)["pooled"]["Car"]["center_distance"]
    assert [cd["ap"][k] for k in ("0.5", "1", "2", "4")] == pytest.approx([0.0, 0.0, 100.0, 100.0])
    assert cd["mean"] == pytest.approx(50.0)


def test_center_distance_known_answer(tmp_path):
    # 10 GT, detections by score: TP, FP, TP, TP, then nothing. tp = 1,1,2,3; fp = 0,1,1,1;
    # precision 1, 1/2, 2/3, 3/4 at recall 0.1, 0.1, 0.2, 0.3. np.interp on 101 recall points
    # (right=0): points 0..9 -> 1 (left of the first recall), point 11 onwards on the segment from
    # (0.1, 1/2) to (0.2, 2/3), then to (0.3, 3/4), 0 beyond 0.3. nuScenes keeps points 11..100 (point 10,
    # recall 0.1 itself, is dropped), subtracts 0.1, clips at 0, and divides the mean by 0.9.
    gt = [box(0, x, 20.0) for x in np.arange(10) * 6.0 - 27]
    det = [box(0, -27.0, 20.0, score=0.9), box(0, 0.0, 60.0, score=0.8), box(0, -21.0, 20.0, score=0.7),
           box(0, -15.0, 20.0, score=0.6)]
    cd = run(tmp_path, gt, det)["pooled"]["Car"]["center_distance"]
    rec = np.array([0.1, 0.1, 0.2, 0.3])
    prec = np.array([1, 1 / 2, 2 / 3, 3 / 4])
    grid = np.interp(np.linspace(0, 1, 101), rec, prec, right=0)
    expected = 100 * np.mean(np.clip(grid[11:] - 0.1, 0, None)) / 0.9
    # the same by hand: points 11..19 run from 1/2 to 2/3 linearly, 20..29 from 2/3 to 3/4, 30 is 3/4
    manual = [0.5 + (2 / 3 - 0.5) * (k - 10) / 10 for k in range(11, 20)]
    manual += [2 / 3 + (3 / 4 - 2 / 3) * (k - 20) / 10 for k in range(20, 30)] + [0.75]
    manual = 100 * sum(p - 0.1 for p in manual) / 90 / 0.9
    assert expected == pytest.approx(manual, abs=1e-12)
    for k in ("0.5", "1", "2", "4"):
        assert cd["ap"][k] == pytest.approx(expected, abs=1e-9)


# ------------------------------------------------------------------------------------------------
# an independent, literal per-threshold implementation of the official eval_class
# ------------------------------------------------------------------------------------------------

def _poly(b):
    return Polygon(_corners_ref(b["xyz"][0], b["xyz"][2], b["hwl"][2], b["hwl"][1], b["ry"]))


def ref_overlap(d, g, metric):
    if min(d["hwl"]) <= 0 or min(g["hwl"]) <= 0:
        return 0.0
    inter = _poly(d).intersection(_poly(g)).area
    if metric == "bev":
        return inter / (_poly(d).area + _poly(g).area - inter)
    yo = max(0.0, min(d["xyz"][1], g["xyz"][1]) - max(d["xyz"][1] - d["hwl"][0], g["xyz"][1] - g["hwl"][0]))
    v = inter * yo
    return v / (np.prod(d["hwl"]) + np.prod(g["hwl"]) - v)


def ref_dc_overlap(d, dc):
    a, b = d["box2d"], dc["box2d"]
    w, h = min(a[2], b[2]) - max(a[0], b[0]), min(a[3], b[3]) - max(a[1], b[1])
    if w <= 0 or h <= 0:
        return 0.0
    return w * h / ((a[2] - a[0]) * (a[3] - a[1]))


def ref_clean(cls, gts, dets, diff, trunc_map):
    k = ke.DIFFICULTIES.index(diff)
    ign_g, dcs, ign_d, n_gt = [], [], [], 0
    for g in gts:
        t = g["type"].lower()
        valid = 1 if t == cls.lower() else 0 if (cls.lower(), t) in (("car", "van"), ("pedestrian", "person_sitting")) \
            else -1
        height = g["box2d"][3] - g["box2d"][1]
        trunc = trunc_map.get(g["trunc"], 1.0) if valid >= 0 else 0.0
        ignore = g["occ"] > ke.MAX_OCCLUSION[k] or trunc > ke.MAX_TRUNCATION[k] or height < ke.MIN_HEIGHT[k]
        if valid == 1 and not ignore:
            ign_g.append(0)
            n_gt += 1
        elif valid == 0 or (ignore and valid == 1):
            ign_g.append(1)
        else:
            ign_g.append(-1)
        if t == "dontcare":
            dcs.append(g)
    for d in dets:
        valid = 1 if d["type"].lower() == cls.lower() else -1
        if abs(d["box2d"][1] - d["box2d"][3]) < ke.MIN_HEIGHT[k]:
            ign_d.append(1)
        elif valid == 1:
            ign_d.append(0)
        else:
            ign_d.append(-1)
    return ign_g, dcs, ign_d, n_gt


def ref_stats(cls, gts, dets, dcs, ign_g, ign_d, compute_fp, ov, thr, thresh=0.0, dontcare=True):
    NO = -10000000
    tp = fp = fn = 0
    v = []
    assigned = [False] * len(dets)
    low = [compute_fp and d["score"] < thresh for d in dets]
    for i, g in enumerate(gts):
        if ign_g[i] == -1:
            continue
        det_idx, valid, max_ov, ign_taken = -1, NO, 0.0, False
        for j, d in enumerate(dets):
            if ign_d[j] == -1 or assigned[j] or low[j]:
                continue
            o = ov[i][j]
            if not compute_fp and o > thr and d["score"] > valid:
                det_idx, valid = j, d["score"]
            elif compute_fp and o > thr and (o > max_ov or ign_taken) and ign_d[j] == 0:
                max_ov, det_idx, valid, ign_taken = o, j, 1, False
            elif compute_fp and o > thr and valid == NO and ign_d[j] == 1:
                det_idx, valid, ign_taken = j, 1, True
        if valid == NO and ign_g[i] == 0:
            fn += 1
        elif valid != NO and (ign_g[i] == 1 or ign_d[det_idx] == 1):
            assigned[det_idx] = True
        elif valid != NO:
            tp += 1
            v.append(dets[det_idx]["score"])
            assigned[det_idx] = True
    if compute_fp:
        for j in range(len(dets)):
            if not (assigned[j] or ign_d[j] == -1 or ign_d[j] == 1 or low[j]):
                fp += 1
        nstuff = 0
        if dontcare:
            for dc in dcs:
                for j, d in enumerate(dets):
                    if assigned[j] or ign_d[j] in (-1, 1) or low[j]:
                        continue
                    if ref_dc_overlap(d, dc) > thr:
                        assigned[j] = True
                        nstuff += 1
        fp -= nstuff
    return tp, fp, fn, v


def ref_thresholds(v, n_gt):
    v = sorted(v, reverse=True)
    t, cur = [], 0.0
    for i in range(len(v)):
        lr = (i + 1) / n_gt
        rr = (i + 2) / n_gt if i < len(v) - 1 else lr
        if (rr - cur) < (cur - lr) and i < len(v) - 1:
            continue
        t.append(v[i])
        cur += 1.0 / 40.0
    return t


def ref_eval_class(frames, cls, diff, metric, trunc_map=None, dontcare=True):
    """frames: [(gt rows, det rows)] -> (AP R40, thresholds, tp, fp, fn)."""
    trunc_map = ke.DEFAULT_TRUNC_MAP if trunc_map is None else trunc_map
    thr = ke.IOU_THRESH[cls.lower()]
    cleaned, v, n_gt = [], [], 0
    for gts, dets in frames:
        ign_g, dcs, ign_d, n = ref_clean(cls, gts, dets, diff, trunc_map)
        n_gt += n
        ov = [[ref_overlap(d, g, metric) if ign_g[i] != -1 and ign_d[j] != -1 else 0.0
               for j, d in enumerate(dets)] for i, g in enumerate(gts)]
        cleaned.append((gts, dets, dcs, ign_g, ign_d, ov))
        v += ref_stats(cls, gts, dets, dcs, ign_g, ign_d, False, ov, thr)[3]
    if n_gt == 0:
        return None, [], [], [], []
    th = ref_thresholds(v, n_gt)
    tp, fp, fn = [0] * len(th), [0] * len(th), [0] * len(th)
    for gts, dets, dcs, ign_g, ign_d, ov in cleaned:
        for k, t in enumerate(th):
            a, b, c, _ = ref_stats(cls, gts, dets, dcs, ign_g, ign_d, True, ov, thr, t, dontcare)
            tp[k] += a
            fp[k] += b
            fn[k] += c
    prec = [0.0] * 41
    for k in range(len(th)):
        prec[k] = tp[k] / (tp[k] + fp[k])
    for k in range(len(th)):
        prec[k] = max(prec[k:])
    return sum(prec[1:]) / 40 * 100, th, tp, fp, fn


def _random_scene(rng, n_frames):
    gts, dets = [], []
    names = ["Car", "Car", "Car", "Van", "Pedestrian", "Cyclist", "Truck"]
    for f in range(n_frames):
        for _ in range(rng.integers(0, 6)):
            typ = names[rng.integers(len(names))]
            small = typ in ("Pedestrian", "Cyclist")
            hwl = (1.7, 0.6, 0.8) if small else (1.5, 1.6, 3.9)
            x, z, ry = rng.uniform(-4, 4), rng.uniform(10, 18), rng.uniform(-3.2, 3.2)
            g = box(f, x, z, typ=typ, ry=ry, h=hwl[0], w=hwl[1], l=hwl[2], h2d=rng.choice([20.0, 30.0, 45.0, 80.0]),
                    occ=int(rng.integers(0, 4)), trunc=int(rng.integers(0, 3)) if rng.random() < 0.3 else 0)
            gts.append(g)
            for _ in range(rng.integers(0, 3)):          # noisy copies, maybe with the wrong class
                dtyp = typ if rng.random() < 0.8 else ("Car" if typ == "Van" else typ)
                if dtyp not in ke.CLASSES:
                    dtyp = "Car"
                dets.append(box(f, x + rng.normal(0, 0.25), z + rng.normal(0, 0.25), typ=dtyp,
                                ry=ry + rng.normal(0, 0.15), h=hwl[0], w=hwl[1], l=hwl[2],
                                y=1.6 + rng.normal(0, 0.1), h2d=rng.choice([20.0, 30.0, 45.0, 80.0]),
                                score=float(np.round(rng.uniform(0, 1), 1))))      # rounded: many ties
        for _ in range(rng.integers(0, 3)):                  # clutter
            x1 = rng.uniform(0, 1000)
            dets.append(box(f, rng.uniform(-4, 4), rng.uniform(10, 18), typ=ke.CLASSES[rng.integers(3)],
                            ry=rng.uniform(-3, 3), score=float(np.round(rng.uniform(0, 1), 2)), x1=x1, x2=x1 + 50,
                            h2d=rng.choice([20.0, 50.0])))
        if rng.random() < 0.5:
            x1 = rng.uniform(0, 1000)
            gts.append(dontcare(f, x1, 100, x1 + 200, 260))
    return gts, dets


def _frames(gts, dets, n):
    return [([g for g in gts if g["frame"] == f], [d for d in dets if d["frame"] == f]) for f in range(n)]


@pytest.mark.parametrize("seed", [1, 2, 3])
def test_fast_matches_literal_reference_on_random_scenes(tmp_path, seed):
    rng = np.random.default_rng(seed)
    n = 60
    gts, dets = _random_scene(rng, n)
    for dontcare_mode in ("2d", "off"):
        r = run(tmp_path, gts, dets, classes=ke.CLASSES, n_frames=n, protocol=ke.Protocol(dontcare=dontcare_mode))
        frames = _frames(gts, dets, n)
        for cls in ke.CLASSES:
            for m in ("3d", "bev"):
                for d in ke.DIFFICULTIES:
                    ref_ap, th, tp, fp, fn = ref_eval_class(frames, cls, d, m, dontcare=dontcare_mode == "2d")
                    got = r["pooled"][cls][m][d]
                    assert got["thresholds"] == th
                    assert (got["tp"], got["fp"], got["fn"]) == (tp, fp, fn), (cls, m, d)
                    if ref_ap is None:
                        assert got["ap"] is None
                    else:
                        assert got["ap"] == pytest.approx(ref_ap, abs=1e-9)


# ------------------------------------------------------------------------------------------------
# real data
# ------------------------------------------------------------------------------------------------

def _read_rows(path, with_score):
    rows = []
    with open(path) as f:
        for line in f:
            p = line.split()
            if p:
                rows.append(dict(frame=int(p[0]), tid=int(p[1]), type=p[2], trunc=float(p[3]), occ=int(p[4]),
                                 box2d=tuple(map(float, p[6:10])), hwl=tuple(map(float, p[10:13])),
                                 xyz=tuple(map(float, p[13:16])), ry=float(p[16]),
                                 score=float(p[17]) if with_score else 1.0))
    return rows


@needs_data
def test_groundtruth_as_detections_scores_100(tmp_path):
    seqs = ["0000", "0005", "0017"]          # every class has > 200 valid GT at every difficulty
    res = os.path.join(str(tmp_path), "res")
    os.makedirs(res)
    for s in seqs:
        rows = [dict(r, score=1.0) for r in _read_rows(os.path.join(ROOT, "training", "label_02", f"{s}.txt"), False)
                if r["type"] in ke.CLASSES]
        with open(os.path.join(res, f"{s}.txt"), "w") as f:
            f.writelines(_line(r, True) for r in rows)
    r = ke.evaluate(ROOT, res, seqs=seqs, warn=lambda m: None)
    for cls in ke.CLASSES:
        for m in ("3d", "bev"):
            for d in ke.DIFFICULTIES:
                got = r["pooled"][cls][m][d]
                assert got["n_gt"] > 40
                assert len(got["thresholds"]) == 41
                assert got["ap"] == pytest.approx(100.0, abs=1e-9), (cls, m, d)
        assert r["pooled"][cls]["center_distance"]["mean"] == pytest.approx(100.0)


@needs_data
def test_fast_matches_literal_reference_on_pointrcnn(tmp_path):
    """Real labels and real PointRCNN detections of one sequence (frames 0..59), both paths."""
    seq, n = "0017", 60          # pedestrians and cyclists
    seqmap = [(seq, 0, n)]
    gt = ke.load_groundtruth(ROOT, seqmap)
    det = ke.load_pointrcnn(PRCNN, seqmap, warn=lambda m: None)
    r = ke.evaluate_boxes(gt, det, seqmap, classes=("Pedestrian", "Cyclist"))
    gts = _read_rows(os.path.join(ROOT, "training", "label_02", f"{seq}.txt"), False)
    dets = []
    for cls in ("Pedestrian", "Cyclist"):
        with open(os.path.join(PRCNN, cls, f"{seq}.txt")) as f:
            for line in f:
                p = [float(x) for x in line.split(",")]
                dets.append(dict(frame=int(p[0]), type=ke.POINTRCNN_TYPES[int(p[1])], box2d=tuple(p[2:6]),
                                 score=p[6], hwl=tuple(p[7:10]), xyz=tuple(p[10:13]), ry=p[13]))
    frames = _frames([g for g in gts if g["frame"] < n], [d for d in dets if d["frame"] < n], n)
    checked = 0
    for cls in ("Pedestrian", "Cyclist"):
        for m in ("3d", "bev"):
            for d in ("moderate", "hard"):
                ref_ap, th, tp, fp, fn = ref_eval_class(frames, cls, d, m)
                got = r["pooled"][cls][m][d]
                assert (got["tp"], got["fp"], got["fn"]) == (tp, fp, fn)
                if ref_ap is not None:
                    assert got["ap"] == pytest.approx(ref_ap, abs=1e-9)
                    checked += 1
    assert checked >= 4


@needs_data
def test_cli_on_pointrcnn_subset(tmp_path, capsys):
    out = os.path.join(str(tmp_path), "out.json")
    assert ke.main(["--root", ROOT, "--det-pointrcnn", PRCNN, "--seqs", "0003,0017", "--per-seq",
                    "--json", out]) == 0
    text = capsys.readouterr().out
    assert "| Car | 0.7 |" in text and "centre-distance" in text and "| 0017 | Pedestrian |" in text
    with open(out) as f:
        res = json.load(f)
    assert res["seqs"] == ["0003", "0017"]
    assert set(res["per_seq"]) == {"0003", "0017"}
    car = res["pooled"]["Car"]["3d"]["moderate"]
    assert 0 < car["ap"] <= 100 and len(car["precision"]) == 41
    assert res["per_seq"]["0003"]["Pedestrian"]["3d"]["moderate"]["ap"] is None     # no pedestrian there


def test_cli_results_folder(tmp_path, capsys):
    gt, det = _one_car_per_frame(80)
    root, res = make_dataset(str(tmp_path), gt, det)
    assert ke.main(["--root", root, "--results", res, "--classes", "Car"]) == 0
    assert "| Car | 0.7 | 100.00 | 100.00 | 100.00 | 100.00 | 100.00 | 100.00 |" in capsys.readouterr().out


# ------------------------------------------------------------------------------------------------
# public implementations (optional; skip unless installed)
# ------------------------------------------------------------------------------------------------

def _load_mmdet3d_kitti_eval():
    """mmdet3d's port of the KITTI object eval (numba; its rotated IoU is a numba.cuda kernel, run here
    under the CUDA simulator). Loaded from its file so that mmdet3d/__init__ (torch, mmcv) is not imported."""
    if importlib.util.find_spec("numba") is None or importlib.util.find_spec("mmdet3d") is None:
        return None
    os.environ.setdefault("NUMBA_ENABLE_CUDASIM", "1")
    base = os.path.join(os.path.dirname(importlib.util.find_spec("mmdet3d").origin), "evaluation", "functional",
                        "kitti_utils")
    if not os.path.isfile(os.path.join(base, "eval.py")):
        return None
    pkg = types.ModuleType("_mmdet3d_kitti_utils")
    pkg.__path__ = [base]
    sys.modules["_mmdet3d_kitti_utils"] = pkg
    for name in ("rotate_iou", "eval"):
        spec = importlib.util.spec_from_file_location(f"_mmdet3d_kitti_utils.{name}", os.path.join(base, f"{name}.py"))
        mod = importlib.util.module_from_spec(spec)
        sys.modules[spec.name] = mod
        spec.loader.exec_module(mod)
    return sys.modules["_mmdet3d_kitti_utils.eval"]


def _annos(rows_by_frame, with_score):
    annos = []
    for rows in rows_by_frame:
        a = {"name": np.array([r["type"] for r in rows]),
             "truncated": np.array([float(r.get("trunc_frac", 0.0)) for r in rows]),
             "occluded": np.array([int(r.get("occ", 0)) for r in rows]),
             # GT alpha 0, detection alpha -10: no AOS (and mmdet3d reads the first GT frame's alpha[0])
             "alpha": np.full(len(rows), -10.0 if with_score else 0.0),
             "bbox": np.array([r["box2d"] for r in rows], float).reshape(-1, 4),
             # KITTI object annos: dimensions in (l, h, w), location bottom centre, rotation_y
             "dimensions": np.array([(r["hwl"][2], r["hwl"][0], r["hwl"][1]) for r in rows], float).reshape(-1, 3),
             "location": np.array([r["xyz"] for r in rows], float).reshape(-1, 3),
             "rotation_y": np.array([r["ry"] for r in rows], float)}
        if with_score:
            a["score"] = np.array([r["score"] for r in rows], float)
        annos.append(a)
    return annos


def test_agrees_with_mmdet3d_kitti_eval(tmp_path):
    ev = _load_mmdet3d_kitti_eval()
    if ev is None:
        pytest.skip("mmdet3d's KITTI eval not importable (to run this: pip install numba; pip install --no-deps mmdet3d)")
    if HAVE_DATA:
        seq, n = "0017", 12           # kept short: the CUDA simulator is slow (a full run: docs/evaluator.md)
        gts = [g for g in _read_rows(os.path.join(ROOT, "training", "label_02", f"{seq}.txt"), False)
               if g["frame"] < n]
        dets = []
        for cls in ke.CLASSES:
            with open(os.path.join(PRCNN, cls, f"{seq}.txt")) as f:
                for line in f:
                    p = [float(x) for x in line.split(",")]
                    dets.append(dict(frame=int(p[0]), type=ke.POINTRCNN_TYPES[int(p[1])], box2d=tuple(p[2:6]),
                                     score=p[6], hwl=tuple(p[7:10]), xyz=tuple(p[10:13]), ry=p[13], trunc=-1,
                                     occ=-1, tid=-1))
        dets = [d for d in dets if d["frame"] < n]
    else:
        n = 60
        gts, dets = _random_scene(np.random.default_rng(5), n)
    for g in gts:
        g["trunc_frac"] = ke.DEFAULT_TRUNC_MAP.get(g["trunc"], 1.0) if g["type"] != "DontCare" else -1.0
    frames = _frames(gts, dets, n)
    frames.sort(key=lambda f: len(f[0]) == 0)        # a frame with GT first (see _annos); order is immaterial
    gt_annos = _annos([f[0] for f in frames], False)
    dt_annos = _annos([f[1] for f in frames], True)
    root, res = make_dataset(str(tmp_path), gts, dets, n_frames=n)
    # the python ports apply DontCare only to the 2D metric and ignore GT with height <= min
    ours = ke.evaluate(root, res, warn=lambda m: None,
                       protocol=ke.Protocol(dontcare="off", gt_height_inclusive=True))
    classes = [c for c in ke.CLASSES if ours["pooled"][c]["3d"]["moderate"]["n_gt"] > 0]
    _, theirs = ev.kitti_eval(gt_annos, dt_annos, classes, eval_types=["bev", "3d"])
    for cls in classes:
        for m, tag in (("3d", "3D"), ("bev", "BEV")):
            for d in ke.DIFFICULTIES:
                key = f"KITTI/{cls}_{tag}_AP40_{d}_strict"
                assert key in theirs, sorted(theirs)[:10]
                mine = ours["pooled"][cls][m][d]["ap"]
                assert (0.0 if mine is None else mine) == pytest.approx(theirs[key], abs=1e-6), key


def _load_nuscenes_algo():
    """nuscenes-devkit's accumulate / calc_ap, without nuscenes/__init__ (cv2, matplotlib)."""
    spec = importlib.util.find_spec("nuscenes")
    if spec is None or importlib.util.find_spec("pyquaternion") is None:
        return None
    base = os.path.dirname(spec.origin)
    if "nuscenes" not in sys.modules:
        pkg = types.ModuleType("nuscenes")
        pkg.__path__ = [base]
        sys.modules["nuscenes"] = pkg
        utils = types.ModuleType("nuscenes.utils")
        utils.__path__ = [os.path.join(base, "utils")]
        sys.modules["nuscenes.utils"] = utils
        stub = types.ModuleType("nuscenes.utils.data_classes")   # only its Box class is named by the eval
        stub.Box = object
        sys.modules["nuscenes.utils.data_classes"] = stub
    from nuscenes.eval.common.data_classes import EvalBoxes
    from nuscenes.eval.common.utils import center_distance
    from nuscenes.eval.detection.algo import accumulate, calc_ap
    from nuscenes.eval.detection.data_classes import DetectionBox
    return EvalBoxes, DetectionBox, center_distance, accumulate, calc_ap


def test_center_distance_agrees_with_nuscenes_devkit(tmp_path):
    nu = _load_nuscenes_algo()
    if nu is None:
        pytest.skip("nuscenes-devkit not importable (to run this: pip install pyquaternion; pip install --no-deps nuscenes-devkit)")
    EvalBoxes, DetectionBox, center_distance, accumulate, calc_ap = nu
    names = {"Car": "car", "Pedestrian": "pedestrian", "Cyclist": "bicycle"}
    cases = []
    gts, dets = _random_scene(np.random.default_rng(11), 60)       # rounded scores: ties
    root, res = make_dataset(str(tmp_path), gts, dets, n_frames=60)
    seqmap = ke.read_seqmap(root)
    cases.append((ke.load_groundtruth(root, seqmap), ke.load_results(res, seqmap, warn=lambda m: None)))
    if HAVE_DATA:
        seqmap = ke.read_seqmap(ROOT, ["0017", "0003"])
        cases.append((ke.load_groundtruth(ROOT, seqmap), ke.load_pointrcnn(PRCNN, seqmap, warn=lambda m: None)))
    for gt, det in cases:
        for cls in ke.CLASSES:
            cd = ke.ClassData(cls, gt, det, ke.Protocol())
            g, d = cd.g.subset(cd.g_valid), cd.d
            assert np.all(np.diff(d.key) >= 0)        # nuScenes breaks score ties by list order: same order
            # the devkit needs scores in [0, 1] (it asserts descending interpolated confidences ending in 0);
            # the AP only depends on the ranking, so the raw scores go through a sigmoid for it
            gb, pb = EvalBoxes(), EvalBoxes()
            for k in np.unique(np.r_[g.key, d.key]):
                tok = str(int(k))
                gb.add_boxes(tok, [DetectionBox(sample_token=tok, translation=(g.xyz[i, 0], g.xyz[i, 2], g.xyz[i, 1]),
                                                size=(1, 1, 1), rotation=(1, 0, 0, 0), detection_name=names[cls])
                                   for i in np.flatnonzero(g.key == k)])
                pb.add_boxes(tok, [DetectionBox(sample_token=tok, translation=(d.xyz[i, 0], d.xyz[i, 2], d.xyz[i, 1]),
                                                size=(1, 1, 1), rotation=(1, 0, 0, 0), detection_name=names[cls],
                                                detection_score=float(1 / (1 + np.exp(-d.score[i]))))
                                   for i in np.flatnonzero(d.key == k)])
            mine = cd.center_distance()
            for th in ke.CD_THRESHOLDS:
                if len(g) == 0:
                    assert mine["ap"][f"{th:g}"] is None
                    continue
                md = accumulate(gb, pb, names[cls], center_distance, th)
                assert mine["ap"][f"{th:g}"] == pytest.approx(100 * calc_ap(md, 0.1, 0.1), abs=1e-9), (cls, th)


def test_empty_missing_and_malformed_result_files(tmp_path):
    gt, det = _one_car_per_frame(10)
    root, res = make_dataset(str(tmp_path), gt, [])
    r = ke.evaluate(root, res, classes=("Car",), warn=lambda m: None)
    assert ap(r) == 0.0 and r["pooled"]["Car"]["center_distance"]["mean"] == 0.0
    os.remove(os.path.join(res, "0000.txt"))
    warnings = []
    r = ke.evaluate(root, res, classes=("Car",), warn=warnings.append)
    assert ap(r) == 0.0 and "no result file" in warnings[0]
    with open(os.path.join(res, "0000.txt"), "w") as f:
        f.write(_line(det[0], False))                       # 17 columns: no score
    with pytest.raises(ValueError, match="expected 18 columns"):
        ke.evaluate(root, res, classes=("Car",), warn=lambda m: None)


# ------------------------------------------------------------------------------------------------
# object mode: label_2 / NNNNNN.txt, one frame a file
# ------------------------------------------------------------------------------------------------

def _object_line(r, with_score):
    return " ".join(_line(r, with_score).split()[2:]) + "\n"   # drop frame and track id


def make_object_dataset(tmp, gt_rows, det_rows, frames, crlf=()):
    """root/training/{label_2,calib}/NNNNNN.txt (calib empty: only its name counts for --frames all) and
    res/NNNNNN.txt for each frame id (a result file only where det_rows has a row); frames in crlf get
    CR LF label files."""
    root, res = os.path.join(tmp, "obj_root"), os.path.join(tmp, "obj_res")
    for d in ("label_2", "calib"):
        os.makedirs(os.path.join(root, "training", d), exist_ok=True)
    os.makedirs(res, exist_ok=True)
    for fr in frames:
        eol = "\r\n" if fr in crlf else "\n"
        with open(os.path.join(root, "training", "label_2", f"{fr:06d}.txt"), "w", newline="") as f:
            f.writelines(_object_line(r, False).replace("\n", eol) for r in gt_rows if r["frame"] == fr)
        open(os.path.join(root, "training", "calib", f"{fr:06d}.txt"), "w").close()
        rows = [r for r in det_rows if r["frame"] == fr]
        if rows:
            with open(os.path.join(res, f"{fr:06d}.txt"), "w") as f:
                f.writelines(_object_line(r, True) for r in rows)
    return root, res


def test_object_mode_equals_tracking_mode(tmp_path):
    # the same boxes as one tracking sequence (frame = object id) and as object frames: the same numbers
    gt = [box(5, x, 20.0) for x in (-12.0, -4.0, 4.0, 12.0)] + [box(21, 0.0, 15.0), box(21, 6.0, 30.0, typ="Van"),
                                                                 box(1545, 2.0, 25.0, typ="Pedestrian", w=0.6, l=0.8),
                                                                 dontcare(1545, 500, 150, 600, 250)]
    det = [box(5, -12.0, 20.0, score=0.9), box(5, 0.0, 40.0, score=0.85), box(5, -4.0, 20.0, score=0.8),
           box(5, 4.0, 20.0, score=0.3), box(21, 0.2, 15.1, score=0.7), box(21, 6.0, 30.0, score=0.6),
           box(1545, 2.1, 25.0, typ="Pedestrian", w=0.6, l=0.8, score=0.4),
           box(1545, 9.0, 45.0, score=0.95, x1=510, x2=590, y1=160)]
    frames = [5, 21, 1545]
    root_t, res_t = make_dataset(str(tmp_path), gt, det)
    root_o, res_o = make_object_dataset(str(tmp_path), gt, det, frames, crlf=(21,))
    rt = ke.evaluate(root_t, res_t, classes=("Car", "Pedestrian"), warn=lambda m: None)
    ro = ke.evaluate_object(root_o, res_o, "5,21,1545", classes=("Car", "Pedestrian"), warn=lambda m: None)
    assert ro["layout"] == "object" and ro["frames"] == 3 and ro["seqs"] == ["000005", "000021", "001545"]
    for c in ("Car", "Pedestrian"):
        for m in ("3d", "bev"):
            for d in ke.DIFFICULTIES:
                a, b = rt["pooled"][c][m][d], ro["pooled"][c][m][d]
                assert (a["ap"], a["tp"], a["fp"], a["fn"], a["n_gt"]) == (b["ap"], b["tp"], b["fp"], b["fn"], b["n_gt"])
        assert rt["pooled"][c]["center_distance"] == ro["pooled"][c]["center_distance"]
    assert ro["pooled"]["Car"]["3d"]["moderate"]["n_gt"] == 5   # the Van is ignored, the CR LF file read


def test_object_mode_truncation_as_labelled(tmp_path):
    # object labels give the truncated fraction: 0.2 is beyond easy (0.15) and within moderate (0.30)
    gt = [box(3, 0.0, 20.0, trunc=0.2)]
    root, res = make_object_dataset(str(tmp_path), gt, [box(3, 0.0, 20.0)], [3])
    r = ke.evaluate_object(root, res, [3], classes=("Car",), warn=lambda m: None)
    assert r["pooled"]["Car"]["3d"]["easy"]["n_gt"] == 0
    assert r["pooled"]["Car"]["3d"]["moderate"]["n_gt"] == 1
    assert r["protocol"]["trunc_map"] == "as labelled"


def test_object_frames_and_missing_results(tmp_path):
    gt = [box(fr, 0.0, 20.0) for fr in (3, 10, 7)]
    root, res = make_object_dataset(str(tmp_path), gt, [box(3, 0.0, 20.0)], [3, 7, 10])
    assert ke.object_frames(root, "all") == [3, 7, 10]
    assert ke.object_frames(root, "val") == list(ke.OBJECT_SPLITS["val"])   # no ImageSets/: the built-in split
    os.makedirs(os.path.join(root, "ImageSets"))
    with open(os.path.join(root, "ImageSets", "val.txt"), "w") as f:
        f.write("000010\r\n000003\r\n")
    assert ke.object_frames(root, "val") == [10, 3]
    assert ke.object_frames(root, "000007,3") == [7, 3]
    for bad in ("3,3", "x", "1234567", ""):
        with pytest.raises(ValueError):
            ke.object_frames(root, bad)
    warnings = []
    r = ke.evaluate_object(root, res, "all", classes=("Car",), warn=warnings.append)
    assert len(warnings) == 2 and "frame 000007 has no detections" in warnings[0]
    assert r["pooled"]["Car"]["3d"]["moderate"]["tp"][-1] == 1 and r["pooled"]["Car"]["3d"]["moderate"]["fn"][-1] == 2
    with open(os.path.join(res, "000007.txt"), "w") as f:
        f.write(_object_line(gt[2], False))                 # 15 columns: no score
    with pytest.raises(ValueError, match="expected 16 columns"):
        ke.evaluate_object(root, res, "all", classes=("Car",), warn=lambda m: None)


def test_object_mode_cli(tmp_path, capsys):
    gt = [box(5, 0.0, 20.0), box(6, 3.0, 30.0)]
    root, res = make_object_dataset(str(tmp_path), gt, gt, [5, 6])
    js = os.path.join(str(tmp_path), "o.json")
    assert ke.main(["--object-root", root, "--frames", "5,6", "--results", res, "--json", js, "--per-seq"]) == 0
    out = capsys.readouterr().out
    assert "object frames 5,6 (2 frames)" in out and "## Per frame" in out
    d = json.load(open(js))
    assert d["source"]["object_root"] == root and set(d["per_seq"]) == {"000005", "000006"}
    for argv in (["--results", res], ["--root", root, "--object-root", root, "--results", res],
                 ["--object-root", root, "--det-pointrcnn", res], ["--object-root", root, "--frames", "5,x",
                                                                   "--results", res]):
        with pytest.raises(SystemExit):
            ke.main(argv)
