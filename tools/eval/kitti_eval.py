#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""KITTI object-protocol 3D / BEV AP (R40) and nuScenes-style centre-distance AP, computed on the
KITTI *tracking* labels (label_02) for result files in the KITTI tracking result format, or on the KITTI
*object* labels (label_2) of a list of frames for result files in the KITTI object result format.

    kitti_eval.py --root /work/shared/data/kitti_tracking --results DIR
                  [--seqs 0001,0002] [--classes Car,Pedestrian,Cyclist] [--json OUT.json] [--per-seq]
    kitti_eval.py --root ... --det-pointrcnn /work/shared/data/kitti_tracking/detections/pointrcnn
    kitti_eval.py --object-root /work/shared/data/kitti_object --frames val|train|all|ID[,ID...] --results DIR
                  [--classes ...] [--json OUT.json] [--per-seq (= per frame)]

Result files: DIR/SEQ.txt, one line per box, space separated, 18 columns
    frame track_id type truncated occluded alpha x1 y1 x2 y2 h w l x y z rotation_y score
(rectified camera-0 coordinates, x,y,z = bottom centre, y down); object mode: DIR/NNNNNN.txt, 16 columns
(no frame, no track_id), against training/label_2/NNNNNN.txt (15 columns; LF or CR LF), the truncation
as labelled (a fraction). The protocol and its choices are described in docs/evaluator.md; the tests are
tests/test_kitti_eval.py.
"""
import argparse
import json
import math
import os
import sys
import time
from dataclasses import dataclass, field

import numpy as np
import shapely

CLASSES = ("Car", "Pedestrian", "Cyclist")
IOU_THRESH = {"car": 0.7, "pedestrian": 0.5, "cyclist": 0.5}   # same for 3D and BEV (and 2D)
NEIGHBOUR = {"car": "van", "pedestrian": "person_sitting"}     # ignored neighbouring GT class
DIFFICULTIES = ("easy", "moderate", "hard")
MIN_HEIGHT = (40.0, 25.0, 25.0)        # px, 2D box height
MAX_OCCLUSION = (0, 1, 2)
MAX_TRUNCATION = (0.15, 0.30, 0.50)
N_SAMPLE_PTS = 41                      # recall positions 0, 1/40, ..., 40/40; R40 drops position 0
NO_DETECTION = -10000000.0             # the official code's "no candidate" score
CD_THRESHOLDS = (0.5, 1.0, 2.0, 4.0)   # m, BEV centre distance
CD_MIN_RECALL = 0.1
CD_MIN_PRECISION = 0.1
POINTRCNN_TYPES = {1: "Pedestrian", 2: "Car", 3: "Cyclist"}
# Tracking labels give truncation as a level 0/1/2. Default: only level 0 is evaluated (levels 1 and 2
# map beyond the hard limit of 0.5, so those objects are ignored at every difficulty); see docs/evaluator.md.
DEFAULT_TRUNC_MAP = {0: 0.0, 1: 1.0, 2: 1.0}
FRAME_STRIDE = 1_000_000               # global frame key = seq_index * FRAME_STRIDE + frame


# The split of ../shared/data/kitti_object (its README), where ROOT/ImageSets/ has no list (good-kitti has the same)
OBJECT_SPLITS = {"val": (5, 6, 19, 20, 21, 24, 28, 1545),
                 "train": (3, 10, 11, 13, 14, 16, 18, 22, 26, 29, 142, 217)}


@dataclass
class Protocol:
    trunc_map: dict = field(default_factory=lambda: dict(DEFAULT_TRUNC_MAP))  # None: truncation as labelled
    dontcare: str = "2d"               # "2d": official 2D DontCare test on the detection's image box; "off"
    dontcare_thresh: float = None      # None: the class IoU threshold, as the official code
    gt_height_inclusive: bool = False  # False: GT ignored if h < min (eval.cpp); True: h <= min (python ports)

    def as_dict(self):
        return {"trunc_map": "as labelled" if self.trunc_map is None
                else {str(k): v for k, v in sorted(self.trunc_map.items())},
                "dontcare": self.dontcare,
                "dontcare_thresh": self.dontcare_thresh if self.dontcare_thresh is not None
                else "class IoU threshold",
                "gt_min_height_test": "h <= min ignored" if self.gt_height_inclusive else "h < min ignored",
                "iou_thresh": IOU_THRESH, "min_height": MIN_HEIGHT, "max_occlusion": MAX_OCCLUSION,
                "max_truncation": MAX_TRUNCATION, "recall_positions": N_SAMPLE_PTS - 1,
                "cd_thresholds_m": CD_THRESHOLDS}


# --------------------------------------------------------------------------------------------------
# boxes
# --------------------------------------------------------------------------------------------------

@dataclass
class Boxes:
    """A flat table of boxes: labels or detections of many frames and sequences."""
    seq: np.ndarray      # int, index into the evaluated sequence list
    frame: np.ndarray    # int
    type: np.ndarray     # str, lower case
    trunc: np.ndarray    # float (label level, or -1)
    occ: np.ndarray      # int
    box2d: np.ndarray    # (N, 4) x1 y1 x2 y2
    hwl: np.ndarray      # (N, 3) h w l
    xyz: np.ndarray      # (N, 3) bottom centre
    ry: np.ndarray       # rotation_y
    score: np.ndarray    # float

    def __len__(self):
        return len(self.frame)

    @property
    def key(self):
        return self.seq.astype(np.int64) * FRAME_STRIDE + self.frame

    def subset(self, idx):
        return Boxes(*(getattr(self, f)[idx] for f in self.__dataclass_fields__))

    @staticmethod
    def empty():
        return Boxes(np.zeros(0, np.int64), np.zeros(0, np.int64), np.zeros(0, dtype=object),
                     np.zeros(0), np.zeros(0, np.int64), np.zeros((0, 4)), np.zeros((0, 3)),
                     np.zeros((0, 3)), np.zeros(0), np.zeros(0))

    @staticmethod
    def concat(parts):
        parts = [p for p in parts if len(p)] or [Boxes.empty()]
        return Boxes(*(np.concatenate([getattr(p, f) for p in parts]) for f in Boxes.__dataclass_fields__))


def _boxes_from_columns(seq_idx, types, num):
    """num: (N, 16) float columns frame track trunc occ alpha x1 y1 x2 y2 h w l x y z ry [score]."""
    n = len(types)
    num = np.asarray(num, dtype=float)
    if num.ndim != 2 or len(num) != n:
        raise ValueError("column array does not match the types")
    score = num[:, 16] if num.shape[1] > 16 else np.ones(n)
    return Boxes(np.full(n, seq_idx, np.int64), num[:, 0].astype(np.int64),
                 np.array([t.lower() for t in types], dtype=object), num[:, 2], num[:, 3].astype(np.int64),
                 num[:, 5:9].copy(), num[:, 9:12].copy(), num[:, 12:15].copy(), num[:, 15].copy(), score)


def _read_rows(path, ncol, split):
    """The whitespace-separated rows of a KITTI text file, each with exactly ncol columns (blank lines
    skipped; CR LF is whitespace): split(columns) -> (type, numeric columns) per row."""
    types, num = [], []
    with open(path) as f:
        for lineno, line in enumerate(f, 1):
            p = line.split()
            if not p:
                continue
            if len(p) != ncol:
                raise ValueError(f"{path}:{lineno}: expected {ncol} columns, got {len(p)}")
            t, n = split(p)
            types.append(t)
            num.append(n)
    return types, num


def read_kitti_file(path, seq_idx, with_score):
    """Read a label_02 file (17 columns) or a result file (18 columns, with score)."""
    ncol = 18 if with_score else 17
    types, num = _read_rows(path, ncol, lambda p: (p[2], p[0:2] + p[3:]))
    return _boxes_from_columns(seq_idx, types, np.array(num, dtype=float).reshape(len(types), ncol - 1))


def read_pointrcnn_file(path, seq_idx):
    """PointRCNN (AB3DMOT) detections: frame, type_id, x1,y1,x2,y2, score, h,w,l, x,y,z, rot_y, alpha."""
    rows = []
    with open(path) as f:
        for lineno, line in enumerate(f, 1):
            if not line.strip():
                continue
            p = line.split(",")
            if len(p) != 15:
                raise ValueError(f"{path}:{lineno}: expected 15 comma separated columns, got {len(p)}")
            rows.append([float(x) for x in p])
    a = np.array(rows, dtype=float).reshape(len(rows), 15)
    types = [POINTRCNN_TYPES[int(t)] for t in a[:, 1]]
    # to result-format columns: frame track trunc occ alpha x1 y1 x2 y2 h w l x y z ry score
    num = np.column_stack([a[:, 0], -np.ones(len(a)), -np.ones(len(a)), -np.ones(len(a)), a[:, 14],
                           a[:, 2:6], a[:, 7:10], a[:, 10:13], a[:, 13], a[:, 6]])
    return _boxes_from_columns(seq_idx, types, num)


def read_seqmap(root, seqs=None):
    """Returns [(seq, first, last_exclusive)] from seqmaps/dev.seqmap, optionally restricted to seqs."""
    entries = []
    with open(os.path.join(root, "seqmaps", "dev.seqmap")) as f:
        for line in f:
            p = line.split()
            if len(p) >= 4:
                entries.append((p[0], int(p[2]), int(p[3])))
    if seqs:
        known = {e[0]: e for e in entries}
        missing = [s for s in seqs if s not in known]
        if missing:
            raise ValueError(f"sequences not in dev.seqmap: {','.join(missing)}")
        entries = [known[s] for s in seqs]
    return entries


def _in_range(b, seqmap):
    first = np.array([e[1] for e in seqmap])[b.seq]
    last = np.array([e[2] for e in seqmap])[b.seq]
    return (b.frame >= first) & (b.frame < last)


def load_groundtruth(root, seqmap):
    parts = [read_kitti_file(os.path.join(root, "training", "label_02", f"{s}.txt"), i, False)
             for i, (s, _, _) in enumerate(seqmap)]
    gt = Boxes.concat(parts)
    return gt.subset(_in_range(gt, seqmap))


def load_results(results_dir, seqmap, warn=print):
    parts = []
    for i, (s, _, _) in enumerate(seqmap):
        path = os.path.join(results_dir, f"{s}.txt")
        if not os.path.exists(path):
            warn(f"warning: no result file {path}: sequence {s} has no detections")
            continue
        parts.append(read_kitti_file(path, i, True))
    det = Boxes.concat(parts)
    keep = _in_range(det, seqmap)
    if not keep.all():
        warn(f"warning: {int((~keep).sum())} detections outside the seqmap frame range dropped")
    return det.subset(keep)


def load_pointrcnn(det_dir, seqmap, warn=print):
    parts = []
    for cls in CLASSES:
        for i, (s, _, _) in enumerate(seqmap):
            path = os.path.join(det_dir, cls, f"{s}.txt")
            if os.path.exists(path):
                parts.append(read_pointrcnn_file(path, i))
            else:
                warn(f"warning: no detection file {path}")
    det = Boxes.concat(parts)
    return det.subset(_in_range(det, seqmap))


def object_frames(root, spec):
    """The frame ids of --frames SPEC in a KITTI object layout, as good-kitti --layout object reads them:
    val / train (ROOT/ImageSets/SPEC.txt where it exists, else OBJECT_SPLITS), all (every
    training/calib/NNNNNN.txt, ascending), or ID[,ID...]."""
    if spec in ("val", "train"):
        path = os.path.join(root, "ImageSets", f"{spec}.txt")
        if os.path.exists(path):
            with open(path) as f:
                ids = [int(ln) for ln in f.read().split()]
        else:
            ids = list(OBJECT_SPLITS[spec])
    elif spec == "all":
        ids = sorted(int(n[:6]) for n in os.listdir(os.path.join(root, "training", "calib"))
                     if len(n) == 10 and n.endswith(".txt") and n[:6].isdigit())
    else:
        parts = spec.split(",")
        if not all(p.isdigit() and len(p) <= 6 for p in parts):
            raise ValueError(f"frames '{spec}': not val, train, all or ID[,ID...]")
        ids = [int(p) for p in parts]
    if not ids or len(set(ids)) != len(ids):
        raise ValueError(f"frames '{spec}': empty, or a frame twice")
    return ids


def read_object_file(path, idx, with_score):
    """A label_2 file (15 columns) or an object result file (16 columns, with score) as the boxes of
    'sequence' idx, frame 0 (one frame a file). CR LF is whitespace here."""
    ncol = 16 if with_score else 15
    types, num = _read_rows(path, ncol, lambda p: (p[0], [0, -1] + p[1:]))
    return _boxes_from_columns(idx, types, np.array(num, dtype=float).reshape(len(types), ncol + 1))


def object_seqmap(ids):
    """Each object frame as a one-frame 'sequence' (named by its id): the tracking machinery as is, and
    --per-seq becomes per frame."""
    return [(f"{i:06d}", 0, 1) for i in ids]


def load_object_groundtruth(object_root, seqmap):
    return Boxes.concat([read_object_file(os.path.join(object_root, "training", "label_2", f"{s}.txt"), i, False)
                         for i, (s, _, _) in enumerate(seqmap)])


def load_object_results(results_dir, seqmap, warn=print):
    parts = []
    for i, (s, _, _) in enumerate(seqmap):
        path = os.path.join(results_dir, f"{s}.txt")
        if not os.path.exists(path):
            warn(f"warning: no result file {path}: frame {s} has no detections")
            continue
        parts.append(read_object_file(path, i, True))
    return Boxes.concat(parts)


def evaluate_object(object_root, results_dir, frames, classes=CLASSES, per_frame=False, protocol=None,
                    warn=print):
    """Object mode: results_dir/NNNNNN.txt against training/label_2/NNNNNN.txt for the frames (a --frames
    spec or a list of ids). The protocol's default takes the truncation as labelled."""
    ids = object_frames(object_root, frames) if isinstance(frames, str) else list(frames)
    seqmap = object_seqmap(ids)
    protocol = protocol or Protocol(trunc_map=None)
    gt = load_object_groundtruth(object_root, seqmap)
    det = load_object_results(results_dir, seqmap, warn)
    res = evaluate_boxes(gt, det, seqmap, classes, per_frame, protocol)
    res["layout"] = "object"
    res["frames_spec"] = frames if isinstance(frames, str) else ",".join(f"{i:06d}" for i in ids)
    return res


