#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Geometry benchmark: ns per BEV IoU pair for this kernel, Boost.Geometry and
Shapely, on the same pairs, in the same run, as ratios.

    bench_iou.py GOOD_BENCH_IOU [--pairs N] [--shapely-loop-pairs M] [--repeats R]

good-bench-iou (C++) times this kernel and Boost.Geometry; this script times
Shapely two ways: one pair at a time from Python (two Polygon objects and an
intersection per pair, the way a per-pair caller uses it) and vectorised over
all pairs (GEOS on arrays). Accuracy of each against Shapely is printed too.
Not a test: figures only, for docs/PERFORMANCE.md.
"""
import argparse
import json
import os
import platform
import subprocess
import sys
import tempfile
import time

import numpy as np
import shapely
from shapely.geometry import Polygon

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "common"))
import iou_pairs  # noqa: E402


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("bench_exe")
    ap.add_argument("--pairs", type=int, default=1_000_000)
    ap.add_argument("--shapely-loop-pairs", type=int, default=100_000,
                    help="pairs for the one-at-a-time Shapely loop (slow)")
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--seed", type=int, default=1)
    args = ap.parse_args()

    p14 = iou_pairs.make_pairs(args.pairs, seed=args.seed)
    p10 = np.ascontiguousarray(iou_pairs.bev_columns(p14))
    with tempfile.TemporaryDirectory() as tmp:
        pairs = os.path.join(tmp, "pairs.f64")
        p10.tofile(pairs)
        print(f"[bench] {args.pairs} pairs, C++ kernels ({args.repeats} repeats, best)...", flush=True)
        out = subprocess.run([args.bench_exe, pairs, tmp, str(args.repeats)], capture_output=True,
                             text=True, check=True).stdout
        res = json.loads(out)
        got = {m: np.fromfile(os.path.join(tmp, m + ".f64")) for m in ("good_float", "good_double", "boost")
               if os.path.exists(os.path.join(tmp, m + ".f64"))}

    print("[bench] Shapely vectorised...", flush=True)
    best = 1e300
    for _ in range(args.repeats):
        t0 = time.perf_counter()
        ref = iou_pairs.shapely_iou(p14)
        best = min(best, time.perf_counter() - t0)
    res["shapely_vectorised_ns"] = best / args.pairs * 1e9

    m = min(args.shapely_loop_pairs, args.pairs)
    print(f"[bench] Shapely one pair at a time ({m} pairs)...", flush=True)
    fa = iou_pairs.footprints(p14[:m, 0], p14[:m, 1], p14[:m, 3], p14[:m, 4], p14[:m, 6])
    fb = iou_pairs.footprints(p14[:m, 7], p14[:m, 8], p14[:m, 10], p14[:m, 11], p14[:m, 13])
    t0 = time.perf_counter()
    loop = np.empty(m)
    for i in range(m):
        a, b = Polygon(fa[i]), Polygon(fb[i])
        inter = a.intersection(b).area
        loop[i] = inter / (a.area + b.area - inter)
    res["shapely_loop_ns"] = (time.perf_counter() - t0) / m * 1e9

    base = res["good_float_ns"]
    print()
    print(f"BEV IoU, {args.pairs} pairs (car and pedestrian sizes, random yaw, "
          f"{np.mean(ref > 0) * 100:.1f}% overlapping), {platform.machine()}, "
          f"shapely {shapely.__version__} (GEOS {shapely.geos_version_string})"
          + (f", Boost {res['boost_version'] // 100000}.{res['boost_version'] // 100 % 1000}"
             if "boost_version" in res else ""))
    print(f"| method | ns per pair | x slower than good float | max abs error vs Shapely |")
    print(f"|---|---:|---:|---:|")
    rows = [("good (float)", "good_float_ns", "good_float"), ("good (double)", "good_double_ns", "good_double"),
            ("Boost.Geometry, polygons built per pair", "boost_ns", "boost"),
            ("Boost.Geometry, prebuilt polygons", "boost_prebuilt_ns", "boost"),
            ("Shapely, vectorised over all pairs", "shapely_vectorised_ns", None),
            ("Shapely, one pair at a time", "shapely_loop_ns", "loop")]
    for name, key, acc in rows:
        if key not in res:
            print(f"| {name} | n/a | | |")
            continue
        if acc == "loop":
            err = np.abs(loop - ref[:m]).max()
        elif acc:
            err = np.abs(got[acc] - ref).max()
        else:
            err = 0.0
        print(f"| {name} | {res[key]:.1f} | {res[key] / base:.1f} | {err:.2e} |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
