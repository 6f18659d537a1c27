#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Leave-one-sequence-out cross-validation of a tracker setting by HOTA (crossval.py's protocol, with
TrackEval's HOTA in place of AP), and the detection AP of the chosen settings against no tracker.

    crossval_hota.py --good-kitti build/host-release/tools/good-kitti --root ../shared/data/kitti_tracking
                     --family track-hota-ped --class pedestrian [--work /tmp/good-crossval] [--md OUT.md]

A family (FAMILIES below, or --candidates "name=ARGS|name=ARGS") is run once over every development
sequence (good-kitti, PointRCNN + RRC; results cached in --work, shared with crossval.py). Its first
candidate is the reference (today's default). For each fold (one sequence held out) the candidate with the
best mean per-sequence HOTA of --class on the other sequences that have that class's ground truth is
chosen (by default the HOTA of those sequences pooled as TrackEval pools them; --select per-seq: the mean
of their per-sequence HOTA, which weighs a sequence with 64 labelled pedestrians like one with 770), under
crossval.py's stability rule (another candidate competes only where it beats the reference
on every subset of the training sequences that leaves one more out). The held-out outputs, put together,
give the cross-validated figures: the pooled HOTA of both classes (TrackEval's combined sequences), the
per-sequence HOTA with the worst sequence against the reference, and the detection AP (kitti_eval.py,
every class, difficulty, 3D and BEV) against good-kitti --no-track: the tracker may not make the
detection output worse. Progress goes to stderr.
"""
import argparse
import os
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import crossval as cv  # noqa: E402
import kitti_eval as ke  # noqa: E402
import kitti_track_eval as kte  # noqa: E402

_P = "Pedestrian"
FAMILIES = {
    # the birth rule only withholds ids since issue 14 (a detection is never dropped), so min_hits is
    # a HOTA choice that leaves the detection output as it is; max_age keeps a missed pedestrian's id
    "track-hota-ped": [("default", [])] + [
        (n, [x for kv in a for x in ("--track-class", f"{_P}.{kv}")]) for n, a in (
            ("min-hits-2", ["min_hits=2"]),
            ("min-hits-3", ["min_hits=3"]),
            ("max-age-6", ["max_age=6"]),
            ("min-hits-2+max-age-6", ["min_hits=2", "max_age=6"]),
            ("min-hits-2+max-age-8", ["min_hits=2", "max_age=8"]),
            ("min-hits-3+max-age-6", ["min_hits=3", "max_age=6"]),
            ("min-hits-2+max-age-6+thr-0.6", ["min_hits=2", "max_age=6", "threshold=-0.6"]),
            ("min-hits-2+max-age-8+thr-0.6", ["min_hits=2", "max_age=8", "threshold=-0.6"]),
            ("min-hits-2+max-age-6+thr-0.8", ["min_hits=2", "max_age=6", "threshold=-0.8"]))],
    "track-hota-car": [("default", [])] + [
        (n, [x for kv in a for x in ("--track-class", f"Car.{kv}")]) for n, a in (
            ("min-hits-2", ["min_hits=2"]),
            ("max-age-3", ["max_age=3"]),
            ("max-age-4", ["max_age=4"]),
            ("max-age-5", ["max_age=5"]),
            ("max-age-6", ["max_age=6"]),
            ("max-age-8", ["max_age=8"]),
            ("max-age-10", ["max_age=10"]),
            ("max-age-15", ["max_age=15"]),
            ("max-age-20", ["max_age=20"]),
            ("min-hits-2+max-age-3", ["min_hits=2", "max_age=3"]))],
}
TRACK_CLASSES = ("car", "pedestrian")


def hota(res, name, seq, cls):
    try:
        m = res[name][seq][cls]
    except KeyError:
        return None
    return m["HOTA"] if m["n_gt"] > 0 else None


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--good-kitti", required=True)
    p.add_argument("--root", required=True)
    p.add_argument("--family", choices=sorted(FAMILIES))
    p.add_argument("--candidates", help="your own family: 'name=ARGS|name=ARGS' (the first is the reference)")
    p.add_argument("--class", dest="cls", choices=TRACK_CLASSES, default="pedestrian",
                   help="the class whose HOTA chooses (default pedestrian)")
    p.add_argument("--select", choices=("pooled", "per-seq"), default="pooled")
    p.add_argument("--no-stable", dest="stable", action="store_false")
    p.add_argument("--work", default="/tmp/good-crossval")
    p.add_argument("--md")
    a = p.parse_args(argv)
    if a.candidates:
        cands = cv.parse_candidates(a.candidates)
        fam = "candidates"
    elif a.family:
        cands, fam = FAMILIES[a.family], a.family
    else:
        p.error("give --family or --candidates")
    det = "pointrcnn"
    seqs = cv.seqs_of(a.root)
    dirs = {n: cv.run_candidate(a, det, n, x, seqs) for n, x in cands}
    dirs["no-track"] = cv.run_candidate(a, det, "no-track", ["--no-track"], seqs)
    t0 = time.time()
    res = kte.evaluate(a.root, {n: dirs[n] for n, _ in cands}, raw=True)
    print(f"[crossval_hota] TrackEval over {len(cands)} candidates in {time.time() - t0:.1f} s", file=sys.stderr,
          flush=True)
    for n, _ in cands:  # the pooling above is TrackEval's own: it must give its combined figure
        for c in TRACK_CLASSES:
            if abs((kte.pooled_hota(res[n], seqs, c) or 0.0) - res[n]["COMBINED_SEQ"][c]["HOTA"]) > 1e-6:
                sys.exit(f"crossval_hota: pooled {c} HOTA of {n} differs from TrackEval's combined figure")
    with_gt = [s for s in seqs if hota(res, cands[0][0], s, a.cls) is not None]

    def score(name, train):
        if a.select == "pooled":
            return kte.pooled_hota(res[name], [s for s in train if s in with_gt], a.cls) or 0.0
        vals = [hota(res, name, s, a.cls) for s in train if s in with_gt]
        vals = [v for v in vals if v is not None]
        return sum(vals) / len(vals) if vals else 0.0

    chosen = cv.choose([n for n, _ in cands], seqs, score, stable=a.stable)
    cv_dir = cv.assemble(os.path.join(a.work, det, f"cv-hota-{fam}-{a.cls}"), {s: dirs[chosen[s]] for s in seqs},
                         seqs)
    held = kte.evaluate(a.root, {"held-out": cv_dir})
    res["held-out"] = held["held-out"]
    ap_cv = ke.evaluate(a.root, cv_dir, seqs=seqs, classes=list(cv.CLASSES))  # pooled only
    ap_nt = ke.evaluate(a.root, dirs["no-track"], seqs=seqs, classes=list(cv.CLASSES))
    ref = cands[0][0]
    lines = [f"### {det} + rrc: family `{fam}` by {a.cls} HOTA, leave-one-sequence-out ({len(seqs)} folds)\n",
             f"Objective: {'pooled' if a.select == 'pooled' else 'mean per-sequence'} {a.cls} HOTA over a fold's training sequences with {a.cls} ground "
             f"truth ({', '.join(with_gt)}); stability rule {'on' if a.stable else 'off'}. Chosen per fold: " +
             ", ".join(f"{s}: `{chosen[s]}`" for s in seqs) + ".\n",
             "| setting | figure | Car HOTA | Pedestrian HOTA | worst sequence vs the reference "
             f"({a.cls}) | sequences below it |", "|---|---|---|---|---|---|"]
    for name in [n for n, _ in cands] + ["held-out"]:
        deltas = [(s, hota(res, name, s, a.cls) - hota(res, ref, s, a.cls)) for s in with_gt]
        worst = min(deltas, key=lambda t: t[1])
        below = sum(1 for _, d in deltas if d < -1e-9)
        lines.append(f"| {name} | {'held-out' if name == 'held-out' else 'in-sample'} | "
                     f"{res[name]['COMBINED_SEQ']['car']['HOTA']:.2f} | "
                     f"{res[name]['COMBINED_SEQ']['pedestrian']['HOTA']:.2f} | "
                     f"{'' if name == ref else f'{worst[0]}: {worst[1]:+.2f}'} | {'' if name == ref else below} |")
    lines.append("")
    lines.append(f"Per sequence, {a.cls} HOTA (the reference `{ref}` / held-out):\n")
    lines.append("| " + " | ".join(with_gt) + " |")
    lines.append("|" + "---|" * len(with_gt))
    lines.append("| " + " | ".join(f"{hota(res, ref, s, a.cls):.2f} / {hota(res, 'held-out', s, a.cls):.2f}"
                                   for s in with_gt) + " |")
    lines.append("")
    lines.append("Detection AP of the held-out output against `--no-track` (pooled, R40):\n")
    lines.append("| class | kind | easy | moderate | hard |")
    lines.append("|---|---|---|---|---|")
    n_below = 0
    for c in cv.CLASSES:
        for k in cv.KINDS:
            cells = []
            for df in cv.DIFFS:
                v, b = cv.ap(ap_cv, c, k, df), cv.ap(ap_nt, c, k, df)
                n_below += v is not None and b is not None and v < b - 1e-9
                cells.append(cv.fmt(v, b))
            lines.append(f"| {c} | {k} | " + " | ".join(cells) + " |")
    lines.append("")
    lines.append(f"Cells below `--no-track`: {n_below}.")
    cv.write_outputs("\n".join(lines), a.md, None, None)
    return 0


if __name__ == "__main__":
    sys.exit(main())