# --------------------------------------------------------------------------------------------------
# geometry
# --------------------------------------------------------------------------------------------------

def bev_corners(xz, l, w, ry):
    """(N, 4, 2) footprint corners in the (x, z) plane. Length l along the heading (cos ry, -sin ry):
    rotation_y turns about camera y (down), so ry = 0 puts the length along +x and ry = +pi/2 along -z
    (the rotation of the official devkit: x' = c*lx + s*wz, z' = -s*lx + c*wz)."""
    c, s = np.cos(ry)[:, None], np.sin(ry)[:, None]
    hl, hw = (np.asarray(l) / 2)[:, None], (np.asarray(w) / 2)[:, None]
    lx = np.concatenate([hl, hl, -hl, -hl], axis=1)
    wz = np.concatenate([hw, -hw, -hw, hw], axis=1)
    x = xz[:, 0:1] + c * lx + s * wz
    z = xz[:, 1:2] - s * lx + c * wz
    return np.stack([x, z], axis=-1)


def pair_overlaps(a_xyz, a_hwl, a_ry, b_xyz, b_hwl, b_ry):
    """Elementwise BEV IoU and 3D IoU of aligned box arrays (pair k: a[k] with b[k]).
    Boxes with a non-positive dimension overlap nothing."""
    n = len(a_ry)
    bev = np.zeros(n)
    iou3 = np.zeros(n)
    if n == 0:
        return bev, iou3
    ha, wa, la = a_hwl.T
    hb, wb, lb = b_hwl.T
    valid = (ha > 0) & (wa > 0) & (la > 0) & (hb > 0) & (wb > 0) & (lb > 0)
    dist = np.hypot(a_xyz[:, 0] - b_xyz[:, 0], a_xyz[:, 2] - b_xyz[:, 2])
    reach = 0.5 * (np.hypot(la, wa) + np.hypot(lb, wb))
    cand = valid & (dist < reach)                       # footprints can only meet inside this radius
    inter = np.zeros(n)
    if cand.any():
        pa = shapely.polygons(bev_corners(a_xyz[cand][:, [0, 2]], la[cand], wa[cand], a_ry[cand]))
        pb = shapely.polygons(bev_corners(b_xyz[cand][:, [0, 2]], lb[cand], wb[cand], b_ry[cand]))
        inter[cand] = shapely.area(shapely.intersection(pa, pb))
    with np.errstate(invalid="ignore", divide="ignore"):
        union = la * wa + lb * wb - inter
        bev = np.where(valid & (union > 0), inter / union, 0.0)
        ya, yb = a_xyz[:, 1], b_xyz[:, 1]                 # bottom; top is y - h (y points down)
        yo = np.maximum(0.0, np.minimum(ya, yb) - np.maximum(ya - ha, yb - hb))
        iv = inter * yo
        uv = ha * wa * la + hb * wb * lb - iv
        iou3 = np.where(valid & (uv > 0), iv / uv, 0.0)
    return bev, iou3


