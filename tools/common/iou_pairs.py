# SPDX-License-Identifier: MIT
"""Random box pairs and the Shapely (GEOS) reference IoU for them.

Shared by tools/verify/check_iou_shapely.py (verification) and tools/bench/bench_iou.py
(benchmark), so both see the same distribution: car and pedestrian sizes,
random yaw, centres within +-300 m, the second box within a few metres of the
first so that about half of the pairs overlap.
"""
import numpy as np
import shapely

CAR = dict(l=(3.0, 5.5), w=(1.4, 2.2), h=(1.3, 2.0))
PED = dict(l=(0.3, 1.2), w=(0.3, 1.0), h=(1.4, 2.0))


def make_pairs(n, seed=1, spread=3.6):
    """n x 14 array: cx cy cz l w h yaw for box a, then for box b."""
    rng = np.random.default_rng(seed)
    out = np.empty((n, 14))
    centre = rng.uniform(-300, 300, size=(n, 2))
    for j in range(2):
        ped = rng.uniform(size=n) < 0.3
        c = out[:, 7 * j:7 * j + 7]
        c[:, 0:2] = centre + (0 if j == 0 else rng.uniform(-spread, spread, size=(n, 2)))
        c[:, 2] = rng.uniform(-0.6, 0.6, size=n)
        for k, key in enumerate("lwh"):
            c[:, 3 + k] = np.where(ped, rng.uniform(*PED[key], size=n), rng.uniform(*CAR[key], size=n))
        c[:, 6] = rng.uniform(-np.pi, np.pi, size=n) + np.where(rng.uniform(size=n) < 0.1, 2 * np.pi, 0.0)
    return out


def bev_columns(p14):
    """n x 10 (cx cy l w yaw, twice) from the n x 14 form."""
    idx = [0, 1, 3, 4, 6, 7, 8, 10, 11, 13]
    return p14[:, idx]


def footprints(cx, cy, l, w, yaw):
    """n x 5 x 2 closed rings, counter-clockwise (same corner order as the kernel)."""
    c, s = np.cos(yaw), np.sin(yaw)
    sx = np.array([1, -1, -1, 1, 1.0])
    sy = np.array([1, 1, -1, -1, 1.0])
    lx = sx[None, :] * (0.5 * l)[:, None]
    ly = sy[None, :] * (0.5 * w)[:, None]
    x = cx[:, None] + c[:, None] * lx - s[:, None] * ly
    y = cy[:, None] + s[:, None] * lx + c[:, None] * ly
    return np.stack([x, y], axis=-1)


def shapely_iou(p14, three_d=False):
    """Reference IoU with Shapely's polygon intersection (vectorised GEOS)."""
    a = shapely.polygons(footprints(p14[:, 0], p14[:, 1], p14[:, 3], p14[:, 4], p14[:, 6]))
    b = shapely.polygons(footprints(p14[:, 7], p14[:, 8], p14[:, 10], p14[:, 11], p14[:, 13]))
    inter = shapely.area(shapely.intersection(a, b))
    area_a = p14[:, 3] * p14[:, 4]
    area_b = p14[:, 10] * p14[:, 11]
    if not three_d:
        return inter / (area_a + area_b - inter)
    lo = np.maximum(p14[:, 2] - p14[:, 5] / 2, p14[:, 9] - p14[:, 12] / 2)
    hi = np.minimum(p14[:, 2] + p14[:, 5] / 2, p14[:, 9] + p14[:, 12] / 2)
    dz = np.clip(hi - lo, 0, None)
    vi = inter * dz
    return vi / (area_a * p14[:, 5] + area_b * p14[:, 12] - vi)


def to_lines(rows):
    return "".join(" ".join(repr(float(v)) for v in r) + "\n" for r in rows)
