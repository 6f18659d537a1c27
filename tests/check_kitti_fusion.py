#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Real-data regression check: good-kitti over every development sequence, baseline and
defaults, evaluated with tools/eval/kitti_eval.py; fails when the fusion falls below the baseline
(3D and BEV AP R40, every class and difficulty) or misses the PointRCNN targets (Car moderate
3D AP +1.0, Pedestrian +5.0), or when the per-sequence counters do not account for every input, or when the
fusion without the tracker changes a class no 2D detector covers (Cyclist: the same result lines as the
baseline's, every sequence).

    check_kitti_fusion.py GOOD_KITTI DATA_DIR
Exit 77 (skipped) when DATA_DIR is absent, unless GOOD_NO_SKIP is set (.ci/run sets it): then it fails.
"""
import json
import os
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "tools", "common"))
import shared_data  # noqa: E402


def main():
    exe, data = sys.argv[1], sys.argv[2]
    root = os.path.join(data, "kitti_tracking")
    rc = shared_data.missing(root)
    if rc is not None:
        return rc
    seqs = [ln.split()[0] for ln in open(os.path.join(root, "seqmaps", "dev.seqmap")) if ln.strip()]
    res, bad = {}, 0
    with tempfile.TemporaryDirectory() as tmp:
        for name, extra in (("baseline", ["--baseline"]), ("fused", []), ("fused-no-track", ["--no-track"])):
            d = os.path.join(tmp, name)
            os.makedirs(d)
            for s in seqs:
                st = os.path.join(d, s + ".stats")
                subprocess.run([exe, "--root", root, "--seq", s, "--det3d", "pointrcnn", "--det2d", "rrc",
                                "--out", os.path.join(d, s + ".txt"), "--stats", st] + extra, check=True)
                v = {ln.split()[0]: ln.split()[-1] for ln in open(st)}
                n = {k: int(x) for k, x in v.items() if x.isdigit()}
                lhs = n["n_in_3d"]
                rhs = sum(n[k] for k in ("drop_3d_invalid", "drop_3d_class", "drop_3d_capacity", "n_refined",
                                         "n_matched_unrefined", "n_refine_skipped", "n_kept", "n_deleted",
                                         "drop_3d_output"))
                lhs2 = n["n_in_2d"]
                rhs2 = sum(n[k] for k in ("drop_2d_invalid", "drop_2d_class", "drop_2d_capacity", "drop_2d_camera",
                                          "drop_2d_outside", "n_matched_2d", "n_unmatched_2d"))
                lhs3 = n["n_unmatched_2d"]
                rhs3 = sum(n[k] for k in ("n_added", "add_off", "add_ineligible", "add_explained", "add_horizon",
                                          "add_no_points", "add_duplicate", "add_capacity"))
                if lhs != rhs or lhs2 != rhs2 or lhs3 != rhs3:
                    print(f"FAIL {name} {s}: 3D {lhs} != {rhs} or 2D {lhs2} != {rhs2} or unmatched 2D {lhs3} != {rhs3}")
                    bad += 1
            if name == "fused-no-track":
                continue  # not evaluated: only its Cyclist lines are checked, below
            js = os.path.join(tmp, name + ".json")
            subprocess.run([sys.executable, os.path.join(HERE, "..", "tools", "eval", "kitti_eval.py"), "--root", root,
                            "--results", d, "--json", js], check=True, stdout=subprocess.DEVNULL)
            res[name] = json.load(open(js))["pooled"]
        # a class no 2D detector covers (Cyclist with RRC) leaves the fusion as it came: the same lines
        for s in seqs:
            cyc = [sorted(ln for ln in open(os.path.join(tmp, name, s + ".txt")) if ln.split()[2] == "Cyclist")
                   for name in ("baseline", "fused-no-track")]
            ok = cyc[0] == cyc[1]
            bad += 0 if ok else 1
            print(f"{'ok  ' if ok else 'FAIL'} {s} Cyclist, fused --no-track vs baseline: {len(cyc[1])} vs "
                  f"{len(cyc[0])} boxes, {'identical' if ok else 'different'}")
    for cls in ("Car", "Pedestrian", "Cyclist"):
        for kind in ("3d", "bev"):
            for diff in ("easy", "moderate", "hard"):
                b = res["baseline"][cls][kind][diff]["ap"]
                f = res["fused"][cls][kind][diff]["ap"]
                ok = f >= b - 1e-9
                bad += 0 if ok else 1
                print(f"{'ok  ' if ok else 'FAIL'} {cls:10s} {kind} {diff:8s} baseline {b:6.2f} fused {f:6.2f} "
                      f"({f - b:+.2f})")
    for cls, need in (("Car", 1.0), ("Pedestrian", 5.0)):
        gain = res["fused"][cls]["3d"]["moderate"]["ap"] - res["baseline"][cls]["3d"]["moderate"]["ap"]
        ok = gain >= need
        bad += 0 if ok else 1
        print(f"{'ok  ' if ok else 'FAIL'} target {cls} moderate 3D AP gain {gain:+.2f} (>= {need:+.1f})")
    print(f"{len(seqs)} sequences, {bad} failing checks")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