def group_pairs(key_a, key_b):
    """All index pairs (i, j) with key_a[i] == key_b[j]; i ascending, then j ascending."""
    key_a = np.asarray(key_a)
    key_b = np.asarray(key_b)
    order_b = np.argsort(key_b, kind="stable")
    kb = key_b[order_b]
    lo = np.searchsorted(kb, key_a, "left")
    cnt = np.searchsorted(kb, key_a, "right") - lo
    ia = np.repeat(np.arange(len(key_a)), cnt)
    start = np.cumsum(cnt) - cnt
    pos = np.arange(int(cnt.sum())) + np.repeat(lo - start, cnt)
    return ia, order_b[pos]


def iou2d(a, b):
    """2D IoU of two image boxes (x1, y1, x2, y2); 0 when they do not overlap."""
    iw = min(a[2], b[2]) - max(a[0], b[0])
    ih = min(a[3], b[3]) - max(a[1], b[1])
    if iw <= 0 or ih <= 0:
        return 0.0
    inter = iw * ih
    return inter / ((a[2] - a[0]) * (a[3] - a[1]) + (b[2] - b[0]) * (b[3] - b[1]) - inter)


def nearest_pairs(d, max_dist):
    """One-to-one pairs (i, j) of a distance matrix d, nearest first, none farther than max_dist."""
    used_i, used_j, out = set(), set(), []
    for flat in np.argsort(d, axis=None):
        i, j = np.unravel_index(flat, d.shape)
        if d[i, j] > max_dist:
            break
        if i in used_i or j in used_j:
            continue
        used_i.add(i)
        used_j.add(j)
        out.append((int(i), int(j)))
    return out


