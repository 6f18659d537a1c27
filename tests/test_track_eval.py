# SPDX-License-Identifier: MIT
"""Tests of tools/eval/kitti_track_eval.py's pooled HOTA (what crossval_hota.py chooses by), on a synthetic
two-sequence KITTI tree (no data needed):  .venv/bin/python -m pytest -q tests/test_track_eval.py"""
import os
import sys

import pytest

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "tools", "eval"))
import kitti_track_eval as kte  # noqa: E402  (PyPI trackeval, tools/requirements.txt)

N_FRAMES = 20


def _row(frame, tid, x0, with_score):
    # frame id type trunc occ alpha x1 y1 x2 y2 h w l x y z ry [score]
    row = f"{frame} {tid} Car 0 0 0 {x0} 100 {x0 + 120} 220 1.5 1.6 3.9 0 1.6 10 0"
    return row + (" 0.9" if with_score else "")


def _tree(tmp):
    """Sequence 'a': two cars over every frame; 'b': one car over every frame. The tracker follows both cars
    of 'a' perfectly and, in 'b', switches the car's id halfway."""
    root, trk = tmp / "kitti", tmp / "trk"
    (root / "training" / "label_02").mkdir(parents=True)
    (root / "seqmaps").mkdir()
    trk.mkdir()
    (root / "seqmaps" / "dev.seqmap").write_text(f"a empty 000000 {N_FRAMES}\nb empty 000000 {N_FRAMES}\n")
    gt_a = [_row(f, t, 100 + 400 * t, False) for f in range(N_FRAMES) for t in (0, 1)]
    gt_b = [_row(f, 0, 300, False) for f in range(N_FRAMES)]
    (root / "training" / "label_02" / "a.txt").write_text("\n".join(gt_a) + "\n")
    (root / "training" / "label_02" / "b.txt").write_text("\n".join(gt_b) + "\n")
    (trk / "a.txt").write_text("\n".join(_row(f, t + 1, 100 + 400 * t, True)
                                         for f in range(N_FRAMES) for t in (0, 1)) + "\n")
    (trk / "b.txt").write_text("\n".join(_row(f, 1 if f < N_FRAMES // 2 else 2, 300, True)
                                         for f in range(N_FRAMES)) + "\n")
    return str(root), str(trk)


def test_pooled_hota_is_trackevals_combination(tmp_path):
    root, trk = _tree(tmp_path)
    res = kte.evaluate(root, {"t": trk}, raw=True)["t"]
    a, b, both = res["a"]["car"]["HOTA"], res["b"]["car"]["HOTA"], res["COMBINED_SEQ"]["car"]["HOTA"]
    assert a == pytest.approx(100.0)          # perfect tracks
    assert 40.0 < b < 90.0                     # one id switch halfway
    # one sequence pooled is that sequence; both pooled is TrackEval's own combined figure
    assert kte.pooled_hota(res, ["a"], "car") == pytest.approx(a, abs=1e-9)
    assert kte.pooled_hota(res, ["b"], "car") == pytest.approx(b, abs=1e-9)
    assert kte.pooled_hota(res, ["a", "b"], "car") == pytest.approx(both, abs=1e-9)
    # and it weighs the detections, not the sequences: 'a' has twice the labels, so the pooled figure lies
    # nearer a than the plain mean does
    assert both > 0.5 * (a + b) + 1.0
    assert kte.pooled_hota(res, [], "car") is None
