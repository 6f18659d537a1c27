#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Leave-one-sequence-out cross-validation of a default chosen from data: what a setting gives on a
sequence it was not chosen on.

    crossval.py --good-kitti build/host-release/tools/good-kitti --root ../shared/data/kitti_tracking
                --det3d pointrcnn --family score-fuse [--family refine ...] [--objective car,ped]
                [--work /tmp/good-crossval] [--md OUT.md] [--json OUT.json]

A family is a list of candidate settings (good-kitti arguments, FAMILIES below; or --candidates
"name=ARGS|name=ARGS"). Each candidate runs once over every development sequence (results cached in
--work). Then, for each fold (one sequence held out; 11 folds on the 11 development sequences), the
candidate with the best objective on the *other* sequences is chosen, and its output on the held-out
sequence is kept. The held-out outputs of all folds, put together, are evaluated pooled: the
cross-validated figure, which estimates the unseen case. Beside it: every candidate in-sample (the figure
you would report if you tuned on the data you score on), the baseline, the worst held-out sequence and the
number of sequences below the baseline.

Objective (on the training sequences of a fold), summed over the objective classes, by --select:
  per-seq (default): the mean over those sequences of the per-sequence moderate 3D AP R40 (a sequence
          without that class does not count for it): every sequence weighs the same, however long, so a
          default cannot win on one long sequence;
  pooled: the moderate 3D AP R40 of the training sequences pooled, the figure the headline reports
          (one more evaluation per candidate and fold).
Stability (default; --no-stable turns it off): a family's first candidate is its reference (the paper's
version, or the settings before the change), and another candidate competes in a fold only where it beats the
reference on every subset of the fold's training sequences that leaves one more sequence out. Measured why:
by the per-sequence mean alone, PointRCNN's folds chose maxeval 20 over 50 on the strength of one sequence
(0007 Pedestrian 16.74 -> 19.85, while 0017 lost 1.55 and the pooled Pedestrian AP 1.2): a gain one sequence
carries is what "never tune to a single sequence" forbids.
Progress goes to stderr.

