#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Writes the nuScenes keyframe of ../shared/data/nuscenes/mmdet3d_demo_sample as a
plain-text scene for good-multicam: six cameras and the 69 ground-truth boxes.

    nuscenes_scene.py INFO.json OUT.txt

Lines: `camera NAME P(12, row-major 3x4: cam2img padded) R(9) t(3) (lidar2cam) W H`
and `box ID CLASS cx cy cz l w h yaw` (LiDAR frame; cz is the geometric centre: mmdet3d's
bbox_3d has the bottom centre; sizes l w h along x_size, y_size, z_size).
Classes: car 0, pedestrian 1, bicycle and motorcycle 2, truck 3, bus 4, trailer and
construction_vehicle 5, traffic_cone 6, barrier 7.
"""
import json
import sys

CLASS = {"car": 0, "pedestrian": 1, "bicycle": 2, "motorcycle": 2, "truck": 3, "bus": 4, "trailer": 5,
         "construction_vehicle": 5, "traffic_cone": 6, "barrier": 7}


def main():
    info = json.load(open(sys.argv[1]))
    cats = {v: k for k, v in info["metainfo"]["categories"].items()}
    d = info["data_list"][0]
    out = []
    for name, cam in d["images"].items():
        K = cam["cam2img"]
        P = [K[0][0], K[0][1], K[0][2], 0.0, K[1][0], K[1][1], K[1][2], 0.0, K[2][0], K[2][1], K[2][2], 0.0]
        T = cam["lidar2cam"]
        R = [T[r][c] for r in range(3) for c in range(3)]
        t = [T[r][3] for r in range(3)]
        out.append("camera " + name + " " + " ".join(repr(float(v)) for v in P + R + t) + " 1600 900")
    skipped = 0
    for i, inst in enumerate(d["instances"]):
        x, y, z, l, w, h, yaw = inst["bbox_3d"]
        if inst["bbox_label_3d"] not in cats:  # -1: a category outside the ten detection classes
            skipped += 1
            continue
        cls = CLASS[cats[inst["bbox_label_3d"]]]
        out.append(f"box {i} {cls} {x!r} {y!r} {z + h / 2!r} {l!r} {w!r} {h!r} {yaw!r}")
    open(sys.argv[2], "w").write("\n".join(out) + "\n")
    print(f"{sys.argv[2]}: {len(d['images'])} cameras, {len(d['instances']) - skipped} boxes "
          f"({skipped} of no detection class skipped)")


if __name__ == "__main__":
    main()
