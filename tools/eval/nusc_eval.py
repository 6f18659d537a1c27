#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""nuScenes detection metrics of submission files on a pack (../shared/data/nuscenes_minival layout),
scored with the nuscenes-devkit's own functions: its DetectionBox / EvalBoxes, accumulate, calc_ap,
calc_tp and DetectionMetrics, config detection_cvpr_2019, after the devkit's filters (class range on the
xy distance to the ego pose of the keyframe, GT boxes without LiDAR or radar points removed, bicycles /
motorcycles inside bike racks removed). No nuScenes tables are needed: GT and poses come from the pack.

NDS: the packs have GT attributes but the fused outputs carry none, so the attribute error is taken as 1
for every class ("NDS (AAE:=1)" of the pack README): NDS = (5 mAP + sum over ATE, ASE, AOE, AVE of
(1 - min(1, mTPE))) / 10. The devkit's official nd_score (with the submitted attributes, '' here) is given
too. Classes without GT in the pack get AP 0 and TP errors 1, as in the devkit (4 of 10 in the dev pack).

The project's own centre-distance mAP (kitti_eval.center_distance_ap, the KITTI evaluator's nuScenes-style AP:
no devkit code; greedy by score, BEV centre distance, 101-point precision-recall, precision and recall below
0.1 clipped) is computed on the same boxes, filtered by this file's own code, as a cross-check of the devkit
figure (--crosscheck).

    nusc_eval.py PACK RESULTS.json [RESULTS.json ...] [--per-class] [--json OUT] [--crosscheck]
    nusc_eval.py PACK --compare BASE.json FUSED.json [--per-class]   (Table I row: relative change)
