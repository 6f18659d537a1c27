#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Writes the nuScenes keyframe of ../shared/data/nuscenes/mmdet3d_demo_sample (scene-0061, mini_train,
Singapore; an mmdet3d v1.1 info file) as a one-sample pack in the nuscenes_minival layout, so that
good-nusc runs on it unchanged:

    nusc_keyframe_pack.py INFO.json OUT_DIR

OUT_DIR/samples.json (one sample, the six cameras), gt.json (the 69 boxes of the ten detection classes,
global frame), gt_bicycle_racks.json (empty), detections/gt_lidar.json and detections/gt_camera.json (the
ground truth written as a 3D detector's and as a camera detector's submission, score 0.9: the keyframe has
no detector output; these exercise the frames, the six-camera projection and the matching, not accuracy).

Frames: the info's LiDAR boxes are [x, y, z_bottom, dx, dy, dz, yaw] (mmdet3d v1.x: dx along the heading,
yaw = the nuScenes yaw in the LiDAR frame), so centre = z + dz/2 and wlh = (dy, dx, dz); they go to global
with lidar2ego and ego2global. The info gives each camera's lidar2cam (which includes the ego motion
between the camera's and the LiDAR's timestamps) but not the camera's own ego pose: the camera's
ego2global is written as ego2global lidar2ego inv(lidar2cam) inv(cam2ego), so that the pack's chain
inv(cam2ego) inv(cam.ego2global) ego2global lidar2ego gives back the info's lidar2cam exactly.
Velocities (LiDAR frame [vx, vy]) are rotated to global.
"""
import json
import math
import os
import sys

import numpy as np

CLASSES = ['car', 'truck', 'trailer', 'bus', 'construction_vehicle', 'bicycle', 'motorcycle', 'pedestrian',
           'traffic_cone', 'barrier']


def quat_yaw(yaw):
    return [math.cos(yaw / 2), 0.0, 0.0, math.sin(yaw / 2)]


def main():
    if len(sys.argv) != 3:
        print(__doc__)
        return 2
    info = json.load(open(sys.argv[1]))
    out = sys.argv[2]
    cats = {v: k for k, v in info['metainfo']['categories'].items()}
    d = info['data_list'][0]
    e2g = np.array(d['ego2global'], float)
    l2e = np.array(d['lidar_points']['lidar2ego'], float)
    g_l = e2g @ l2e
    t_us = int(round(float(d['timestamp']) * 1e6))
    cams = {}
    for name, c in d['images'].items():
        K = np.array(c['cam2img'], float)[:3, :3]
        c2e = np.array(c['cam2ego'], float)
        l2c = np.array(c['lidar2cam'], float)
        cam_e2g = g_l @ np.linalg.inv(l2c) @ np.linalg.inv(c2e)
        cams[name] = {'sample_data_token': c.get('sample_data_token', ''), 'filename': c.get('img_path', ''),
                      'width': 1600, 'height': 900, 'intrinsic': K.tolist(), 'cam2ego': c2e.tolist(),
                      'ego2global': cam_e2g.tolist(), 'timestamp_us': int(round(float(c['timestamp']) * 1e6))}
    tok = d['token']
    sample = {'sample_token': tok, 'scene_name': 'scene-0061', 'log_name': 'n015-2018-07-24-11-22-45+0800',
              'timestamp_us': t_us, 'prev': None, 'next': None, 'ego2global': e2g.tolist(), 'lidar2ego': l2e.tolist(),
              'lidar': {'sample_data_token': '', 'filename': d['lidar_points']['lidar_path'], 'timestamp_us': t_us},
              'cameras': cams}
    gt, dets, skipped = [], [], 0
    for inst in d['instances']:
        if inst['bbox_label_3d'] not in cats:
            skipped += 1
            continue
        x, y, z, dx, dy, dz, yaw = inst['bbox_3d']
        c = g_l @ np.array([x, y, z + dz / 2, 1.0])
        hd = g_l[:3, :3] @ np.array([math.cos(yaw), math.sin(yaw), 0.0])
        v = g_l[:3, :3] @ np.array([inst['velocity'][0], inst['velocity'][1], 0.0])
        box = {'translation': [float(a) for a in c[:3]], 'size': [dy, dx, dz],
               'rotation': quat_yaw(math.atan2(hd[1], hd[0])), 'velocity': [float(v[0]), float(v[1])] if np.all(np.isfinite(v)) else None,
               'detection_name': cats[inst['bbox_label_3d']]}
        npts = int(inst.get('num_lidar_pts', 0)), int(inst.get('num_radar_pts', 0))
        gt.append({**box, 'num_lidar_pts': npts[0], 'num_radar_pts': npts[1], 'valid': sum(npts) > 0,
                   'ego_dist': float(np.hypot(*(c[:2] - e2g[:2, 3]))), 'attribute_name': ''})
        dets.append({**box, 'sample_token': tok, 'detection_score': 0.9, 'attribute_name': ''})
    os.makedirs(os.path.join(out, 'detections'), exist_ok=True)
    # strict JSON (no NaN): an unknown GT velocity is null, as in the minival pack
    json.dump([sample], open(os.path.join(out, 'samples.json'), 'w'), indent=1)
    json.dump({tok: gt}, open(os.path.join(out, 'gt.json'), 'w'))
    json.dump({tok: []}, open(os.path.join(out, 'gt_bicycle_racks.json'), 'w'))
    meta = {'use_camera': False, 'use_lidar': True, 'use_radar': False, 'use_map': False, 'use_external': False}
    for name in ('gt_lidar', 'gt_camera'):
        json.dump({'meta': {**meta, 'detector': f'ground truth as {name}'}, 'results': {tok: dets}},
                  open(os.path.join(out, 'detections', name + '.json'), 'w'))
    print(f'{out}: 1 sample, 6 cameras, {len(gt)} boxes ({skipped} of no detection class skipped)')
    return 0


if __name__ == '__main__':
    sys.exit(main())
