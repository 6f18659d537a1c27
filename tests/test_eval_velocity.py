# SPDX-License-Identifier: MIT
"""Tests of tools/eval/eval_velocity.py's reference velocities, parsing and pairing, on hand-made labelled
tracks (no good-kitti, no data):  .venv/bin/python -m pytest -q tests/test_eval_velocity.py"""
import os
import sys

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "tools", "eval"))
import eval_velocity as ev  # noqa: E402

# camera x = -y_lidar, y = -z_lidar, z = x_lidar (KITTI's axes), R0 = I, no offset
CALIB = ("P2: 720 0 621 0 0 720 187.5 0 0 0 1 0\nR0_rect: 1 0 0 0 1 0 0 0 1\n"
         "Tr_velo_to_cam: 0 -1 0 0 0 0 -1 0 1 0 0 0\n")


def label(frame, tid, cls, x, y, z, h=1.5):
    return f"{frame} {tid} {cls} 0 0 0 0 0 10 10 {h} 1.6 3.9 {x} {y} {z} 0\n"


def write_root(tmp, lines):
    for d in ("training/calib", "training/label_02"):
        os.makedirs(os.path.join(tmp, d), exist_ok=True)
    with open(os.path.join(tmp, "training/calib/0000.txt"), "w") as f:
        f.write(CALIB)
    with open(os.path.join(tmp, "training/label_02/0000.txt"), "w") as f:
        f.writelines(lines)
    return str(tmp)


def test_constant_velocity_track_exact(tmp_path):
    # a car moving 1 m per frame away from the camera (camera z = LiDAR x) and 0.5 m to the right (camera
    # x = -LiDAR y): vx = 10 m/s, vy = -5 m/s at every frame, the ends one-sided
    lines = [label(f, 7, "Car", 0.5 * f, 1.6, 10.0 + f) for f in range(6)]
    gt = ev.gt_velocities(write_root(tmp_path, lines), "0000", 2)
    assert sorted(gt) == list(range(6))
    for f, objs in gt.items():
        (cls, x, y, vx, vy), = objs
        assert cls == "Car"
        assert abs(x - (10.0 + f)) < 1e-9 and abs(y + 0.5 * f) < 1e-9
        assert abs(vx - 10.0) < 1e-9 and abs(vy + 5.0) < 1e-9


def test_one_frame_track_has_no_velocity_and_dontcare_is_skipped(tmp_path):
    lines = [label(3, 1, "Pedestrian", 0, 1.6, 8.0), label(3, -1, "DontCare", 0, 1.6, 8.0),
             label(4, 2, "Van", 0, 1.6, 20.0), label(5, 2, "Van", 0, 1.6, 21.0)]
    gt = ev.gt_velocities(write_root(tmp_path, lines), "0000", 2)
    assert 3 not in gt                                     # the pedestrian: one frame
    assert [o[0] for o in gt[4]] == ["Car"]                # Van counts as Car
    assert abs(gt[4][0][3] - 10.0) < 1e-9


def test_central_difference_smooths_a_jitter(tmp_path):
    # one labelled position 0.3 m off: the +-2 difference at the middle frame does not see it
    xs = [10.0, 11.0, 12.3, 13.0, 14.0]
    lines = [label(f, 1, "Cyclist", 0, 1.6, x) for f, x in enumerate(xs)]
    gt = ev.gt_velocities(write_root(tmp_path, lines), "0000", 2)
    assert abs(gt[2][0][3] - 10.0) < 1e-9
    # frame 1: the window +-2 clipped to the track, frames 0 and 3: (13 - 10) m / 0.3 s
    assert abs(gt[1][0][3] - (13.0 - 10.0) / 0.3) < 1e-9
    # a one-frame difference would have seen it: (12.3 - 11) / 0.1 = 13 m/s


def test_pairing_nearest_within_two_metres():
    est = [("Car", 10.0, 0.0, 9.0, 0.0), ("Car", 30.0, 0.0, 0.0, 0.0), ("Pedestrian", 10.2, 0.0, 1.0, 0.0)]
    gt = [("Car", 10.5, 0.0, 10.0, 0.0), ("Car", 33.0, 0.0, 0.0, 0.0)]
    assert ev.pair(est, gt, "Car") == [1.0]                # the second car is 3 m from any label
    assert ev.pair(est, gt, "Pedestrian") == []