def image_overlap_over_a(a, b):
    """Elementwise 2D intersection over the area of box a (the official criterion 0)."""
    w = np.minimum(a[:, 2], b[:, 2]) - np.maximum(a[:, 0], b[:, 0])
    h = np.minimum(a[:, 3], b[:, 3]) - np.maximum(a[:, 1], b[:, 1])
    inter = np.where((w > 0) & (h > 0), w * h, 0.0)
    area = (a[:, 2] - a[:, 0]) * (a[:, 3] - a[:, 1])
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(area > 0, inter / area, 0.0)


# --------------------------------------------------------------------------------------------------
# KITTI AP
# --------------------------------------------------------------------------------------------------

def get_thresholds(scores, n_gt, n_sample_pts=N_SAMPLE_PTS):
    """Scores of the TPs at which the recall is closest to 0, 1/40, 2/40, ... (official getThresholds)."""
    v = sorted(scores, reverse=True)
    t = []
    current = 0.0
    for i, s in enumerate(v):
        l_recall = (i + 1) / n_gt
        r_recall = (i + 2) / n_gt if i < len(v) - 1 else l_recall
        if (r_recall - current) < (current - l_recall) and i < len(v) - 1:
            continue
        t.append(s)
        current += 1.0 / (n_sample_pts - 1.0)
    return t


_official_thresholds = get_thresholds  # what get_thresholds_spaced builds on, even where a tool swaps it in


def get_thresholds_spaced(scores, n_gt, n_sample_pts=N_SAMPLE_PTS):
    """A diagnostic, not the official rule: get_thresholds with its spacing rule applied to the last TP
    too. The official code always takes the last TP's score as a threshold, so a run whose lowest TP is
    followed by no further TP gains a recall position that one more TP at the tail (after FPs) takes away
    (docs/stages/add.md, "Car not below")."""
    t = _official_thresholds(scores, n_gt, n_sample_pts)
    v = sorted(scores, reverse=True)
    if t and v:
        step = 1.0 / (n_sample_pts - 1.0)
        before = (len(t) - 1) * step  # the recall position the last threshold was taken for
        if before - len(v) / n_gt > step / 2.0:
            t = t[:-1]
    return t


def ap_from_counts(tp, fp, fn):
    """Precision per threshold, the max-envelope and AP R40 (mean of positions 1..40, in %)."""
    k = len(tp)
    prec = np.zeros(N_SAMPLE_PTS)
    rec = np.zeros(N_SAMPLE_PTS)
    for i in range(k):
        prec[i] = tp[i] / (tp[i] + fp[i]) if tp[i] + fp[i] > 0 else 0.0
        rec[i] = tp[i] / (tp[i] + fn[i]) if tp[i] + fn[i] > 0 else 0.0
    for i in range(k):
        prec[i] = prec[i:].max()
    return float(prec[1:].sum() / (N_SAMPLE_PTS - 1) * 100.0), prec, rec


