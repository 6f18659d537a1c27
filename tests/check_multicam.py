#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Six cameras on the real nuScenes rig: tools/eval/nuscenes_scene.py writes the keyframe's cameras
and ground truth, good-multicam runs 100 noisy trials through good_fuser_step (it fails by itself if
an object or a 2D box is used twice); this check also wants at least 70 % of the 3D boxes matched to
the right 2D box and at most 30 of the 300 false 3D boxes matched (150 without the gate).

    check_multicam.py GOOD_MULTICAM DATA_DIR
Exit 77 (skipped) when DATA_DIR is absent, unless GOOD_NO_SKIP is set (.ci/run sets it): then it fails.
"""
import os
import re
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "tools", "common"))
import shared_data  # noqa: E402


def main():
    exe, data = sys.argv[1], sys.argv[2]
    info = os.path.join(data, "nuscenes", "mmdet3d_demo_sample", "info_mmdet3d_v1.1.json")
    rc = shared_data.missing(info)
    if rc is not None:
        return rc
    with tempfile.TemporaryDirectory() as tmp:
        scene = os.path.join(tmp, "scene.txt")
        subprocess.run([sys.executable, os.path.join(HERE, "..", "tools", "eval", "nuscenes_scene.py"), info, scene],
                       check=True)
        out = subprocess.run([exe, scene, "--trials", "100"], capture_output=True, text=True, check=True).stdout
    print(out)
    right = float(re.search(r"right 2D box ([0-9.]+) %", out).group(1))
    false3d = int(re.search(r"false 3D boxes matched: (\d+)", out).group(1))
    ok = right >= 70.0 and false3d <= 30
    print(f"{'ok' if ok else 'FAIL'}: right {right} % (>= 70), false 3D matched {false3d} (<= 30)")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
