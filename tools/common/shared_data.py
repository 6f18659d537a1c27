# SPDX-License-Identifier: MIT
"""The rule for tests on ../shared/data: run where it is, skip with a clear message (exit 77) in a
user's clone without it, and fail where GOOD_NO_SKIP is set (.ci/run sets it: CI always has the data)."""
import os


def missing(path):
    """None when path exists; else the exit code to return (77 skipped, 1 under GOOD_NO_SKIP), after a message."""
    if os.path.exists(path):
        return None
    if os.environ.get("GOOD_NO_SKIP"):
        print(f"FAIL: {path} is missing, and GOOD_NO_SKIP is set (CI must have ../shared/data beside the clone)")
        return 1
    print(f"SKIPPED: {path} not found (the real-data tests need ../shared/data beside the clone)")
    return 77


def scan_path(training, seq, frame):
    """(path, kind) of one frame's scan under a KITTI training folder: velodyne/ (the full scan) first, else
    velodyne_reduced/ (the points inside the left image); seq None for the object layout. (None, None)
    when neither exists."""
    for kind in ("velodyne", "velodyne_reduced"):
        parts = [training, kind] + ([seq] if seq is not None else []) + [f"{int(frame):06d}.bin"]
        p = os.path.join(*parts)
        if os.path.exists(p):
            return p, kind
    return None, None