Caveat, measured: where the folds choose different candidates, the pooled figure of the put-together
held-out outputs is the AP of a *mixture* (each sequence scored by another rule), and pooled AP is not
additive over sequences: score rules with other scales reorder the pooled ranking. Seen with --select
pooled on the score rule: PointRCNN Pedestrian 38.52 from a mix of two rules that give 42.18 and 41.89
alone, Point-GNN Car 84.16 from two that give 80.26 and 79.01. So the
tables flag a mixture, and give the measure that a mixture cannot distort: the mean over the held-out
sequences of the per-sequence gain over the baseline (each sequence's output is from one setting), with
the worst sequence and the count below the baseline.
"""
import argparse
import json
import os
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import kitti_eval as ke  # noqa: E402

# family -> [(candidate name, good-kitti arguments)]; the defaults of good-kitti are the empty list
FAMILIES = {
    "score-fuse": [("default", []), ("lidar", ["--score-fuse", "lidar"]), ("boost", ["--score-fuse", "boost"]),
                   ("noisy-or", ["--score-fuse", "noisy-or"]), ("mean", ["--score-fuse", "mean"])],
    "refine": [("default", []), ("no-refine", ["--no-refine"])],
    "track": [("default", []), ("no-track", ["--no-track"])],
    "kod": [("default", []), ("no-kod", ["--no-kod"])],
    "matching": [("default", []), ("one-sided", ["--matching", "one-sided"])],
    "match-norm": [("default", []), ("paper", ["--match-norm", "paper"]),
                   ("paper-gate-iou-0", ["--match-norm", "paper", "--gate-iou", "0"])],
    "maxeval": [("default", []), ("maxeval-20", ["--maxeval", "20"]), ("maxeval-100", ["--maxeval", "100"])],
    "gate": [("default", []), ("gate-iou-0", ["--gate-iou", "0"]), ("gate-iou-0.3", ["--gate-iou", "0.3"])],
}


def _grid(*axes):
    """The product of axes, each a list of (name, args): one candidate per combination."""
    out = [("", [])]
    for axis in axes:
        out = [((n + "+" + m).strip("+"), a + b) for n, a in out for m, b in axis]
    return [(n or "default", a) for n, a in out]


# The joint families spell every flag out, so that they mean the same whatever good-kitti's defaults are; each
# family's first candidate is the reference that the stability rule compares with (the defaults before issue 13).
# the refine gates (docs/stages/refine.md): none (the paper), off the image border, and also only where the
# 2D box disagrees with the detection's projection (IoU < 0.9)
_GATES = [("paper", ["--refine-paper"]), ("border", ["--refine-paper", "--refine-border", "2"]),
          ("gated", ["--refine-paper", "--refine-border", "2", "--refine-iou2d-max", "0.9"])]
# the other stages as they were before issue 13 (the first joint pass holds them there)
_HELD = ["--gate-iou", "0.1", "--maxeval", "50", "--match-norm", "class"]
FAMILIES["refine-gates"] = _GATES + [("agree0.85", ["--refine-paper", "--refine-iou2d-max", "0.85"]),
                                     ("agree0.9", ["--refine-paper", "--refine-iou2d-max", "0.9"]),
                                     ("min0.5", ["--refine-paper", "--refine-border", "2", "--refine-iou2d-max", "0.9",
                                                 "--refine-iou2d-min", "0.5"]),
                                     ("ratio-tol0.1", ["--refine-paper", "--ratio-tol", "0.1"]),
                                     ("no-refine", ["--no-refine"])]
FAMILIES["joint-pointrcnn"] = [(n, a + _HELD) for n, a in _grid(
    _GATES, [("kod0.99", ["--kod", "--kod-thr", "Car=0.99", "--kod-thr", "Pedestrian=0.95"]),
             ("kodcar0.95", ["--kod", "--kod-thr", "Car=0.95", "--kod-thr", "Pedestrian=0.95"]),
             ("nokod", ["--no-kod"])],
    [("b0.75", ["--score-fuse", "boost", "--score-boost", "0.75"]),
     ("b0.9", ["--score-fuse", "boost", "--score-boost", "0.9"])])]
FAMILIES["joint-pointgnn"] = [(n, a + _HELD + ["--bound-xy", "1", "--bound-yaw", "0.3", "--bound-size", "0.25"])
                              for n, a in _grid(
    _GATES, [("kod0.3", ["--kod", "--kod-thr", "Car=0.3"]), ("nokod", ["--no-kod"])],
    [("nor", ["--score-fuse", "noisy-or"]), ("b0.75", ["--score-fuse", "boost", "--score-boost", "0.75"]),
     ("b0.9", ["--score-fuse", "boost", "--score-boost", "0.9"]),
     ("b0.95", ["--score-fuse", "boost", "--score-boost", "0.95"])])]
# refine's stopping rule (BOBYQA's final trust radius = xtol_rel x the initial one), for
# --cheapest-within: the default 1e-3 (NLopt's usual value) first, the reference, then coarser ones
FAMILIES["refine-xtol"] = [("xtol-0.001", ["--xtol-rel", "0.001"])] + \
    [(f"xtol-{x}", ["--xtol-rel", x]) for x in ("0.01", "0.03", "0.1", "0.2", "0.3")]
# refine's variables (var_mask bits x 1, y 2, z 4, l 8, w 16, h 32, yaw 64): all 7 (the paper's) first, the
# reference; fewer variables make BOBYQA's own work per evaluation smaller (its model has 2n+1 points)
FAMILIES["refine-vars"] = [("all-7", ["--vars", "127"]), ("no-h", ["--vars", "95"]), ("no-size", ["--vars", "71"]),
                           ("no-yaw", ["--vars", "63"]), ("xy-l-w-yaw", ["--vars", "91"]),
                           ("xy-yaw", ["--vars", "67"])]
FAMILIES["w-ratio"] = [("default", []), ("w-ratio-0", ["--w-ratio", "0"]), ("w-ratio-0.6", ["--w-ratio", "0.6"]),
                       ("w-ratio-2.4", ["--w-ratio", "2.4"]), ("ratio-tol-0.1", ["--ratio-tol", "0.1"])]
FAMILIES["bounds"] = [("default", []),
                      ("tight", ["--bound-xy", "0.5", "--bound-yaw", "0.15", "--bound-size", "0.1"]),
                      ("size-0.1", ["--bound-size", "0.1"]), ("xy-0.5", ["--bound-xy", "0.5"]),
                      ("wide", ["--bound-xy", "2", "--bound-yaw", "0.6", "--bound-size", "0.4"])]
# the second joint pass, over the first pass's choices (good-kitti's defaults for the refine gates, keep-or-delete
# and the score): the match gate, refine's trust region, the shape prior's weight, the evaluations per box
FAMILIES["joint-refine"] = _grid([("g0.1", ["--gate-iou", "0.1"]), ("g0.3", ["--gate-iou", "0.3"])],
                                 [("bounds", ["--bound-xy", "1", "--bound-yaw", "0.3", "--bound-size", "0.25"]),
                                  ("tight", ["--bound-xy", "0.5", "--bound-yaw", "0.15", "--bound-size", "0.1"])],
                                 [("wr1.2", ["--w-ratio", "1.2"]), ("wr0.6", ["--w-ratio", "0.6"])],
                                 [("me50", ["--maxeval", "50"]), ("me20", ["--maxeval", "20"])])
# everything the two joint passes chose, in one family (one level of folds: no choice sees its held-out sequence)
_TRUST = [("bounds", ["--bound-xy", "1", "--bound-yaw", "0.3", "--bound-size", "0.25"]),
          ("tight", ["--bound-xy", "0.5", "--bound-yaw", "0.15", "--bound-size", "0.1"])]
_MGATE = [("g0.1", ["--gate-iou", "0.1"]), ("g0.3", ["--gate-iou", "0.3"])]
_KEEP = ["--maxeval", "50", "--match-norm", "class", "--w-ratio", "1.2"]
FAMILIES["joint-all-pointrcnn"] = [(n, a + _KEEP) for n, a in _grid(
    _GATES, [("kod0.99", ["--kod", "--kod-thr", "Car=0.99", "--kod-thr", "Pedestrian=0.95"]),
             ("kodcar0.95", ["--kod", "--kod-thr", "Car=0.95", "--kod-thr", "Pedestrian=0.95"]),
             ("nokod", ["--no-kod"])],
    [("b0.75", ["--score-fuse", "boost", "--score-boost", "0.75"]),
     ("b0.9", ["--score-fuse", "boost", "--score-boost", "0.9"])], _MGATE, _TRUST)]
FAMILIES["joint-all-pointgnn"] = [(n, a + _KEEP) for n, a in _grid(
    _GATES, [("kod0.3", ["--kod", "--kod-thr", "Car=0.3"]), ("nokod", ["--no-kod"])],
    [("nor", ["--score-fuse", "noisy-or"]), ("b0.75", ["--score-fuse", "boost", "--score-boost", "0.75"]),
     ("b0.9", ["--score-fuse", "boost", "--score-boost", "0.9"]),
     ("b0.95", ["--score-fuse", "boost", "--score-boost", "0.95"])], _MGATE, _TRUST)]
# the tracker's rules for the detection output, against no tracker as the reference (use --objective car,ped,cyc)
FAMILIES["track-rules"] = [("no-track", ["--no-track"]), ("default", []),
                           ("cyc-tentative1", ["--track-class", "Cyclist.tentative=1"]),
                           ("cyc-age2", ["--track-class", "Cyclist.max_age=2"]),
                           ("car-age4", ["--track-class", "Car.max_age=4"])]
OBJECTIVE_CLASS = {"car": "Car", "ped": "Pedestrian", "cyc": "Cyclist"}
CLASSES = ("Car", "Pedestrian", "Cyclist")
KINDS = ("3d", "bev")
DIFFS = ("easy", "moderate", "hard")



def _tc(cls, *kv):
    """--track-class arguments of one class"""
    out = []
    for x in kv:
        out += ["--track-class", f"{cls}.{x}"]
    return out


# The tracker's temporal rungs (issue 14), one family per class: the tracker handles each class on its own
# (association, life cycle and output per class), so a class's rung moves only that class's AP and the three
# choices combine. Reference: no tracker (the detection output the tracker may not make worse). Run each with
# its own --objective (car, ped, cyc).
for _cls, _key in (("Car", "car"), ("Pedestrian", "ped"), ("Cyclist", "cyc")):
    _t1 = _tc(_cls, "tentative=1")  # the detection's own score while tentative (Car, Pedestrian: already)
    FAMILIES[f"track-temporal-{_key}"] = [
        ("no-track", ["--no-track"]),
        ("default", []),
        ("tentative-1", _t1),
        ("raise-0.5", _t1 + _tc(_cls, "rescore=0.5")),
        ("raise-1", _t1 + _tc(_cls, "rescore=1")),
        ("raise-1-h3", _t1 + _tc(_cls, "rescore=1", "rescore_hits=3")),
        ("mix-0.3", _t1 + _tc(_cls, "rescore=0.3", "rescore_mode=0")),
        ("noisy-or-1-h3", _t1 + _tc(_cls, "rescore=1", "rescore_mode=2", "rescore_hits=3")),
        ("noisy-or-0.5-h3", _t1 + _tc(_cls, "rescore=0.5", "rescore_mode=2", "rescore_hits=3")),
        ("coast-1", _t1 + _tc(_cls, "coast=1")),
        ("coast-1-d0.8", _t1 + _tc(_cls, "coast=1") + ["--track-coast-decay", "0.8"]),
        ("size-lwh", _t1 + _tc(_cls, "size_avg=1")),
        ("size-lw", _t1 + _tc(_cls, "size_avg=2")),
        ("raise-1+coast-1", _t1 + _tc(_cls, "rescore=1", "coast=1")),
        ("raise-1+size-lw", _t1 + _tc(_cls, "rescore=1", "size_avg=2")),
    ]
# the re-scoring rungs alone (Pedestrian's default is one of them: the folds of track-temporal-ped chose it
# with the mean size, which loses 3D hard on kitti_track_eval.py --check's sequences)
FAMILIES["track-rescore-ped"] = [("no-track", ["--no-track"]), ("tentative-1", _tc("Pedestrian", "rescore=0")),
                                 ("raise-0.5", _tc("Pedestrian", "rescore=0.5")),
                                 ("raise-1", _tc("Pedestrian", "rescore=1")),
                                 ("raise-1-h3", _tc("Pedestrian", "rescore=1", "rescore_hits=3")),
                                 ("peak-0.5", _tc("Pedestrian", "rescore=0.5", "rescore_mode=3")),
                                 ("peak-1", _tc("Pedestrian", "rescore=1", "rescore_mode=3")),
                                 ("peak-1-h3", _tc("Pedestrian", "rescore=1", "rescore_mode=3", "rescore_hits=3"))]
# the peak raise (a track's highest score lifts its weaker frames) for Car and Cyclist, on today's defaults
FAMILIES["track-peak-car"] = [("no-track", ["--no-track"]), ("default", []),
                              ("peak-0.5", _tc("Car", "rescore=0.5", "rescore_mode=3")),
                              ("peak-1", _tc("Car", "rescore=1", "rescore_mode=3")),
                              ("peak-1-h3", _tc("Car", "rescore=1", "rescore_mode=3", "rescore_hits=3"))]
FAMILIES["track-peak-cyc"] = [("no-track", ["--no-track"]), ("default", []),
                              ("peak-0.5", _tc("Cyclist", "rescore=0.5", "rescore_mode=3")),
                              ("peak-1", _tc("Cyclist", "rescore=1", "rescore_mode=3")),
                              ("peak-1-h3", _tc("Cyclist", "rescore=1", "rescore_mode=3", "rescore_hits=3"))]
# the Cyclist's tentative score scale (0.5) kept under the rungs too
FAMILIES["track-temporal-cyc"] += [
    ("default+raise-1", _tc("Cyclist", "rescore=1")),
    ("default+noisy-or-1-h3", _tc("Cyclist", "rescore=1", "rescore_mode=2", "rescore_hits=3")),
    ("default+coast-1", _tc("Cyclist", "coast=1")),
    ("default+size-lw", _tc("Cyclist", "size_avg=2")),
]


def seqs_of(root):
    return [ln.split()[0] for ln in open(os.path.join(root, "seqmaps", "dev.seqmap")) if ln.strip()]


def run_candidate(a, det, name, extra, seqs, objects=False):
    """good-kitti over every sequence (skipped where the results exist for the same arguments); with objects,
    also its --objects file SEQ.obj (provenance per result line)."""
    d = os.path.join(a.work, det, name)
    os.makedirs(d, exist_ok=True)
    stamp = os.path.join(d, "args.json")
    want = {"args": extra, "exe_mtime": os.path.getmtime(a.good_kitti)}
    if objects:
        want["objects"] = True
    if os.path.exists(stamp) and json.load(open(stamp)) == want and \
            all(os.path.exists(os.path.join(d, s + ".txt")) for s in seqs):
        return d
    t0 = time.time()
    for s in seqs:
        obj = ["--objects", os.path.join(d, s + ".obj")] if objects else []
        subprocess.run([a.good_kitti, "--root", a.root, "--seq", s, "--det3d", det, "--det2d", "rrc", "--quiet",
                        "--out", os.path.join(d, s + ".txt"), "--stats", os.path.join(d, s + ".stats")] + obj + extra,
                       check=True)
    json.dump(want, open(stamp, "w"))
    print(f"[crossval] {det} {name}: fused {len(seqs)} sequences in {time.time() - t0:.1f} s", file=sys.stderr,
          flush=True)
    return d


def read_stats(path):
    """good-kitti's --stats file: {key: value} of its "key value" lines, a number as a float, a word
    (frames_from seqmap) as it is."""
    out = {}
    for line in open(path):
        p = line.split()
        if len(p) == 2:
            try:
                out[p[0]] = float(p[1])
            except ValueError:
                out[p[0]] = p[1]
    return out


def stat_sum(folder, seqs, key):
    """The sum over seqs of good-kitti's --stats value KEY (refine_evals: the BOBYQA evaluations)."""
    return sum(read_stats(os.path.join(folder, s + ".stats")).get(key, 0.0) for s in seqs)


def choose_cheapest(cands, seqs, score, cost, tol):
    """Leave-one-sequence-out for a speed setting: for each held-out sequence, the candidate of cands with
    the lowest cost(candidate, training sequences) among those whose score(candidate, training sequences) is
    at least cands[0]'s (the reference) minus tol; the reference itself always qualifies."""
    out = {}
    for s in seqs:
        train = [t for t in seqs if t != s]
        ok = [c for c in cands if c == cands[0] or score(c, train) >= score(cands[0], train) - tol]
        out[s] = min(ok, key=lambda c: (cost(c, train), cands.index(c)))
    return out


def write_outputs(text, md_path, json_path, numbers):
    """Print the Markdown; also write it to md_path and the numbers to json_path where given."""
    print(text)
    if md_path:
        open(md_path, "w").write(text + "\n")
    if json_path:
        json.dump(numbers, open(json_path, "w"), indent=1)


def ap(res, cls, kind="3d", diff="moderate", seq=None):
    try:
        node = res["per_seq"][seq] if seq is not None else res["pooled"]
        v = node[cls][kind][diff]["ap"]
        return None if v is None else float(v)
    except (KeyError, TypeError):
        return None


def objective(res, seqs, classes):
    total = 0.0
    for c in classes:
        vals = [ap(res, c, seq=s) for s in seqs]
        vals = [v for v in vals if v is not None]
        if vals:
            total += sum(vals) / len(vals)
    return total


def parse_candidates(text):
    """--candidates 'name=ARGS|name=ARGS' -> [(name, [args...])] (ARGS: good-kitti arguments)."""
    return [(name.strip(), args.split()) for name, _, args in (item.partition("=") for item in text.split("|"))]


def stable_over(c, ref, train, score):
    """True when c scores above ref on every subset of train that leaves one more sequence out: a gain that
    one sequence carries disappears when that sequence is dropped."""
    return all(score(c, [u for u in train if u != t]) > score(ref, [u for u in train if u != t]) for t in train)


def choose(cands, seqs, score, stable=False):
    """Leave-one-sequence-out: for each held-out sequence, the candidate of cands with the highest
    score(candidate, training sequences) (the first on a tie). With stable, cands[0] is the reference and
    another candidate competes only where stable_over(candidate, cands[0], training sequences) holds."""
    out = {}
    for s in seqs:
        train = [t for t in seqs if t != s]
        pool = cands if not stable else [cands[0]] + [c for c in cands[1:]
                                                      if stable_over(c, cands[0], train, score)]
        out[s] = max(pool, key=lambda c: score(c, train))
    return out


def seq_stats(base, r, seqs, classes):
    """Per sequence against the baseline: the Car 3D moderate gains, the worst (seq, gain), the number of
    sequences below the baseline on Car 3D moderate, and on any class, difficulty, 3D or BEV."""
    worst, below_car, below_any, gains = None, 0, 0, []
    for s in seqs:
        bc, rc = ap(base, "Car", seq=s), ap(r, "Car", seq=s)
        if bc is not None and rc is not None:
            dlt = rc - bc
            gains.append(dlt)
            if worst is None or dlt < worst[1]:
                worst = (s, dlt)
            below_car += dlt < -1e-9
        any_below = False
        for c in classes:
            for k in KINDS:
                for df in DIFFS:
                    b_, r_ = ap(base, c, k, df, s), ap(r, c, k, df, s)
                    if b_ is not None and r_ is not None and r_ < b_ - 1e-9:
                        any_below = True
        below_any += any_below
    return gains, worst, below_car, below_any


def assemble(folder, picks, seqs):
    """A results folder whose SEQ.txt is the picked candidate's output for SEQ (links)."""
    os.makedirs(folder, exist_ok=True)
    for s in seqs:
        dst = os.path.join(folder, s + ".txt")
        if os.path.lexists(dst):
            os.remove(dst)
        os.symlink(os.path.join(picks[s], s + ".txt"), dst)
    return folder


def fmt(v, ref=None):
    if v is None:
        return "n/a"
    return f"{v:.2f}" if ref is None else f"{v:.2f} ({v - ref:+.2f})"


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--good-kitti", required=True)
    p.add_argument("--root", required=True)
    p.add_argument("--det3d", default="pointrcnn")
    p.add_argument("--family", action="append", help=f"one of {', '.join(FAMILIES)} (repeatable)")
    p.add_argument("--candidates", help="your own family: 'name=ARGS|name=ARGS' (ARGS: good-kitti arguments)")
    p.add_argument("--objective", default=None,
                   help="classes of the objective, comma separated from car, ped, cyc (default: car,ped for "
                        "pointrcnn, car otherwise)")
    p.add_argument("--select", choices=("per-seq", "pooled"), default="per-seq",
                   help="the objective a fold's candidate is chosen by (see above)")
    p.add_argument("--no-stable", dest="stable", action="store_false",
                   help="choose by the objective alone; by default a candidate other than the family's first (its "
                        "reference) competes only where it beats the reference on every leave-one-more-out subset "
                        "of the fold's training sequences (the gain may not rest on one sequence)")
    p.add_argument("--cheapest-within", type=float, metavar="TOL",
                   help="a speed setting: per fold the candidate with the fewest --cost on the training "
                        "sequences among those whose objective is at least the reference's (the family's first) "
                        "minus TOL (AP points, summed over the objective classes); no stability rule")
    p.add_argument("--cost", default="refine_evals", help="the --stats key --cheapest-within minimises")
    p.add_argument("--work", default="/tmp/good-crossval")
    p.add_argument("--md", help="also write the Markdown to this file")
    p.add_argument("--json", help="write the numbers to this file")
    a = p.parse_args(argv)
    det = a.det3d
    seqs = seqs_of(a.root)
    obj_classes = [OBJECTIVE_CLASS[c] for c in (a.objective or ("car,ped" if det == "pointrcnn" else "car")).split(",")]
    report_classes = list(CLASSES) if det == "pointrcnn" else ["Car"]
    fams = []
    for f in a.family or []:
        if f not in FAMILIES:
            p.error(f"unknown family '{f}' (known: {', '.join(FAMILIES)})")
        fams.append((f, FAMILIES[f]))
    if a.candidates:
        fams.append(("candidates", parse_candidates(a.candidates)))
    if not fams:
        p.error("give at least one --family or --candidates")

    cache = {}

    def evaluated(name, extra):
        if name not in cache:
            d = run_candidate(a, det, name, extra, seqs)
            t0 = time.time()
            cache[name] = (d, ke.evaluate(a.root, d, seqs=seqs, classes=report_classes, per_seq=True))
            print(f"[crossval] {det} {name}: evaluated in {time.time() - t0:.1f} s", file=sys.stderr, flush=True)
        return cache[name]

    base_dir, base = evaluated("baseline", ["--baseline"])
    lines, out_json = [], {"det3d": det, "folds": len(seqs), "sequences": seqs, "objective": obj_classes,
                           "select": a.select,
                           "families": {}}
    for fam, cands in fams:
        res = {n: evaluated(n, x) for n, x in cands}
        picks, chosen = {}, {}
        def score(name, train):
            if a.select == "per-seq":
                return objective(res[name][1], train, obj_classes)
            r = ke.evaluate(a.root, res[name][0], seqs=train, classes=obj_classes)
            return sum(ap(r, c) or 0.0 for c in obj_classes)

        names = [n for n, _ in cands]
        if a.cheapest_within is not None:
            picked = choose_cheapest(names, seqs, score, lambda n, tr: stat_sum(res[n][0], tr, a.cost),
                                     a.cheapest_within)
        else:
            picked = choose(names, seqs, score, stable=a.stable)
        for s, best in picked.items():  # s held out
            chosen[s] = best
            picks[s] = res[best][0]
        cv_dir = assemble(os.path.join(a.work, det, f"cv-{fam}-{a.select}"), picks, seqs)
        cv = ke.evaluate(a.root, cv_dir, seqs=seqs, classes=report_classes, per_seq=True)
        rows = [("baseline", base, "")] + [(n, res[n][1], "in-sample") for n, _ in cands] + \
               [("**cross-validated**", cv, "held-out")]
        lines.append(f"### {det} + rrc: family `{fam}`, leave-one-sequence-out ({len(seqs)} folds)\n")
        how = "mean per-sequence" if a.select == "per-seq" else "pooled"
        if a.cheapest_within is not None:
            how = (f"the fewest `{a.cost}` among the candidates within {a.cheapest_within} of the reference "
                   f"`{names[0]}` on the {how}")
        lines.append(f"Objective: {how} moderate 3D AP of {' + '.join(obj_classes)} on the {len(seqs) - 1} training "
                     f"sequences of each fold. Chosen per fold: " +
                     ", ".join(f"{s}: `{chosen[s]}`" for s in seqs) + ".\n")
        if a.cheapest_within is not None:
            lines.append(f"`{a.cost}` over the {len(seqs)} sequences: " +
                         ", ".join(f"`{n}` {stat_sum(res[n][0], seqs, a.cost):.0f}" for n in names) + ".\n")
        n_kinds = len(set(chosen.values()))
        if n_kinds > 1:
            lines.append(f"The folds chose {n_kinds} different settings: the cross-validated pooled cells are "
                         "those of a mixture (see crossval.py's caveat); the mean per-sequence gain is not.\n")
        hdr = ["setting", "figure"] + [f"{c} 3D mod" for c in report_classes] + \
              [f"{c} BEV mod" for c in report_classes] + ["cd-mAP", "mean per-seq gain (Car 3D mod)",
                                                           "worst seq (Car 3D mod vs baseline)",
                                                           "seqs below baseline (Car / all classes)"]
        lines.append("| " + " | ".join(hdr) + " |")
        lines.append("|" + "---|" * len(hdr))
        fam_json = {"chosen": chosen, "rows": {}}
        for name, r, kind in rows:
            gains, worst, below_car, below_any = seq_stats(base, r, seqs, report_classes)
            cells = [name, kind] + [fmt(ap(r, c), ap(base, c) if name != "baseline" else None)
                                    for c in report_classes] + \
                    [fmt(ap(r, c, "bev"), ap(base, c, "bev") if name != "baseline" else None)
                     for c in report_classes] + \
                    [f"{r.get('center_distance_mAP', float('nan')):.2f}",
                     "" if name == "baseline" or not gains else f"{sum(gains) / len(gains):+.2f}",
                     "" if name == "baseline" or worst is None else f"{worst[0]}: {worst[1]:+.2f}",
                     "" if name == "baseline" else f"{below_car} / {below_any}"]
            lines.append("| " + " | ".join(cells) + " |")
            fam_json["rows"][name] = {"figure": kind, "cd_mAP": r.get("center_distance_mAP"),
                                      "mean_seq_gain_car": (sum(gains) / len(gains)) if gains else None,
                                      "ap": {c: {k: {df: ap(r, c, k, df) for df in DIFFS} for k in KINDS}
                                             for c in report_classes},
                                      "worst_car_seq": worst, "below_car": below_car, "below_any": below_any}
        lines.append("")
        lines.append("Every difficulty, 3D and BEV, cross-validated vs baseline (pooled):\n")
        lines.append("| class | kind | easy | moderate | hard |")
        lines.append("|---|---|---|---|---|")
        for c in report_classes:
            for k in KINDS:
                lines.append(f"| {c} | {k} | " + " | ".join(fmt(ap(cv, c, k, df), ap(base, c, k, df))
                                                           for df in DIFFS) + " |")
        lines.append("")
        out_json["families"][fam] = fam_json
    write_outputs("\n".join(lines), a.md, a.json, out_json)
    return 0


if __name__ == "__main__":
    sys.exit(main())