def _match_frame(gts, g_ign, d_ign, d_score, thresh):
    """Official computeStatistics(compute_fp=true) for the coupled part of one frame: gts is
    [(gt_index, [(det_index, overlap), ...]), ...] in file order; dets with score < thresh are
    inactive. Returns (tp, fn, assigned det set)."""
    tp = fn = 0
    assigned = set()
    for gi, cands in gts:
        det_idx = -1
        max_ov = 0.0
        found = False
        ign_taken = False
        for dj, ov in cands:
            if dj in assigned or d_score[dj] < thresh:
                continue
            if d_ign[dj] == 0 and (ov > max_ov or ign_taken):
                det_idx, max_ov, found, ign_taken = dj, ov, True, False
            elif d_ign[dj] == 1 and not found:
                det_idx, found, ign_taken = dj, True, True
        if not found:
            if g_ign[gi] == 0:
                fn += 1
        else:
            assigned.add(det_idx)
            if g_ign[gi] == 0 and d_ign[det_idx] == 0:
                tp += 1
    return tp, fn, assigned


def kitti_ap(g_key, g_ign, d_key, d_score, d_ign, d_indc, p_g, p_d, p_ov):
    """AP R40 of one class / difficulty / metric, following the official eval_class.

    g_ign: 0 valid GT, 1 ignored GT (neighbour class or failing the difficulty); d_ign: 0 valid,
    1 ignored (too small); d_indc: detection overlaps a DontCare region; (p_g, p_d, p_ov): the
    candidate pairs, overlap > class threshold, between GT and detections of the same frame.

    Exact but fast: a GT without candidates can only be a FN, a detection without candidates only a
    FP (or DontCare-suppressed); the rest is matched frame by frame with the official loop, once per
    distinct set of detections above the score threshold."""
    g_ign = np.asarray(g_ign)
    d_ign = np.asarray(d_ign)
    d_score = np.asarray(d_score, dtype=float)
    n_gt = int((g_ign == 0).sum())
    out = {"n_gt": n_gt, "n_det": int((d_ign == 0).sum())}
    if n_gt == 0:
        out.update(ap=None, thresholds=[], precision=[0.0] * N_SAMPLE_PTS, recall=[0.0] * N_SAMPLE_PTS,
                   tp=[], fp=[], fn=[])
        return out
    p_g = np.asarray(p_g, dtype=np.int64)
    p_d = np.asarray(p_d, dtype=np.int64)
    p_ov = np.asarray(p_ov, dtype=float)
    pf = np.asarray(g_key)[p_g]
    order = np.lexsort((p_d, p_g, pf))
    p_g, p_d, p_ov, pf = p_g[order], p_d[order], p_ov[order], pf[order]

    # frames with candidate pairs: [(gts, dets)], gts = [(gi, [(dj, ov), ...]), ...] in file order
    frames = []
    if len(pf):
        bounds = np.flatnonzero(np.diff(pf)) + 1
        for lo, hi in zip(np.r_[0, bounds], np.r_[bounds, len(pf)]):
            gl, dl, ol = p_g[lo:hi].tolist(), p_d[lo:hi].tolist(), p_ov[lo:hi].tolist()
            gts = []
            for g, d, o in zip(gl, dl, ol):
                if not gts or gts[-1][0] != g:
                    gts.append((g, []))
                gts[-1][1].append((d, o))
            frames.append((gts, sorted(set(dl))))
    gi_l = g_ign.tolist()
    di_l = d_ign.tolist()
    sc_l = d_score.tolist()

    # pass 1: scores of the TPs, each GT taking the highest-scoring unassigned candidate
    v = []
    for gts, _ in frames:
        assigned = set()
        for gi, cands in gts:
            det_idx, best = -1, NO_DETECTION
            for dj, _ov in cands:
                if dj not in assigned and sc_l[dj] > best:
                    det_idx, best = dj, sc_l[dj]
            if det_idx >= 0:
                assigned.add(det_idx)
                if gi_l[gi] == 0 and di_l[det_idx] == 0:
                    v.append(sc_l[det_idx])
    thresholds = get_thresholds(v, n_gt)
    th = np.array(thresholds, dtype=float)
    k = len(th)
    tp = np.zeros(k, np.int64)
    fp = np.zeros(k, np.int64)
    fn = np.zeros(k, np.int64)

    # pass 2, uncoupled part
    coupled_g = np.zeros(len(g_ign), bool)
    coupled_g[p_g] = True
    coupled_d = np.zeros(len(d_ign), bool)
    coupled_d[p_d] = True
    fn += int(((g_ign == 0) & ~coupled_g).sum())
    lone = np.sort(d_score[~coupled_d & (d_ign == 0) & ~np.asarray(d_indc, bool)])
    fp += len(lone) - np.searchsorted(lone, th, "left")      # lone valid detections with score >= t

    # pass 2, coupled part, frame by frame
    indc_l = np.asarray(d_indc, bool).tolist()
    for gts, dets in frames:
        ds = np.sort(d_score[dets])
        n_active = len(ds) - np.searchsorted(ds, th, "left")
        uniq, first = np.unique(n_active, return_index=True)
        for na, t0 in zip(uniq.tolist(), first.tolist()):
            sel = n_active == na
            if na == 0:
                fn[sel] += sum(1 for gi, _ in gts if gi_l[gi] == 0)
                continue
            thresh = th[t0]
            ftp, ffn, assigned = _match_frame(gts, gi_l, di_l, sc_l, thresh)
            ffp = sum(1 for dj in dets if sc_l[dj] >= thresh and di_l[dj] == 0
                      and dj not in assigned and not indc_l[dj])
            tp[sel] += ftp
            fn[sel] += ffn
            fp[sel] += ffp
    ap, prec, rec = ap_from_counts(tp, fp, fn)
    out.update(ap=ap, thresholds=thresholds, precision=prec.tolist(), recall=rec.tolist(),
               tp=tp.tolist(), fp=fp.tolist(), fn=fn.tolist())
    return out