def test_tracked_reads_the_can_ref_lines(tmp_path):
    p = tmp_path / "x.ref"
    p.write_text("# frame obj_index class ...\n"
                 "0 0 0 0 5 13.8 4.6 -0.7 1.5 -2 4.4 1.8 1.9 0.5 0.99\n"
                 "0 1 1 0 0 8.7 -6.3 -0.8 nan nan 0.9 0.7 1.7 -0.1 0.99\n"
                 "1 0 2 0 9 5 1 -0.8 3 4 1.8 0.6 1.7 0 0.9\n")
    t = ev.tracked(str(p))
    assert t == {0: [("Car", 13.8, 4.6, 1.5, -2.0, None)], 1: [("Cyclist", 5.0, 1.0, 3.0, 4.0, None)]}
    assert np.hypot(*t[1][0][3:]) == 5.0


def test_variance_column_and_normalised_error(tmp_path):
    p = tmp_path / "v.ref"
    p.write_text("0 0 0 0 5 10.0 0.0 -0.7 3.0 4.0 4.4 1.8 1.9 0.5 0.99 0.25\n")
    t = ev.tracked(str(p))
    assert t == {0: [("Car", 10.0, 0.0, 3.0, 4.0, 0.25)]}
    # paired with a label 0.5 m away whose reference velocity is (3, 3): error 1 m/s, error^2 / var = 4
    trip = ev.pair(t[0], [("Car", 10.5, 0.0, 3.0, 3.0)], "Car", with_ref=True)
    assert len(trip) == 1
    err, sp, sp_ref, nees = trip[0]
    assert abs(err - 1.0) < 1e-12 and abs(sp - 5.0) < 1e-12 and abs(sp_ref - np.hypot(3.0, 3.0)) < 1e-12
    assert abs(nees - 4.0) < 1e-12


def rz(a):
    return np.array([[np.cos(a), -np.sin(a), 0.0], [np.sin(a), np.cos(a), 0.0], [0.0, 0.0, 1.0]])


def test_over_ground_with_poses(tmp_path):
    # a parked car at (20, 3) in the first frame's LiDAR frame; the sensor drives 1 m per frame along its x and
    # turns 0.05 rad per frame. Sensor frame: the car moves (about -10 m/s); over ground (with the poses, as
    # good-kitti --poses-out writes them: frame R t, LiDAR(i) -> LiDAR(0)) it stands still.
    w = np.array([20.0, 3.0, -0.9])
    poses, lines = {}, []
    for f in range(8):
        R, t = rz(0.05 * f), np.array([float(f), 0.1 * f * f, 0.0])
        poses[f] = (R, t)
        p = R.T @ (w - t)  # the car in LiDAR(f): x fwd, y left, z up -> camera x = -y, y = -z, z = x
        lines.append(label(f, 3, "Car", -p[1], -p[2] + 0.75, p[0]))  # bottom centre: + h / 2 = 0.75
    path = os.path.join(tmp_path, "poses.txt")
    with open(path, "w") as fh:
        for f, (R, t) in poses.items():
            fh.write(f"{f} " + " ".join(f"{v:.9g}" for v in list(R.ravel()) + list(t)) + "\n")
        fh.write("garbage line\n")  # ignored
    read = ev.read_poses(path)
    assert sorted(read) == list(range(8))
    assert np.allclose(read[5][0], poses[5][0], atol=1e-8) and np.allclose(read[5][1], poses[5][1], atol=1e-8)
    root = write_root(tmp_path, lines)
    rel = ev.gt_velocities(root, "0000", 2)
    ground = ev.gt_velocities(root, "0000", 2, read)
    assert min(np.hypot(o[3], o[4]) for objs in rel.values() for o in objs) > 8.0  # relative: moving
    for f, objs in ground.items():
        (cls, x, y, vx, vy), = objs
        assert abs(vx) < 1e-6 and abs(vy) < 1e-6, (f, vx, vy)  # over ground: still
    # a frame without a pose: no over-ground velocity where it is needed
    del read[4]
    part = ev.gt_velocities(root, "0000", 2, read)
    assert 4 not in part and 2 not in part and 6 not in part and 0 in part
    assert ev.read_poses(os.path.join(tmp_path, "none.txt")) == {}
