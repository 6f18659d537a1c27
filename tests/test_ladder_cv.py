# SPDX-License-Identifier: MIT
"""Tests of the fold selection of tools/eval/ladder.py --crossval and tools/eval/crossval.py, on synthetic
per-sequence numbers (no good-kitti, no data):  .venv/bin/python -m pytest -q tests/test_ladder_cv.py"""
import os
import random
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "tools", "eval"))
import crossval as cv  # noqa: E402
import ladder  # noqa: E402

SEQS = ["a", "b", "c"]
RUNGS = [("r1", "", ["-r1-off"], [("x", ["-x"]), ("y", ["-y"])]),
         ("r2", "", ["-r2-off"], [("p", ["-p"]), ("q", ["-q"])])]
# per-sequence objective of each setting (the candidates of every rung so far)
VAL = {("x",): {"a": 1, "b": 1, "c": 0}, ("y",): {"a": 0, "b": 0, "c": 5},
       ("y", "p"): {"a": 1, "b": 2, "c": 0}, ("y", "q"): {"a": 3, "b": 0, "c": 0},
       ("x", "p"): {"a": 0, "b": 0, "c": 9}, ("x", "q"): {"a": 1, "b": 1, "c": 0}}


def mean_score(val):
    return lambda names, train: sum(val[names][s] for s in train) / len(train)


def test_choose_leaves_the_held_out_sequence_out():
    # a: train b, c -> y (2.5 against 0.5); b: y; c: train a, b -> x (1 against 0)
    got = cv.choose([("x",), ("y",)], SEQS, mean_score(VAL))
    assert got == {"a": ("y",), "b": ("y",), "c": ("x",)}


def test_choose_tie_takes_the_first():
    assert cv.choose(["u", "v"], SEQS, lambda n, t: 0.0) == {s: "u" for s in SEQS}


def test_stable_rejects_a_gain_one_sequence_carries():
    # five sequences; "big" beats the reference "ref" by a lot on one sequence only, "even" by a little on every one
    seqs = ["s1", "s2", "s3", "s4", "s5"]
    val = {"ref": {s: 10.0 for s in seqs}, "big": dict({s: 9.9 for s in seqs}, s1=20.0),
           "even": {s: 10.2 for s in seqs}}
    score = mean_score(val)
    # by the mean alone "big" wins every fold that trains on s1
    plain = cv.choose(["ref", "big", "even"], seqs, score)
    assert all(plain[s] == "big" for s in seqs if s != "s1") and plain["s1"] == "even"
    # with the stability rule "big" cannot compete (drop s1 and it loses), "even" wins everywhere
    assert cv.choose(["ref", "big", "even"], seqs, score, stable=True) == {s: "even" for s in seqs}
    # and with only "big" against the reference, the reference stays
    assert cv.choose(["ref", "big"], seqs, score, stable=True) == {s: "ref" for s in seqs}
    assert cv.stable_over("even", "ref", seqs, score) and not cv.stable_over("big", "ref", seqs, score)


def test_select_extends_each_folds_own_choice():
    steps = ladder.cv_select(RUNGS, SEQS, mean_score(VAL))
    assert steps[0] == {"a": ("y",), "b": ("y",), "c": ("x",)}
    # a (prefix y, train b, c): p 1.0, q 0.0 -> p;  b (prefix y, train a, c): p 0.5, q 1.5 -> q;
    # c (prefix x, train a, b): p 0, q 1 -> q, although (x, p) is best on c itself
    assert steps[1] == {"a": ("y", "p"), "b": ("y", "q"), "c": ("x", "q")}
    assert ladder.modal(steps[1], SEQS) == ("y", "p")  # a tie of ones: the first fold's
    assert ladder.modal(steps[0], SEQS) == ("y",)