# --------------------------------------------------------------------------------------------------
# nuScenes-style centre-distance AP
# --------------------------------------------------------------------------------------------------

def nuscenes_calc_ap(precision, min_recall=CD_MIN_RECALL, min_precision=CD_MIN_PRECISION):
    prec = np.array(precision, dtype=float)[round(100 * min_recall) + 1:] - min_precision
    prec[prec < 0] = 0
    return float(np.mean(prec)) / (1.0 - min_precision)


def center_distance_ap(g_key, g_xz, d_key, d_xz, d_score, dist_th):
    """nuScenes accumulate + calc_ap for one class and one distance threshold (returns a fraction).
    Predictions sorted by score (ties: later first, as nuScenes), each matched to the nearest untaken
    GT of its frame, a match if that distance < dist_th; precision interpolated at 101 recall points
    (np.interp, right=0), then precision and recall clipped at 0.1."""
    npos = len(g_key)
    if npos == 0:
        return None, None
    nd = len(d_key)
    if nd == 0:
        return 0.0, np.zeros(101)
    d_score = np.asarray(d_score, float)
    order = np.lexsort((-np.arange(nd), -d_score))
    rank = np.empty(nd, np.int64)
    rank[order] = np.arange(nd)
    di, gj = group_pairs(d_key, g_key)
    dist = np.hypot(d_xz[di, 0] - g_xz[gj, 0], d_xz[di, 1] - g_xz[gj, 1])
    is_tp = np.zeros(nd, bool)
    # per prediction: its candidate GTs (in GT order) and distances
    by_det = {}
    for d, g, x in zip(di.tolist(), gj.tolist(), dist.tolist()):
        by_det.setdefault(d, []).append((g, x))
    taken = set()
    for d in order.tolist():
        cands = by_det.get(d)
        if not cands:
            continue
        best, best_g = math.inf, -1
        for g, x in cands:
            if g not in taken and x < best:
                best, best_g = x, g
        if best < dist_th:
            taken.add(best_g)
            is_tp[d] = True
    if not is_tp.any():
        return 0.0, np.zeros(101)
    tp = np.cumsum(is_tp[order]).astype(float)
    fp = np.cumsum(~is_tp[order]).astype(float)
    prec = tp / (tp + fp)
    rec = tp / float(npos)
    prec_i = np.interp(np.linspace(0, 1, 101), rec, prec, right=0)
    return nuscenes_calc_ap(prec_i), prec_i


# --------------------------------------------------------------------------------------------------
# evaluation driver
# --------------------------------------------------------------------------------------------------

class ClassData:
    """Everything about one class that does not depend on difficulty or score threshold."""

    def __init__(self, cls, gt, det, protocol):
        self.cls = cls
        name = cls.lower()
        self.thr = IOU_THRESH[name]
        neighbour = NEIGHBOUR.get(name, "\0")
        rel = (gt.type == name) | (gt.type == neighbour)
        self.g = gt.subset(rel)
        self.g_valid = self.g.type == name
        self.dc = gt.subset(gt.type == "dontcare")
        self.d = det.subset(det.type == name)
        self.protocol = protocol
        if protocol.trunc_map is None:  # object labels: the truncated fraction itself
            self.g_trunc = self.g.trunc.astype(float)
        else:
            unknown = set(np.unique(self.g.trunc[self.g_valid]).tolist()) - set(protocol.trunc_map)
            if unknown:
                raise ValueError(f"truncation levels {sorted(unknown)} not in the truncation map")
            self.g_trunc = np.array([protocol.trunc_map.get(t, 1.0) for t in self.g.trunc.tolist()])
        gi, dj = group_pairs(self.g.key, self.d.key)
        bev, iou3 = pair_overlaps(self.g.xyz[gi], self.g.hwl[gi], self.g.ry[gi],
                                  self.d.xyz[dj], self.d.hwl[dj], self.d.ry[dj])
        keep = bev > 0
        self.p_g, self.p_d = gi[keep], dj[keep]
        self.p_ov = {"3d": iou3[keep], "bev": bev[keep]}
        # DontCare: 2D intersection over the detection's image box, max over the frame's regions
        self.d_dc = np.zeros(len(self.d))
        if protocol.dontcare == "2d" and len(self.dc) and len(self.d):
            di, ci = group_pairs(self.d.key, self.dc.key)
            ratio = image_overlap_over_a(self.d.box2d[di], self.dc.box2d[ci])
            np.maximum.at(self.d_dc, di, ratio)
        dct = self.thr if protocol.dontcare_thresh is None else protocol.dontcare_thresh
        self.d_indc = self.d_dc > dct if protocol.dontcare == "2d" else np.zeros(len(self.d), bool)

    def flags(self, difficulty):
        di = DIFFICULTIES.index(difficulty)
        h = self.g.box2d[:, 3] - self.g.box2d[:, 1]
        small = h <= MIN_HEIGHT[di] if self.protocol.gt_height_inclusive else h < MIN_HEIGHT[di]
        ignore = (self.g.occ > MAX_OCCLUSION[di]) | (self.g_trunc > MAX_TRUNCATION[di]) | small
        g_ign = np.where(self.g_valid & ~ignore, 0, 1)
        d_ign = (np.abs(self.d.box2d[:, 3] - self.d.box2d[:, 1]) < MIN_HEIGHT[di]).astype(np.int64)
        return g_ign, d_ign

    def kitti(self, metric, difficulty, seq=None):
        g_ign, d_ign = self.flags(difficulty)
        ov = self.p_ov[metric]
        sel = ov > self.thr
        p_g, p_d, p_ov = self.p_g[sel], self.p_d[sel], ov[sel]
        g_key, d_key, d_score, d_indc = self.g.key, self.d.key, self.d.score, self.d_indc
        if seq is not None:
            gm, dm = self.g.seq == seq, self.d.seq == seq
            gmap, dmap = np.cumsum(gm) - 1, np.cumsum(dm) - 1
            pm = gm[p_g]
            p_g, p_d, p_ov = gmap[p_g[pm]], dmap[p_d[pm]], p_ov[pm]
            g_key, g_ign = g_key[gm], g_ign[gm]
            d_key, d_score, d_ign, d_indc = d_key[dm], d_score[dm], d_ign[dm], d_indc[dm]
        return kitti_ap(g_key, g_ign, d_key, d_score, d_ign, d_indc, p_g, p_d, p_ov)

    def center_distance(self, seq=None):
        gm = self.g_valid.copy()
        dm = np.ones(len(self.d), bool)
        if seq is not None:
            gm &= self.g.seq == seq
            dm &= self.d.seq == seq
        g, d = self.g.subset(gm), self.d.subset(dm)
        res = {"n_gt": len(g), "n_det": len(d), "ap": {}}
        for th in CD_THRESHOLDS:
            ap, _ = center_distance_ap(g.key, g.xyz[:, [0, 2]], d.key, d.xyz[:, [0, 2]], d.score, th)
            res["ap"][f"{th:g}"] = None if ap is None else ap * 100.0
        vals = list(res["ap"].values())
        res["mean"] = None if any(x is None for x in vals) else float(np.mean(vals))
        return res


