#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""The ablation ladder: good-kitti over every development sequence for each
rung (stage switches), evaluated with tools/eval/kitti_eval.py, as Markdown tables.

    ladder.py --good-kitti build/host-release/tools/good-kitti --root ../shared/data/kitti_tracking
              [--det3d pointrcnn,pointgnn] [--rungs baseline,kod,refine,...] [--out docs/ladder.md]
              [--work /tmp/good-ladder] [--per-seq]

Each rung is a list of good-kitti arguments (RUNGS below); the first rung of a
detector is the reference for the differences. Prints progress to stderr.

    ladder.py --crossval --good-kitti ... --root ... [--det3d pointrcnn] [--rungs kod,refine,...]
              [--work /tmp/good-crossval] [--out OUT.md] [--json OUT.json]

Cross-validated ladder (cv_rungs() below): after the baseline, each rung adds one stage, in the pipeline's
order, to the rungs before it, and carries a family of candidate settings for that stage (a rung with one
candidate has nothing chosen from data). Every stage not yet added is off by an explicit flag (a rung
does not depend on good-kitti's defaults), and the flags with per-detector defaults are given. Leave one
sequence out (crossval.py): in each fold the rungs are chosen one after the other on the other 10
sequences, by crossval.py's per-sequence objective (Car + Pedestrian for pointrcnn, Car otherwise); rung k
of a fold extends that fold's choices of the rungs before it, so the held-out sequence chooses nothing.
Per rung: the in-sample figure of the setting most folds chose, the pooled figure of the held-out
outputs, the mean per-sequence Car gain over the baseline, the worst sequence, the sequences below the
baseline and the folds' choices; where the folds chose different settings the pooled figure is that of
a mixture (crossval.py's caveat) and is flagged. good-kitti's outputs are cached in --work (crossval.py's
cache: a setting shared by two rungs or folds runs once), the evaluations beside them.
"""
import argparse
import collections
import hashlib
import json
import os
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import crossval as cv  # noqa: E402
import kitti_eval as ke  # noqa: E402

# name -> (description, good-kitti arguments)
# The rungs spell out what a stage's per-detector defaults would otherwise decide (keep-or-delete, the refine
# gates), so that a rung means the same for both detectors and whatever the defaults are; the rungs before
# add and the tracker turn those off.
_PAPER = ["--kod", "--refine-paper", "--score-fuse", "lidar", "--gate-iou", "0", "--no-add", "--no-track"]
RUNGS = {
    "baseline": ("3D detections passed through (every stage off)", ["--baseline"]),
    "kod": ("+ keep-or-delete after the paper's mutual matching (no gate), refine off",
            ["--kod", "--no-refine", "--score-fuse", "lidar", "--gate-iou", "0", "--no-add", "--no-track"]),
    "refine-paper": ("+ refine with the paper's weights against the flat ground plane (w_ground 2, no grid)",
                     ["--w-ground", "2", "--no-ground", "--refine-on-plane"] + _PAPER),
    "refine": ("+ the paper's refine, ground term (w 2) against the ground grid where the frame has LiDAR (0001 "
               "frames 0-30), none elsewhere", list(_PAPER)),
    "refine-gated": ("+ the border gate of refine: not where the 2D box touches the image border (2 px)",
                     [x for x in _PAPER if x != "--refine-paper"] + ["--refine-border", "2"]),
    "one-sided": ("as refine, one-sided matching", ["--matching", "one-sided"] + _PAPER),
    "gate": ("+ physical gate: 2D IoU of the projected box >= 0.1 (before the normalisation)",
             ["--kod", "--refine-paper", "--score-fuse", "lidar", "--gate-iou", "0.1", "--no-add", "--no-track"]),
    "no-add": ("the defaults without the add stage", ["--no-add"]),
    "no-track": ("the defaults without the tracker (--no-track)", ["--no-track"]),
    "track-kalman-box": ("the defaults, the tracker emitting its Kalman-filtered boxes (--track-box filtered)",
                         ["--track-box", "filtered"]),
    "default": ("the defaults of good-kitti (chosen by leave-one-sequence-out folds, docs/EVALUATION.md)", []),
    "boost": ("score s3 + 0.75 (1 - s3) s2", ["--score-fuse", "boost", "--score-boost", "0.75"]),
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


# ---- the cross-validated ladder (--crossval) ----------------------------------------------------------
# every rung after the baseline; the matching's own flags, explicit
CV_COMMON = ["--matching", "mutual", "--match-norm", "class"]


def _kod(car, ped=None):
    name = f"car{car}" + ("" if ped is None else f"+ped{ped}")
    return name, ["--kod", "--kod-thr", f"Car={car}", "--kod-thr", f"Pedestrian={0.95 if ped is None else ped}"]


def cv_rungs(det):
    """[(rung, description, the stage's flags while it is off, family [(candidate, flags)])], in the pipeline's
    order. The baseline is not among them (it is `--baseline`, every stage off, the matching too)."""
    if det == "pointrcnn":
        kod = [("off", ["--no-kod"])] + [_kod(c, p) for c in (0.9, 0.95, 0.99) for p in (0.9, 0.95)]
    else:  # Car only (Point-GNN has no Pedestrian); its scores are normalised otherwise, lower thresholds too
        kod = [("off", ["--no-kod"])] + [_kod(c) for c in (0.3, 0.5, 0.9, 0.95, 0.99)]
    boost = [(f"boost{b}", ["--score-fuse", "boost", "--score-boost", str(b)]) for b in (0.75, 0.9, 0.95)]
    return [
        ("kod", "+ the mutual matching (normalised within each class) and keep-or-delete: an unmatched 3D box "
                "below its class's normalised score threshold is deleted (candidates: off, and the thresholds)",
         ["--no-kod"], kod),
        ("refine", "+ refine (w_ground 2 against the ground grid where the frame has LiDAR, no ground term "
                   "elsewhere); candidates: the paper's (every matched box), off the image border (2 px), and "
                   "also only where the 2D IoU of box and projection < 0.9",
         ["--no-refine"],
         [("paper", ["--w-ground", "2", "--refine-paper"]),
          ("border", ["--w-ground", "2", "--refine-border", "2", "--refine-iou2d-min", "0", "--refine-iou2d-max", "1"]),
          ("gated", ["--w-ground", "2", "--refine-border", "2", "--refine-iou2d-min", "0",
                     "--refine-iou2d-max", "0.9"])]),
        ("gate", "+ the physical gate: a pair is matched only where the 2D IoU of the projected box >= I "
                 "(before the normalisation); I = 0 is no gate",
         ["--gate-iou", "0"], [(f"gate-iou-{g}", ["--gate-iou", g]) for g in ("0", "0.1", "0.3")]),
        ("score", "+ the fused score of a matched box: LiDAR's alone, s3 + B (1 - s3) s2, noisy-OR",
         ["--score-fuse", "lidar"],
         [("lidar", ["--score-fuse", "lidar"])] + boost + [("noisy-or", ["--score-fuse", "noisy-or"])]),
        ("add", "+ add: a cuboid from the LiDAR points for a 2D box no 3D box explains (acts where the frame "
                "has a scan: 0001 frames 0-30)", ["--no-add"], [("on", ["--add-mode", "paper"])]),
        ("track", "+ the 3D tracker (emitting the associated detection's box); candidates: on, off",
         ["--no-track"], [("on", ["--track-box", "detection"]), ("off", ["--no-track"])]),
    ]


def cv_args(rungs, names):
    """good-kitti's flags for the first len(names) rungs of rungs with these candidates, the others off."""
    out = list(CV_COMMON)
    for i, (_, _, off, fam) in enumerate(rungs):
        out += dict(fam)[names[i]] if i < len(names) else off
    return out


def cv_select(rungs, seqs, score, stable=False):
    """The folds' choices, rung after rung: [{held-out seq: (candidate of rung 0, ..., of rung k)}] for k =
    0..len(rungs)-1. In the fold holding out s, rung k's candidates extend that fold's choices of the rungs
    before it and the best score(names, training sequences) wins (crossval.choose: the first on a tie)."""
    paths, steps = {s: () for s in seqs}, []
    for _, _, _, fam in rungs:
        groups = collections.defaultdict(list)
        for s in seqs:
            groups[paths[s]].append(s)
        for prefix, folds in groups.items():
            picks = cv.choose([prefix + (n,) for n, _ in fam], seqs, score, stable=stable)
            for s in folds:
                paths[s] = picks[s]
        steps.append(dict(paths))
    return steps


def modal(paths, seqs):
    """The choice most folds made (the first fold's on a tie)."""
    return collections.Counter(paths[s] for s in seqs).most_common(1)[0][0]


def choices_text(paths, seqs, k, n_cands):
    """What the folds chose at rung k: 'name: N folds' for the majority, the folds themselves otherwise."""
    if n_cands == 1:
        return f"`{paths[seqs[0]][k]}` (one candidate)"
    by = collections.defaultdict(list)
    for s in seqs:
        by[paths[s][k]].append(s)
    ranked = sorted(by.items(), key=lambda kv: -len(kv[1]))
    return "; ".join(f"`{n}`: {len(f)} folds" if i == 0 else f"`{n}`: {', '.join(f)}"
                     for i, (n, f) in enumerate(ranked))


def run_crossval(args, det, seqs):
    classes = CLASSES if det == "pointrcnn" else ["Car"]
    obj = ["Car", "Pedestrian"] if det == "pointrcnn" else ["Car"]
    rungs = cv_rungs(det)
    if args.rungs:
        want = args.rungs.split(",")
        bad = [r for r in want if r not in [r_[0] for r_ in rungs] + ["baseline"]]
        if bad:
            sys.exit(f"ladder.py --crossval: unknown rung(s) {', '.join(bad)} (known: "
                     f"{', '.join(r_[0] for r_ in rungs)})")
        # a rung left out stays off: its one candidate is its off flags, and it gets no row
        rungs = [r if r[0] in want else (r[0], r[1], r[2], [("off", r[2])]) for r in rungs]
    shown = [not args.rungs or r[0] in args.rungs.split(",") for r in rungs]
    t_start = time.time()
    cache = {}

    def evaluated(flags, name=None):
        """(results folder, kitti_eval per sequence) of good-kitti with these flags over every sequence."""
        key = tuple(flags)
        if key not in cache:
            name = name or "ladder-" + hashlib.sha1(" ".join(flags).encode()).hexdigest()[:12]
            d = cv.run_candidate(args, det, name, list(flags), seqs)
            stamp = {"args_mtime": os.path.getmtime(os.path.join(d, "args.json")), "classes": classes,
                     "seqs": seqs}
            js = os.path.join(d, "ladder-eval.json")
            res = None
            if os.path.exists(js):
                saved = json.load(open(js))
                res = saved["res"] if saved.get("stamp") == stamp else None
            if res is None:
                t0 = time.time()
                res = ke.evaluate(args.root, d, seqs=seqs, classes=classes, per_seq=True)
                json.dump({"stamp": stamp, "res": res}, open(js, "w"))
                print(f"[ladder] {det} {name} ({' '.join(flags)}): evaluated in {time.time() - t0:.1f} s",
                      file=sys.stderr, flush=True)
            cache[key] = (d, res)
        return cache[key]

    base = evaluated(["--baseline"], "baseline")[1]
    steps = cv_select(rungs, seqs, lambda names, train: cv.objective(evaluated(cv_args(rungs, names))[1], train, obj),
                      stable=args.stable)
    rows = []  # (rung, in-sample names, in-sample res, held-out res, paths)
    for k, (rung, _, _, fam) in enumerate(rungs):
        if not shown[k]:
            continue
        paths = steps[k]
        picks = {s: evaluated(cv_args(rungs, paths[s]))[0] for s in seqs}
        held = ke.evaluate(args.root, cv.assemble(os.path.join(args.work, det, f"ladder-cv-{k}-{rung}"), picks, seqs),
                           seqs=seqs, classes=classes, per_seq=True)
        m = modal(paths, seqs)
        rows.append((rung, m, evaluated(cv_args(rungs, m))[1], held, paths))
    t_total = time.time() - t_start
    print(f"[ladder] {det} cross-validated: {len(cache)} settings, {t_total:.1f} s", file=sys.stderr, flush=True)

    lines = [f"### {det} + rrc: cross-validated ladder, leave-one-sequence-out ({len(seqs)} folds)\n",
             f"Objective, per fold and rung: the mean per-sequence moderate 3D AP R40 of {' + '.join(obj)} on the "
             f"{len(seqs) - 1} training sequences (crossval.py). Each rung extends the fold's own choices of the rungs "
             "above it" + (", and a candidate other than the rung's first (the stage off, or the paper's version) "
                           "competes only where it beats that one on every leave-one-more-out subset of the training "
                           "sequences (the stability rule)" if args.stable else "") +
             ". `in-sample`: the setting most folds chose, on all sequences; `held-out`: each sequence "
             "fused with its own fold's choice, pooled. Differences against the baseline.\n"]
    hdr = ["rung", "figure"] + [f"{c} 3D mod" for c in classes] + [f"{c} BEV mod" for c in classes] + \
          ["cd-mAP", "mean per-seq Car gain", "worst seq (Car 3D mod)", "seqs below baseline (Car / any)",
           "folds' choice"]
    lines.append("| " + " | ".join(hdr) + " |")
    lines.append("|" + "---|" * len(hdr))

    def cells(name, figure, r, extra):
        first = name == "baseline"
        gains, worst, below_car, below_any = cv.seq_stats(base, r, seqs, classes)
        return "| " + " | ".join(
            [name, figure] + [cv.fmt(cv.ap(r, c), None if first else cv.ap(base, c)) for c in classes] +
            [cv.fmt(cv.ap(r, c, "bev"), None if first else cv.ap(base, c, "bev")) for c in classes] +
            [f"{r.get('center_distance_mAP', float('nan')):.2f}",
             "" if first or not gains else f"{sum(gains) / len(gains):+.2f}",
             "" if first or worst is None else f"{worst[0]}: {worst[1]:+.2f}",
             "" if first else f"{below_car} / {below_any}", extra]) + " |"

    lines.append(cells("baseline", "", base, ""))
    out_json = {"det3d": det, "sequences": seqs, "objective": obj, "rungs": []}
    for rung, m, ins, held, paths in rows:
        k = [r[0] for r in rungs].index(rung)
        n_paths = len(set(paths.values()))
        lines.append(cells(f"+{rung}", "in-sample", ins, "`" + "+".join(n for n, sh in zip(m, shown) if sh) + "`"))
        lines.append(cells(f"**+{rung}**", "held-out" + (f", **mixture** of {n_paths}" if n_paths > 1 else ""),
                           held, choices_text(paths, seqs, k, len(rungs[k][3]))))
        gains, worst, below_car, below_any = cv.seq_stats(base, held, seqs, classes)
        out_json["rungs"].append({
            "rung": rung, "in_sample_choice": list(m), "in_sample_flags": cv_args(rungs, m),
            "chosen": {s: list(paths[s]) for s in seqs}, "mixture": n_paths > 1,
            "held_out": {"ap": {c: {kd: {df: cv.ap(held, c, kd, df) for df in cv.DIFFS} for kd in cv.KINDS}
                                for c in classes},
                         "cd_mAP": held.get("center_distance_mAP"),
                         "mean_seq_gain_car": (sum(gains) / len(gains)) if gains else None,
                         "worst_car_seq": worst, "below_car": below_car, "below_any": below_any}})
    lines.append("")
    if any(len(set(p.values())) > 1 for *_, p in rows):
        lines.append("A **mixture**: the folds chose different settings, so the held-out pooled cells are those of "
                     "no single setting (pooled AP is not additive over sequences; crossval.py's caveat). The "
                     "per-sequence columns are not affected.\n")
    lines.append("Per fold: the held-out sequence's choice at each rung and its Car 3D moderate AP against the "
                 "baseline.\n")
    lines.append("| held-out seq | baseline Car 3D mod | " + " | ".join(f"+{r[0]}" for r in rows) + " |")
    lines.append("|" + "---|" * (2 + len(rows)))
    for s in seqs:
        b = cv.ap(base, "Car", seq=s)
        row = [s, cv.fmt(b)]
        for rung, _, _, held, paths in rows:
            k = [r[0] for r in rungs].index(rung)
            v = cv.ap(held, "Car", seq=s)
            row.append(f"`{paths[s][k]}` " + ("n/a" if v is None or b is None else f"{v - b:+.2f}"))
        lines.append("| " + " | ".join(row) + " |")
    lines.append("")
    lines.append("Rungs (good-kitti flags; every rung after the baseline also passes "
                 f"`{' '.join(CV_COMMON)}`, and each stage not yet added its off flags):\n")
    for (rung, desc, off, fam), show in zip(rungs, shown):
        if not show:
            lines.append(f"- `{rung}`: left out (off: `{' '.join(off)}`).")
            continue
        lines.append(f"- `{rung}` {desc}. Off: `{' '.join(off)}`. Candidates: " +
                     ", ".join(f"`{n}` = `{' '.join(f)}`" for n, f in fam) + ".")
    lines.append("")
    lines.append(f"{len(cache)} settings fused and evaluated ({t_total:.0f} s with the cache in the work folder).\n")
    return lines, out_json


def main():
    ap_ = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap_.add_argument("--good-kitti", required=True)
    ap_.add_argument("--root", required=True)
    ap_.add_argument("--det3d", default="pointrcnn,pointgnn")
    ap_.add_argument("--rungs", help=f"default: {','.join(RUNGS)}; with --crossval: a subset of the "
                     "cross-validated rungs (those left out stay off)")
    ap_.add_argument("--work", help="default: /tmp/good-ladder; with --crossval /tmp/good-crossval")
    ap_.add_argument("--out")
    ap_.add_argument("--per-seq", action="store_true")
    ap_.add_argument("--crossval", action="store_true", help="the cross-validated ladder (see above)")
    ap_.add_argument("--json", help="with --crossval: write the numbers to this file")
    ap_.add_argument("--no-stable", dest="stable", action="store_false",
                     help="with --crossval: choose by the objective alone (default: crossval.py's stability rule, "
                          "each rung's first candidate the reference: the stage off, or the paper's version)")
    args = ap_.parse_args()
    seqs = seqs_of(args.root)
    lines = []
    if args.crossval:
        args.work = args.work or "/tmp/good-crossval"
        out_json = {}
        for det in args.det3d.split(","):
            det_lines, out_json[det] = run_crossval(args, det, seqs)
            lines += det_lines
        cv.write_outputs("\n".join(lines), args.out, args.json, out_json)
        return 0
    args.rungs = args.rungs or ",".join(RUNGS)
    args.work = args.work or "/tmp/good-ladder"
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