def test_select_never_looks_at_the_held_out_sequence():
    rng = random.Random(13)
    seqs = [f"{i:04d}" for i in range(6)]
    rungs = [("r1", "", [], [(n, []) for n in "xyz"]), ("r2", "", [], [(n, []) for n in "pq"]),
             ("r3", "", [], [("on", [])])]
    keys = [(a,) for a in "xyz"] + [(a, b) for a in "xyz" for b in "pq"] + \
           [(a, b, "on") for a in "xyz" for b in "pq"]
    val = {k: {s: rng.random() for s in seqs} for k in keys}
    ref = ladder.cv_select(rungs, seqs, mean_score(val))
    for held in seqs:  # whatever the held-out sequence's own numbers, its fold chooses the same
        for _ in range(5):
            v2 = {k: dict(d, **{held: rng.uniform(-100, 100)}) for k, d in val.items()}
            got = ladder.cv_select(rungs, seqs, mean_score(v2))
            assert [st[held] for st in got] == [st[held] for st in ref]


def test_choices_text():
    paths = {"a": ("y", "p"), "b": ("y", "p"), "c": ("x", "q")}
    assert ladder.choices_text(paths, SEQS, 1, 2) == "`p`: 2 folds; `q`: c"
    assert ladder.choices_text(paths, SEQS, 0, 1) == "`y` (one candidate)"


def test_args_explicit_and_off_flags():
    assert ladder.cv_args(RUNGS, ()) == ladder.CV_COMMON + ["-r1-off", "-r2-off"]
    assert ladder.cv_args(RUNGS, ("y",)) == ladder.CV_COMMON + ["-y", "-r2-off"]
    assert ladder.cv_args(RUNGS, ("x", "q")) == ladder.CV_COMMON + ["-x", "-q"]
    for det in ("pointrcnn", "pointgnn"):
        rungs = ladder.cv_rungs(det)
        first = ladder.cv_args(rungs, ())
        for f in ("--no-kod", "--no-refine", "--no-add", "--no-track"):
            assert f in first
        assert first[first.index("--score-fuse") + 1] == "lidar"
        assert first[first.index("--gate-iou") + 1] == "0"
        for i, (_, _, _, fam) in enumerate(rungs):  # names unique within a rung
            assert len({n for n, _ in fam}) == len(fam), rungs[i][0]


def _res(car):
    return {"per_seq": {s: {"Car": {"3d": {"moderate": {"ap": v}, "easy": {"ap": v}}}} for s, v in car.items()}}


def test_seq_stats():
    base = _res({"a": 50.0, "b": 60.0, "c": 70.0})
    r = _res({"a": 52.0, "b": 59.0, "c": 70.0})
    gains, worst, below_car, below_any = cv.seq_stats(base, r, SEQS, ["Car"])
    assert gains == [2.0, -1.0, 0.0]
    assert worst == ("b", -1.0)
    assert (below_car, below_any) == (1, 1)
    r["per_seq"]["c"]["Car"]["3d"]["easy"]["ap"] = 69.0  # easy below, moderate equal: any, not Car
    assert cv.seq_stats(base, r, SEQS, ["Car"])[2:] == (1, 2)
    assert cv.objective(r, ["a", "b"], ["Car", "Pedestrian"]) == (52.0 + 59.0) / 2  # no Pedestrian: not counted


def test_choose_cheapest_takes_the_cheapest_within_the_tolerance():
    seqs = ["s1", "s2", "s3"]
    val = {"ref": {"s1": 10, "s2": 10, "s3": 10}, "fast": {"s1": 9.9, "s2": 9.9, "s3": 5.0},
           "mid": {"s1": 10, "s2": 10, "s3": 9.95}}
    cost = {"ref": 100, "fast": 10, "mid": 50}
    score = mean_score(val)
    pick = cv.choose_cheapest(["ref", "fast", "mid"], seqs, score, lambda n, t: cost[n], 0.2)
    # s3 held out: "fast" is 0.1 below on s1 + s2, within 0.2: the cheapest; s1 / s2 held out: "fast" is
    # 2.55 below (s3 counts), "mid" within: the next cheapest
    assert pick == {"s1": "mid", "s2": "mid", "s3": "fast"}
    # tolerance 0: only what is at least the reference's; the reference itself always qualifies
    assert cv.choose_cheapest(["ref", "fast"], seqs, score, lambda n, t: cost[n], 0.0) == {s: "ref" for s in seqs}