def evaluate_boxes(gt, det, seqmap, classes=CLASSES, per_seq=False, protocol=None):
    """All numbers, as a dict (see --json)."""
    protocol = protocol or Protocol()
    out = {"seqs": [s for s, _, _ in seqmap], "frames": int(sum(b - a for _, a, b in seqmap)),
           "protocol": protocol.as_dict(), "pooled": {}, "per_seq": {}}

    def one(cd, seq):
        r = {m: {d: cd.kitti(m, d, seq) for d in DIFFICULTIES} for m in ("3d", "bev")}
        r["center_distance"] = cd.center_distance(seq)
        return r

    for cls in classes:
        cd = ClassData(cls, gt, det, protocol)
        out["pooled"][cls] = one(cd, None)
        if per_seq:
            for i, (s, _, _) in enumerate(seqmap):
                out["per_seq"].setdefault(s, {})[cls] = one(cd, i)

    def cd_map(block):
        means = [block[c]["center_distance"]["mean"] for c in classes]
        means = [m for m in means if m is not None]
        return float(np.mean(means)) if means else None

    out["center_distance_mAP"] = cd_map(out["pooled"])
    for s in out["per_seq"]:
        out["per_seq"][s]["center_distance_mAP"] = cd_map(out["per_seq"][s])
    return out


def evaluate(root, results_dir=None, seqs=None, classes=CLASSES, per_seq=False, protocol=None,
             det_pointrcnn=None, warn=print, frames=None):
    seqmap = read_seqmap(root, seqs)
    if frames is not None:  # (first, last_exclusive): only these frames of each sequence
        seqmap = [(s, max(a, frames[0]), min(b, frames[1])) for s, a, b in seqmap]
    gt = load_groundtruth(root, seqmap)
    if det_pointrcnn is not None:
        det = load_pointrcnn(det_pointrcnn, seqmap, warn)
    else:
        det = load_results(results_dir, seqmap, warn)
    return evaluate_boxes(gt, det, seqmap, classes, per_seq, protocol)


# --------------------------------------------------------------------------------------------------
# output
# --------------------------------------------------------------------------------------------------

def _f(x):
    return "n/a" if x is None else f"{x:.2f}"