"""
import argparse
import json
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import kitti_eval  # noqa: E402  (the project's own centre-distance AP)

DIST_THS = (0.5, 1.0, 2.0, 4.0)
CLASSES = ('car', 'truck', 'bus', 'trailer', 'construction_vehicle', 'pedestrian', 'motorcycle', 'bicycle',
           'traffic_cone', 'barrier')
TP_NAMES = ('trans_err', 'scale_err', 'orient_err', 'vel_err', 'attr_err')


def load_pack(pack):
    """samples (list), gt ({token: [box]}), racks ({token: [box]}) of a pack."""
    def rd(name):
        p = os.path.join(pack, name)
        if not os.path.exists(p):
            raise SystemExit(f'nusc_eval: {p} missing (not a pack laid out as nuscenes_minival)')
        with open(p) as f:
            return json.load(f)
    samples = rd('samples.json')
    gt = rd('gt.json')
    racks = rd('gt_bicycle_racks.json') if os.path.exists(os.path.join(pack, 'gt_bicycle_racks.json')) else {}
    return samples, gt, racks


def load_results(path, samples):
    with open(path) as f:
        res = json.load(f)['results']
    toks = {s['sample_token'] for s in samples}
    extra = set(res) - toks
    if extra:
        raise SystemExit(f'nusc_eval: {path}: {len(extra)} sample tokens not in the pack')
    missing = toks - set(res)
    if missing:
        raise SystemExit(f'nusc_eval: {path}: {len(missing)} sample tokens of the pack missing')
    return res


def _in_box_xy_z(p, box):
    """Is point p inside the (yaw-rotated) box? box: translation, size (wlh), rotation (qw..qz)."""
    w, l, h = box['size']
    qw, qx, qy, qz = box['rotation']
    yaw = np.arctan2(2 * (qw * qz + qx * qy), 1 - 2 * (qy * qy + qz * qz))
    d = np.asarray(p, float) - np.asarray(box['translation'], float)
    c, s = np.cos(yaw), np.sin(yaw)
    x, y = c * d[0] + s * d[1], -s * d[0] + c * d[1]
    return abs(x) <= l / 2 and abs(y) <= w / 2 and abs(d[2]) <= h / 2


def filtered_boxes(samples, gt, racks, results, class_range):
    """Per sample: (gt list, pred list) of plain dicts after the devkit's three filters (own code), with
    'ego_dist'; used by the own mAP. The devkit path below does the same with its own classes."""
    out = {}
    for s in samples:
        tok = s['sample_token']
        ego = np.array(s['ego2global'])[:3, 3]
        rk = racks.get(tok, [])

        def keep(b, is_gt):
            dist = float(np.hypot(*(np.array(b['translation'][:2]) - ego[:2])))
            if not dist < class_range[b['detection_name']]:
                return False
            if is_gt and b['num_lidar_pts'] + b['num_radar_pts'] == 0:
                return False
            if b['detection_name'] in ('bicycle', 'motorcycle') and any(_in_box_xy_z(b['translation'], r) for r in rk):
                return False
            return True
        out[tok] = ([b for b in gt[tok] if keep(b, True)], [b for b in results[tok] if keep(b, False)])
    return out


def own_map(fb, classes):
    """The project's own centre-distance AP per class and threshold: kitti_eval.center_distance_ap (the
    evaluator's nuScenes-style AP, no devkit code; checked against the devkit on KITTI), on the boxes
    filtered by filtered_boxes (own code). Keys are the sample tokens, coordinates the global xy."""
    aps = {}
    for c in classes:
        g = [(t, b['translation'][:2]) for t, (gl, _) in fb.items() for b in gl if b['detection_name'] == c]
        d = [(t, b['translation'][:2], float(b['detection_score'])) for t, (_, pl) in fb.items() for b in pl
             if b['detection_name'] == c]
        g_key = np.array([x[0] for x in g])
        g_xy = np.array([x[1] for x in g], float).reshape(-1, 2)
        d_key = np.array([x[0] for x in d])
        d_xy = np.array([x[1] for x in d], float).reshape(-1, 2)
        d_score = np.array([x[2] for x in d], float)
        aps[c] = {}
        for th in DIST_THS:
            ap, _ = kitti_eval.center_distance_ap(g_key, g_xy, d_key, d_xy, d_score, th)
            aps[c][th] = 0.0 if ap is None else ap  # no GT: AP 0, as the devkit counts it
    return aps


def devkit_metrics(samples, gt, racks, results, cfg_name='detection_cvpr_2019'):
    """The nuScenes metrics with the devkit's own functions; a dict like DetectionMetrics.serialize() plus
    'NDS_aae1', 'mAP_present', GT / prediction counts after the filters."""
    from nuscenes.eval.common.data_classes import EvalBoxes
    from nuscenes.eval.detection.algo import accumulate, calc_ap, calc_tp
    from nuscenes.eval.detection.config import config_factory
    from nuscenes.eval.detection.constants import TP_METRICS
    from nuscenes.eval.detection.data_classes import DetectionBox, DetectionMetrics, DetectionMetricDataList
    from nuscenes.utils.data_classes import Box
    from nuscenes.utils.geometry_utils import points_in_box
    from pyquaternion import Quaternion

    cfg = config_factory(cfg_name)
    ego = {s['sample_token']: np.array(s['ego2global'])[:3, 3] for s in samples}

    def boxes(src, is_gt):
        eb = EvalBoxes()
        for s in samples:
            tok = s['sample_token']
            lst = src[tok]
            if not is_gt and len(lst) > cfg.max_boxes_per_sample:
                raise SystemExit(f'nusc_eval: sample {tok}: {len(lst)} boxes > {cfg.max_boxes_per_sample}')
            bs = []
            for b in lst:
                vel = b.get('velocity')
                box = DetectionBox(
                    sample_token=tok, translation=tuple(b['translation']), size=tuple(b['size']),
                    rotation=tuple(b['rotation']),
                    velocity=(np.nan, np.nan) if vel is None else tuple(vel),
                    num_pts=(b['num_lidar_pts'] + b['num_radar_pts']) if is_gt else -1,
                    detection_name=b['detection_name'],
                    detection_score=-1.0 if is_gt else float(b['detection_score']),
                    attribute_name=b.get('attribute_name', ''))
                box.ego_translation = tuple(float(x) for x in np.array(b['translation']) - ego[tok])
                bs.append(box)
            eb.add_boxes(tok, bs)
        return eb

    def filt(eb):
        for tok in eb.sample_tokens:
            keep = [b for b in eb[tok] if b.ego_dist < cfg.class_range[b.detection_name]]
            keep = [b for b in keep if b.num_pts != 0]
            rk = [Box(r['translation'], r['size'], Quaternion(r['rotation'])) for r in racks.get(tok, [])]
            keep = [b for b in keep if not (b.detection_name in ('bicycle', 'motorcycle') and any(
                np.sum(points_in_box(r, np.array(b.translation).reshape(3, 1))) > 0 for r in rk))]
            eb.boxes[tok] = keep
        return eb

    gtb = filt(boxes(gt, True))
    prb = filt(boxes(results, False))
    mdl = DetectionMetricDataList()
    for c in cfg.class_names:
        for th in cfg.dist_ths:
            mdl.set(c, th, accumulate(gtb, prb, c, cfg.dist_fcn_callable, th))
    m = DetectionMetrics(cfg)
    for c in cfg.class_names:
        for th in cfg.dist_ths:
            m.add_label_ap(c, th, calc_ap(mdl[(c, th)], cfg.min_recall, cfg.min_precision))
        for tpn in TP_METRICS:  # as DetectionEval.evaluate: no AOE for cones, no AVE / AAE for cones and barriers
            if (c == 'traffic_cone' and tpn in ('attr_err', 'vel_err', 'orient_err')) or \
                    (c == 'barrier' and tpn in ('attr_err', 'vel_err')):
                tp = np.nan
            else:
                tp = calc_tp(mdl[(c, cfg.dist_th_tp)], cfg.min_recall, tpn)
            m.add_label_tp(c, tpn, tp)
    m.add_runtime(0.0)
    out = m.serialize()
    out['label_aps'] = {c: {float(k): float(v) for k, v in d.items()} for c, d in out['label_aps'].items()}
    ts = out['tp_scores']
    out['NDS_aae1'] = float((cfg.mean_ap_weight * out['mean_ap'] + sum(v for k, v in ts.items() if k != 'attr_err'))
                            / (cfg.mean_ap_weight + len(ts)))
    n_gt = {c: sum(1 for b in gtb.all if b.detection_name == c) for c in cfg.class_names}
    n_pr = {c: sum(1 for b in prb.all if b.detection_name == c) for c in cfg.class_names}
    present = [c for c in cfg.class_names if n_gt[c] > 0]
    out['mAP_present'] = float(np.mean([out['mean_dist_aps'][c] for c in present])) if present else 0.0
    out['classes_present'] = present
    out['n_gt'] = n_gt
    out['n_pred'] = n_pr
    out['class_range'] = cfg.class_range
    out['class_names'] = list(cfg.class_names)
    return out


def summary(name, m):
    te = m['tp_errors']
    return (f"{name:28s} NDS(AAE:=1) {m['NDS_aae1']:.4f}  mAP {m['mean_ap']:.4f}  mATE {te['trans_err']:.4f}  "
            f"mASE {te['scale_err']:.4f}  mAOE {te['orient_err']:.4f}  mAVE {te['vel_err']:.4f}  "
            f"NDS(devkit) {m['nd_score']:.4f}  mAP_present {m['mAP_present']:.4f}")


def per_class(m):
    lines = []
    for c in m['class_names']:
        ap = m['label_aps'][c]
        tp = m['label_tp_errors'][c]
        f = lambda v: 'nan' if v is None or (isinstance(v, float) and np.isnan(v)) else f'{v:.3f}'  # noqa: E731
        lines.append(f"    {c:20s} gt {m['n_gt'][c]:5d} pred {m['n_pred'][c]:5d} AP {m['mean_dist_aps'][c]:.3f} "
                     f"(0.5/1/2/4: {'/'.join(f(ap[k]) for k in sorted(ap, key=float))}) ATE {f(tp['trans_err'])} "
                     f"ASE {f(tp['scale_err'])} AOE {f(tp['orient_err'])} AVE {f(tp['vel_err'])}")
    return lines


def rel(a, b, lower_better=False):
    if a == 0:
        return float('nan')
    return 100.0 * ((a - b) if lower_better else (b - a)) / a


def nan_to_none(x):
    if isinstance(x, dict):
        return {str(k): nan_to_none(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [nan_to_none(v) for v in x]
    if isinstance(x, float) and not np.isfinite(x):
        return None
    return x


def evaluate_file(pack_data, path, crosscheck=False):
    samples, gt, racks = pack_data
    res = load_results(path, samples)
    m = devkit_metrics(samples, gt, racks, res)
    if crosscheck:
        fb = filtered_boxes(samples, gt, racks, res, m['class_range'])
        own = own_map(fb, m['class_names'])
        m['own_label_aps'] = own
        m['own_mean_ap'] = float(np.mean([np.mean([own[c][t] for t in DIST_THS]) for c in m['class_names']]))
        m['own_vs_devkit_max_abs_ap_diff'] = float(max(
            abs(own[c][t] - m['label_aps'][c][t]) for c in m['class_names'] for t in DIST_THS))
    return m


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument('pack')
    ap.add_argument('results', nargs='*')
    ap.add_argument('--compare', nargs=2, metavar=('BASE', 'FUSED'))
    ap.add_argument('--per-class', action='store_true')
    ap.add_argument('--crosscheck', action='store_true', help='also the project-own centre-distance mAP')
    ap.add_argument('--json', help='write the metrics here')
    a = ap.parse_args()
    pack_data = load_pack(a.pack)
    allm = {}
    files = list(a.results) + (list(a.compare) if a.compare else [])
    for p in files:
        if not os.path.exists(p):
            raise SystemExit(f'nusc_eval: {p} missing')
        m = evaluate_file(pack_data, p, a.crosscheck)
        allm[p] = m
        print(summary(os.path.basename(p), m))
        if a.crosscheck:
            print(f"    own centre-distance mAP {m['own_mean_ap']:.4f} vs devkit {m['mean_ap']:.4f}; "
                  f"largest per-class / threshold AP difference {m['own_vs_devkit_max_abs_ap_diff']:.2e}")
        if a.per_class:
            print('\n'.join(per_class(m)))
    if a.compare:
        b, f = allm[a.compare[0]], allm[a.compare[1]]
        tb, tf = b['tp_errors'], f['tp_errors']
        print(f"relative: NDS {rel(b['NDS_aae1'], f['NDS_aae1']):+.2f} %  mAP {rel(b['mean_ap'], f['mean_ap']):+.2f} %  "
              + '  '.join(f"{k} {rel(tb[k], tf[k], True):+.2f} %" for k in TP_NAMES[:4]))
        for c in b['class_names']:
            if b['n_gt'][c]:
                d = 100 * (f['mean_dist_aps'][c] - b['mean_dist_aps'][c])
                print(f"    {c:20s} AP {100 * b['mean_dist_aps'][c]:6.2f} -> {100 * f['mean_dist_aps'][c]:6.2f} ({d:+.2f})")
    if a.json:
        with open(a.json, 'w') as fo:
            json.dump(nan_to_none(allm), fo, indent=1)
    return 0


if __name__ == '__main__':
    sys.exit(main())
