#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Calibration robustness: the fusion's AP against a drifted LiDAR-camera extrinsic.

    calib_robustness.py --good-kitti build/host-release/tools/good-kitti --root ../shared/data/kitti_tracking
                        [--rot-deg 0.5,1,2] [--trans-m 0.05,0.1] [--rot-axes roll,pitch,yaw] [--trans-axes x,y,z]
                        [--signs +|+-] [--seqs A,B] [--jobs 2] [--work /tmp/good-calib] [--png FILE] [--md FILE]
                        [--json FILE] [--margin M] [--fused-args=ARGS] [--overlay OTHER.json]

For each perturbation (one axis at a time) good-kitti runs with its defaults (tracker on) and
`--calib-rot-deg AXIS=DEG` or `--calib-trans-m AXIS=M`: only the fuser's T_cam_lidar drifts
(T_cam_lidar * D, D about / along the LiDAR axes: roll x forward, pitch y left, yaw z up); the
detections are converted and the results written with the true calibration. The baseline
(`--baseline`, every stage off) runs once unperturbed, and once at the largest rotation to check that
its output does not depend on the calibration (byte-identical files). Every run is evaluated with
kitti_eval.evaluate (AP R40, moderate, 3D and BEV, Car and Pedestrian) over the sequences. Prints a
Markdown table and the worst fused-minus-baseline difference; with --margin M, exits 1 if any fused
figure is more than M points below the baseline. --fused-args=ARGS (with the '=': ARGS starts with
a dash) adds good-kitti arguments to every fused run, e.g. --fused-args=--no-refine; --overlay draws
the fused lines of another run's --json file dotted in the PNG. docs/EVALUATION.md has the figures.
"""
import argparse
import concurrent.futures as cf
import filecmp
import json
import os
import shlex
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import kitti_eval  # noqa: E402

METRICS = [("Car", "3d"), ("Car", "bev"), ("Pedestrian", "3d"), ("Pedestrian", "bev")]


def seqs_of(root):
    return [line.split()[0] for line in open(os.path.join(root, "seqmaps", "dev.seqmap")) if line.strip()]


def run_all(args, runs, seqs):
    """runs: list of (name, extra args). Runs good-kitti for every (run, seq), at most args.jobs at once."""
    jobs = []
    for name, extra in runs:
        d = os.path.join(args.work, name)
        os.makedirs(d, exist_ok=True)
        for s in seqs:
            cmd = [args.good_kitti, "--root", args.root, "--seq", s, "--det3d", "pointrcnn", "--det2d", "rrc",
                   "--out", os.path.join(d, s + ".txt"), "--stats", os.path.join(d, s + ".stats")] + extra
            jobs.append(cmd)
    with cf.ThreadPoolExecutor(max_workers=args.jobs) as ex:
        for r in ex.map(lambda c: subprocess.run(c, capture_output=True, text=True), jobs):
            if r.returncode != 0:
                sys.exit(f"calib_robustness: {' '.join(r.args)} failed ({r.returncode}): {r.stderr}")


def evaluate(args, name, seqs):
    res = kitti_eval.evaluate(args.root, os.path.join(args.work, name), seqs, classes=["Car", "Pedestrian"],
                              warn=lambda m: print(m, file=sys.stderr))
    return {f"{c} {m}": res["pooled"][c][m]["moderate"]["ap"] for c, m in METRICS}


def _f(x):
    return "n/a" if x is None else f"{x:.2f}"


def fmt_pert(kind, axis, val):
    return f"{axis} {val:+g} deg" if kind == "rot" else f"{axis} {val * 100:+g} cm"


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--good-kitti", required=True)
    ap.add_argument("--root", required=True, help="kitti_tracking folder")
    ap.add_argument("--rot-deg", default="0.5,1,2")
    ap.add_argument("--trans-m", default="0.05,0.1")
    ap.add_argument("--rot-axes", default="roll,pitch,yaw")
    ap.add_argument("--trans-axes", default="x,y,z")
    ap.add_argument("--signs", choices=("+", "+-"), default="+",
                    help="+: the positive perturbations only; +-: both signs")
    ap.add_argument("--seqs", help="comma separated (default: seqmaps/dev.seqmap)")
    ap.add_argument("--jobs", type=int, default=2, help="good-kitti processes at once (default 2)")
    ap.add_argument("--work", default="/tmp/good-calib")
    ap.add_argument("--png", help="write the plot here")
    ap.add_argument("--md", help="also write the Markdown table here")
    ap.add_argument("--json", help="write every figure here")
    ap.add_argument("--fused-args", default="",
                    help="extra good-kitti arguments of every fused run (e.g. \"--no-refine\"); default none")
    ap.add_argument("--overlay", help="--json file of another sweep (e.g. --fused-args=--no-refine), drawn dashed")
    ap.add_argument("--margin", type=float, help="exit 1 if a fused AP is more than this below the baseline")
    a = ap.parse_args(argv)
    a.jobs = max(1, a.jobs)
    seqs = [s.strip() for s in a.seqs.split(",")] if a.seqs else seqs_of(a.root)
    signs = [1.0] if a.signs == "+" else [1.0, -1.0]
    perts = [("rot", ax, sg * float(v)) for ax in a.rot_axes.split(",") for v in a.rot_deg.split(",") for sg in signs]
    perts += [("trans", ax, sg * float(v)) for ax in a.trans_axes.split(",") for v in a.trans_m.split(",")
              for sg in signs]

    def run_name(p):
        return f"fused-{p[0]}-{p[1]}-{p[2]:+g}"

    fused_extra = shlex.split(a.fused_args)

    def run_args(p):
        return ["--calib-rot-deg" if p[0] == "rot" else "--calib-trans-m", f"{p[1]}={p[2]:g}"]

    worst_rot = max((p for p in perts if p[0] == "rot"), key=lambda p: abs(p[2]), default=None)
    runs = [("baseline", ["--baseline"]), ("fused", fused_extra)]
    if worst_rot is not None:
        runs.append(("baseline-drift", ["--baseline"] + run_args(worst_rot)))
    runs += [(run_name(p), fused_extra + run_args(p)) for p in perts]
    t0 = time.time()
    run_all(a, runs, seqs)
    t_run = time.time() - t0
    baseline_invariant = None
    if worst_rot is not None:
        baseline_invariant = all(filecmp.cmp(os.path.join(a.work, "baseline", s + ".txt"),
                                             os.path.join(a.work, "baseline-drift", s + ".txt"), shallow=False)
                                 for s in seqs)
    t1 = time.time()
    names = ["baseline", "fused"] + [run_name(p) for p in perts]
    with cf.ProcessPoolExecutor(max_workers=a.jobs) as ex:
        ap_of = dict(zip(names, ex.map(evaluate, [a] * len(names), names, [seqs] * len(names))))
    t_eval = time.time() - t1
    base = ap_of["baseline"]
    keys = [f"{c} {m}" for c, m in METRICS]
    label = {k: k.replace("3d", "3D").replace("bev", "BEV") + " mod" for k in keys}

    fused_desc = "good-kitti defaults (tracker on)" + (f" plus `{a.fused_args}`" if a.fused_args else "")
    lines = [f"AP R40 (%), moderate, {len(seqs)} sequences pooled (PointRCNN + RRC); fused = {fused_desc} "
             "with the fuser's T_cam_lidar drifted; baseline = --baseline (unperturbed: its output "
             "does not use the calibration). In brackets: fused - baseline.", "",
             "| perturbation | " + " | ".join(label[k] for k in keys) + " |",
             "|---|" + "---:|" * len(keys)]
    lines.append("| baseline | " + " | ".join(_f(base[k]) for k in keys) + " |")
    rows = [("none", "fused")] + [(fmt_pert(*p), run_name(p)) for p in perts]
    worst = (None, None, float("inf"))
    for title, n in rows:
        r = ap_of[n]
        cells = []
        for k in keys:
            if r[k] is None or base[k] is None:
                cells.append(_f(r[k]))
                continue
            d = r[k] - base[k]
            cells.append(f"{r[k]:.2f} ({d:+.2f})")
            if d < worst[2]:
                worst = (title, k, d)
        lines.append(f"| fused, {title} | " + " | ".join(cells) + " |")
    lines.append("")
    by_mag = {}
    for p in perts:
        r = ap_of[run_name(p)]
        for k in keys:
            if r[k] is not None and base[k] is not None:
                m = (p[0], abs(p[2]))
                d = r[k] - base[k]
                if m not in by_mag or d < by_mag[m][0]:
                    by_mag[m] = (d, label[k], fmt_pert(*p))
    lines.append("Worst fused - baseline by drift size (any axis, sign, class, 3D or BEV): " + "; ".join(
        f"{v:g} {'deg' if kind == 'rot' else 'm'}: {d:+.2f} ({lab}, {where})"
        for (kind, v), (d, lab, where) in sorted(by_mag.items())) + ".")
    lines.append(f"Worst fused - baseline: {worst[2]:+.2f} points ({label[worst[1]]}, {worst[0]}). "
                 f"Baseline output identical under the largest rotation drift: "
                 f"{'n/a' if baseline_invariant is None else ('yes' if baseline_invariant else 'NO')}.")
    lines.append(f"Time: {len(runs)} runs x {len(seqs)} sequences in {t_run:.0f} s ({a.jobs} processes), "
                 f"evaluation {t_eval:.0f} s.")
    md = "\n".join(lines)
    print(md)
    if a.md:
        with open(a.md, "w") as f:
            f.write(md + "\n")
    if a.json:
        with open(a.json, "w") as f:
            json.dump({"seqs": seqs, "fused_args": a.fused_args, "ap": ap_of, "perturbations": perts, "baseline_invariant": baseline_invariant,
                       "worst": worst, "seconds_run": t_run, "seconds_eval": t_eval}, f, indent=1)
    if a.png:
        overlay = json.load(open(a.overlay)) if a.overlay else None
        plot(a.png, perts, ap_of, base, keys, label, run_name, overlay)
    rc = 0
    if a.margin is not None and worst[2] < -a.margin:
        print(f"calib_robustness: fused falls {-worst[2]:.2f} points below the baseline (margin {a.margin})",
              file=sys.stderr)
        rc = 1
    if baseline_invariant is False:
        print("calib_robustness: the baseline's output changed with the calibration", file=sys.stderr)
        rc = 1
    return rc


def plot(path, perts, ap_of, base, keys, label, run_name, overlay=None):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, axs = plt.subplots(len(keys), 2, figsize=(11, 3.0 * len(keys)), sharex="col")
    for col, kind in enumerate(("rot", "trans")):
        axes = sorted({p[1] for p in perts if p[0] == kind}, key=lambda x: "roll pitch yaw x y z".split().index(x)
                      if x in "roll pitch yaw x y z".split() else 9)
        scale = 1.0 if kind == "rot" else 100.0
        for row, k in enumerate(keys):
            ax = axs[row][col]
            for axis in axes:
                pts = sorted([(p[2], ap_of[run_name(p)][k]) for p in perts if p[0] == kind and p[1] == axis]
                             + [(0.0, ap_of["fused"][k])])
                pts = [(x, y) for x, y in pts if y is not None]
                line, = ax.plot([x * scale for x, _ in pts], [y for _, y in pts], marker="o", label=f"fused, {axis}")
                if overlay is not None:
                    o = overlay["ap"]
                    opts = sorted([(p[2], o[run_name(p)][k]) for p in perts if p[0] == kind and p[1] == axis
                                   and run_name(p) in o] + [(0.0, o["fused"][k])])
                    opts = [(x, y) for x, y in opts if y is not None]
                    ax.plot([x * scale for x, _ in opts], [y for _, y in opts], marker="x", linestyle=":",
                            color=line.get_color(), label=f"fused {overlay.get('fused_args', '')}, {axis}")
            if base[k] is not None:
                ax.axhline(base[k], color="grey", linestyle="--", label="baseline (LiDAR only)")
            ax.set_ylabel(f"{label[k]} AP (%)")
            ax.grid(alpha=0.3)
            if row == 0:
                ax.set_title("rotation drift" if kind == "rot" else "translation drift")
                ax.legend(fontsize=8)
            if row == len(keys) - 1:
                ax.set_xlabel("rotation (deg)" if kind == "rot" else "translation (cm)")
    fig.suptitle("Fused vs baseline AP under LiDAR-camera extrinsic drift (KITTI dev, PointRCNN + RRC)")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    print(f"wrote {path}", file=sys.stderr)


if __name__ == "__main__":
    sys.exit(main())