def markdown(res, classes):
    lines = []
    seqs = res["seqs"]
    if res.get("layout") == "object":
        lines.append(f"## KITTI AP R40 (%), object frames {res['frames_spec']} ({res['frames']} frames), pooled")
    else:
        lines.append(f"## KITTI AP R40 (%), sequences {','.join(seqs)} ({res['frames']} frames), pooled")
    lines.append("")
    lines.append("| class | IoU | 3D easy | 3D moderate | 3D hard | BEV easy | BEV moderate | BEV hard "
                 "| GT easy / mod / hard |")
    lines.append("|---|---:|---:|---:|---:|---:|---:|---:|---:|")
    for c in classes:
        r = res["pooled"][c]
        ngt = " / ".join(str(r["3d"][d]["n_gt"]) for d in DIFFICULTIES)
        lines.append(f"| {c} | {IOU_THRESH[c.lower()]:g} | "
                     + " | ".join(_f(r[m][d]["ap"]) for m in ("3d", "bev") for d in DIFFICULTIES)
                     + f" | {ngt} |")
    lines.append("")
    lines.append("## nuScenes-style BEV centre-distance AP (%), pooled")
    lines.append("")
    lines.append("| class | d=0.5 m | d=1 m | d=2 m | d=4 m | mean | GT | detections |")
    lines.append("|---|---:|---:|---:|---:|---:|---:|---:|")
    for c in classes:
        r = res["pooled"][c]["center_distance"]
        lines.append(f"| {c} | " + " | ".join(_f(r["ap"][f"{t:g}"]) for t in CD_THRESHOLDS)
                     + f" | {_f(r['mean'])} | {r['n_gt']} | {r['n_det']} |")
    lines.append(f"| **mAP** | | | | | {_f(res['center_distance_mAP'])} | | |")
    if res["per_seq"]:
        lines.append("")
        lines.append("## Per frame" if res.get("layout") == "object" else "## Per sequence")
        lines.append("")
        lines.append(f"| {'frame' if res.get('layout') == 'object' else 'seq'} | class | 3D easy | 3D mod | 3D hard | BEV easy | BEV mod | BEV hard | CD mean "
                     "| GT mod |")
        lines.append("|---|---|---:|---:|---:|---:|---:|---:|---:|---:|")
        for s in seqs:
            for c in classes:
                r = res["per_seq"][s][c]
                lines.append(f"| {s} | {c} | "
                             + " | ".join(_f(r[m][d]["ap"]) for m in ("3d", "bev") for d in DIFFICULTIES)
                             + f" | {_f(r['center_distance']['mean'])} | {r['3d']['moderate']['n_gt']} |")
    return "\n".join(lines)


def parse_trunc_map(text):
    m = {}
    for item in text.split(","):
        k, v = item.split(":")
        m[float(k)] = float(v)
    return m


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--root", help="kitti_tracking folder (seqmaps/, training/label_02/)")
    ap.add_argument("--object-root", metavar="DIR",
                    help="object mode: a kitti_object folder (training/label_2/NNNNNN.txt), results DIR/NNNNNN.txt")
    src = ap.add_mutually_exclusive_group(required=True)
    src.add_argument("--results", help="folder of SEQ.txt result files (18-column KITTI tracking format)")
    src.add_argument("--det-pointrcnn", metavar="DIR",
                     help="evaluate the PointRCNN folder format (DIR/{Car,Pedestrian,Cyclist}/SEQ.txt)")
    ap.add_argument("--seqs", help="comma separated, default: every sequence of seqmaps/dev.seqmap")
    ap.add_argument("--classes", default=",".join(CLASSES))
    ap.add_argument("--json", help="write every number to this file")
    ap.add_argument("--per-seq", action="store_true", help="also evaluate each sequence alone")
    ap.add_argument("--trunc-map", default=None,
                    help="label truncation level -> fraction (default 0:0,1:1,2:1: only level 0 evaluated; "
                         "object mode: the labelled fraction itself)")
    ap.add_argument("--dontcare", choices=("2d", "off"), default="2d",
                    help="2d (default): unmatched detections whose image box lies in a DontCare region "
                         "are ignored; off: no DontCare handling")
    ap.add_argument("--dontcare-thresh", type=float, default=None,
                    help="intersection over the detection's 2D area above which it is in DontCare "
                         "(default: the class IoU threshold, as the official code)")
    ap.add_argument("--frames", metavar="A:B",
                    help="only frames A..B-1 of each sequence; object mode: val|train|all|ID[,ID...] (default all)")
    a = ap.parse_args(argv)
    if (a.root is None) == (a.object_root is None):
        ap.error("one of --root (tracking) or --object-root (object) is required")
    if a.object_root is not None and (a.det_pointrcnn or a.seqs):
        ap.error("--object-root takes --results and --frames, not --det-pointrcnn or --seqs")
    classes = [c.strip() for c in a.classes.split(",") if c.strip()]
    for c in classes:
        if c.lower() not in IOU_THRESH:
            ap.error(f"unknown class {c}; known: {', '.join(CLASSES)}")
    classes = [next(k for k in CLASSES if k.lower() == c.lower()) for c in classes]
    seqs = [s.strip() for s in a.seqs.split(",")] if a.seqs else None
    trunc_map = a.trunc_map if a.trunc_map is not None else (None if a.object_root else "0:0,1:1,2:1")
    protocol = Protocol(trunc_map=parse_trunc_map(trunc_map) if trunc_map is not None else None,
                        dontcare=a.dontcare, dontcare_thresh=a.dontcare_thresh)
    t0 = time.time()
    warn = lambda m: print(m, file=sys.stderr)  # noqa: E731
    if a.object_root is not None:
        try:
            res = evaluate_object(a.object_root, a.results, a.frames or "all", classes, a.per_seq, protocol, warn)
        except ValueError as e:
            ap.error(str(e))
    else:
        frames = tuple(int(x) for x in a.frames.split(":")) if a.frames else None
        res = evaluate(a.root, a.results, seqs, classes, a.per_seq, protocol, a.det_pointrcnn, warn=warn,
                       frames=frames)
    res["source"] = {"results": a.results, "det_pointrcnn": a.det_pointrcnn}
    if a.object_root is not None:
        res["source"]["object_root"] = a.object_root
    res["seconds"] = time.time() - t0
    print(markdown(res, classes))
    print(f"\n({res['seconds']:.1f} s)", file=sys.stderr)
    if a.json:
        with open(a.json, "w") as f:
            json.dump(res, f, indent=1)
    return 0


if __name__ == "__main__":
    sys.exit(main())
