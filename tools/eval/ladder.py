#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""The ablation ladder: good-kitti over every development sequence for each
rung (stage switches), evaluated with tools/eval/kitti_eval.py, as Markdown tables.

    ladder.py --good-kitti build/host-release/tools/good-kitti --root ../shared/data/kitti_tracking
              [--det3d pointrcnn,pointgnn] [--rungs baseline,kod,refine,...] [--out docs/ladder.md]
              [--work /tmp/good-ladder] [--per-seq]

Each rung is a list of good-kitti arguments (RUNGS below); the first rung of a
detector is the reference for the differences. Prints progress to stderr.
"""
import argparse
import json
import os
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))

# name -> (description, good-kitti arguments)
RUNGS = {
    "baseline": ("3D detections passed through (every stage off)", ["--baseline"]),
    "kod": ("+ keep-or-delete after the paper's mutual matching (no gate), refine off",
            ["--no-refine", "--score-fuse", "lidar", "--gate-iou", "0", "--no-add"]),
    "refine-paper": ("+ refine with the paper's weights against the flat ground plane (w_ground 2, no grid)",
                     ["--w-ground", "2", "--no-ground", "--refine-on-plane", "--score-fuse", "lidar", "--gate-iou",
                      "0", "--no-add"]),
    "refine": ("+ refine, ground term (w 2) against the ground grid where the frame has LiDAR (0001 frames "
               "0-30), none elsewhere", ["--score-fuse", "lidar", "--gate-iou", "0", "--no-add"]),
    "one-sided": ("as refine, one-sided matching",
                  ["--matching", "one-sided", "--score-fuse", "lidar", "--gate-iou", "0", "--no-add"]),
    "gate": ("+ physical gate: 2D IoU of the projected box >= 0.1 (before the normalisation)",
             ["--score-fuse", "lidar", "--no-add"]),
    "no-add": ("the defaults without the add stage", ["--no-add"]),
    "no-track": ("the defaults without the tracker (--no-track)", ["--no-track"]),
    "track-kalman-box": ("the defaults, the tracker emitting its Kalman-filtered boxes (--track-box filtered)",
                         ["--track-box", "filtered"]),
    "default": ("the defaults of good-kitti: PointRCNN: + score s3 + 0.75 (1 - s3) s2; Point-GNN: noisy-OR, "
                "delete below 0.3", []),
    "boost": ("score s3 + 0.75 (1 - s3) s2 (PointRCNN's default)", ["--score-fuse", "boost"]),
    "noisy-or": ("as default, noisy-OR score 1 - (1 - s3)(1 - s2)", ["--score-fuse", "noisy-or"]),
}
CLASSES = ["Car", "Pedestrian", "Cyclist"]
DIFFS = ["easy", "moderate", "hard"]


def seqs_of(root):
    out = []
    for line in open(os.path.join(root, "seqmaps", "dev.seqmap")):
        if line.strip():
            out.append(line.split()[0])
    return out


def run_rung(args, det, rung, seqs):
    d = os.path.join(args.work, f"{det}-{rung}")
    os.makedirs(d, exist_ok=True)
    t0 = time.time()
    stats = {}
    for s in seqs:
        cmd = [args.good_kitti, "--root", args.root, "--seq", s, "--det3d", det, "--det2d", "rrc",
               "--out", os.path.join(d, s + ".txt"), "--stats", os.path.join(d, s + ".stats")] + RUNGS[rung][1]
        subprocess.run(cmd, check=True)
        for line in open(os.path.join(d, s + ".stats")):
            k, v = line.split()[0], line.split()[-1]
            try:
                stats[k] = stats.get(k, 0) + float(v)
            except ValueError:
                pass
    t_fuse = time.time() - t0
    js = os.path.join(d, "eval.json")
    subprocess.run([sys.executable, os.path.join(HERE, "kitti_eval.py"), "--root", args.root, "--results", d,
                    "--json", js, "--per-seq"], check=True, stdout=subprocess.DEVNULL)
    print(f"[ladder] {det:9s} {rung:12s} fused {len(seqs)} sequences in {t_fuse:.1f} s, "
          f"evaluated in {time.time() - t0 - t_fuse:.1f} s", file=sys.stderr, flush=True)
    return json.load(open(js)), stats


def ap(res, cls, kind, diff):
    try:
        v = res["pooled"][cls][kind][diff]["ap"]
        return None if v is None else float(v)
    except (KeyError, TypeError):
        return None


def fmt(v, ref=None):
    if v is None:
        return "n/a"
    if ref is None:
        return f"{v:.2f}"
    return f"{v:.2f} ({v - ref:+.2f})"


def main():
    ap_ = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap_.add_argument("--good-kitti", required=True)
    ap_.add_argument("--root", required=True)
    ap_.add_argument("--det3d", default="pointrcnn,pointgnn")
    ap_.add_argument("--rungs", default=",".join(RUNGS))
    ap_.add_argument("--work", default="/tmp/good-ladder")
    ap_.add_argument("--out")
    ap_.add_argument("--per-seq", action="store_true")
    args = ap_.parse_args()
    seqs = seqs_of(args.root)
    lines = []
    for det in args.det3d.split(","):
        classes = CLASSES if det == "pointrcnn" else ["Car"]
        results = {}
        for rung in args.rungs.split(","):
            results[rung] = run_rung(args, det, rung, seqs)
        ref = results[args.rungs.split(",")[0]][0]
        lines.append(f"### {det} + rrc, {len(seqs)} development sequences pooled\n")
        lines.append("3D AP R40 (%), moderate, with the difference to the first row; then easy / hard, "
                     "BEV moderate, and the nuScenes-style centre-distance mAP over the classes present.\n")
        hdr = "| rung | " + " | ".join(f"{c} 3D mod" for c in classes) + " | " + \
              " | ".join(f"{c} 3D easy / hard" for c in classes) + " | " + \
              " | ".join(f"{c} BEV mod" for c in classes) + " | cd-mAP |"
        lines.append(hdr)
        lines.append("|" + "---|" * (1 + 3 * len(classes) + 1))
        for rung, (res, _) in results.items():
            row = [f"{rung}"]
            row += [fmt(ap(res, c, "3d", "moderate"), ap(ref, c, "3d", "moderate")) for c in classes]
            row += [f"{fmt(ap(res, c, '3d', 'easy'))} / {fmt(ap(res, c, '3d', 'hard'))}" for c in classes]
            row += [fmt(ap(res, c, "bev", "moderate"), ap(ref, c, "bev", "moderate")) for c in classes]
            row += [f"{res.get('center_distance_mAP', float('nan')):.2f}"]
            lines.append("| " + " | ".join(row) + " |")
        lines.append("")
        lines.append("BEV AP R40 (%), easy / hard:\n")
        lines.append("| rung | " + " | ".join(f"{c} BEV easy / hard" for c in classes) + " |")
        lines.append("|" + "---|" * (1 + len(classes)))
        for rung, (res, _) in results.items():
            row = [rung] + [f"{fmt(ap(res, c, 'bev', 'easy'))} / {fmt(ap(res, c, 'bev', 'hard'))}" for c in classes]
            lines.append("| " + " | ".join(row) + " |")
        lines.append("")
        lines.append("Rungs: " + "; ".join(f"`{r}`: {RUNGS[r][0]}" for r in results) + ".\n")
        # accounting of the inputs for each rung
        lines.append("| rung | 3D in | matched | refined | kept | deleted | 2D in | 2D matched | 2D unmatched |"
                     " mean step (us) |")
        lines.append("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|")
        for rung, (_, st) in results.items():
            fr = st.get("frames", 1)
            lines.append(f"| {rung} | {st.get('n_in_3d', 0):.0f} | {st.get('n_matched', 0):.0f} | "
                         f"{st.get('n_refined', 0):.0f} | {st.get('n_kept', 0):.0f} | {st.get('n_deleted', 0):.0f} | "
                         f"{st.get('n_in_2d', 0):.0f} | {st.get('n_matched_2d', 0):.0f} | "
                         f"{st.get('n_unmatched_2d', 0):.0f} | "
                         f"{st.get('step_us_mean', 0) / len(seqs):.0f} |")
        lines.append("")
        if args.per_seq:
            lines.append(f"Per sequence, 3D AP moderate ({', '.join(classes)}):\n")
            lines.append("| seq | " + " | ".join(results) + " |")
            lines.append("|" + "---|" * (1 + len(results)))
            for s in seqs:
                row = [s]
                for rung, (res, _) in results.items():
                    vals = []
                    for c in classes:
                        try:
                            v = res["per_seq"][s][c]["3d"]["moderate"]["ap"]
                            vals.append("n/a" if v is None else f"{float(v):.1f}")
                        except (KeyError, TypeError):
                            vals.append("n/a")
                    row.append(" / ".join(vals))
                lines.append("| " + " | ".join(row) + " |")
            lines.append("")
    text = "\n".join(lines)
    print(text)
    if args.out:
        open(args.out, "w").write(text + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
