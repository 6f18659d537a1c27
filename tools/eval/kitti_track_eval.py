#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Tracking metrics (HOTA, MOTA, IDSW) per KITTI development sequence with TrackEval (PyPI trackeval).

    kitti_track_eval.py --root ../shared/data/kitti_tracking --tracker good=/tmp/trk/track \\
        --tracker ab3dmot=/tmp/trk/ab3dmot [--seqs 0001,...] [--out table.md] [--json out.json]

    # the CI check (ctest kitti_track_vs_ab3dmot): good-kitti with and without the tracker, the
    # AB3DMOT-equivalent (tools/eval/ab3dmot_ref.py) on the no-tracker output, then TrackEval and kitti_eval
    kitti_track_eval.py --check --good-kitti build/.../good-kitti --data ../shared/data [--seqs ...]

Each tracker folder holds SEQ.txt in the KITTI tracking result format (18 columns); TrackEval's
Kitti2DBox protocol scores the 2D boxes (columns 7-10) for Car and Pedestrian against label_02
(Van counted with Car and Person with Pedestrian as distractors, DontCare regions ignored). Rows with a
negative track id are not tracks and are dropped by TrackEval (good-kitti writes -1 for detections whose
track is not confirmed). A missing SEQ.txt counts as an empty tracker file.
"""
import argparse
import json
import os
import sys
import tempfile

import numpy as np

# TrackEval 1.3 predates numpy 2 in places: restore the removed aliases, at run time only
for _n, _t in (("float", float), ("int", int), ("bool", bool)):
    if not hasattr(np, _n):
        setattr(np, _n, _t)

import trackeval  # noqa: E402

CLASSES = ["car", "pedestrian"]


def seqs_of(root):
    out = []
    for line in open(os.path.join(root, "seqmaps", "dev.seqmap")):
        p = line.split()
        if p:
            out.append((p[0], int(p[3])))
    return out


def evaluate(root, trackers, seqs=None, raw=False):
    """trackers: {name: dir}; returns {name: {seq|'COMBINED_SEQ': {cls: {HOTA, MOTA, IDSW, ...}}}}; with raw,
    each entry also holds TrackEval's own HOTA result ("hota_raw"), for pooled_hota over any set of sequences."""
    allseq = seqs_of(root)
    if seqs:
        allseq = [s for s in allseq if s[0] in seqs]
    tmp = tempfile.mkdtemp(prefix="good-trackeval-")
    gt = os.path.join(tmp, "gt")
    os.makedirs(gt)
    os.symlink(os.path.abspath(os.path.join(root, "training", "label_02")), os.path.join(gt, "label_02"))
    with open(os.path.join(gt, "evaluate_tracking.seqmap.training"), "w") as f:
        for s, n in allseq:
            f.write(f"{s} empty 000000 {n:06d}\n")
    tf = os.path.join(tmp, "trackers")
    for name, d in trackers.items():
        od = os.path.join(tf, name, "data")
        os.makedirs(od)
        for s, _ in allseq:
            src = os.path.join(os.path.abspath(d), s + ".txt")
            if os.path.exists(src):
                os.symlink(src, os.path.join(od, s + ".txt"))
            else:
                open(os.path.join(od, s + ".txt"), "w").close()
    ecfg = trackeval.Evaluator.get_default_eval_config()
    ecfg.update({"USE_PARALLEL": False, "PRINT_RESULTS": False, "PRINT_CONFIG": False, "TIME_PROGRESS": False,
                 "OUTPUT_SUMMARY": False, "OUTPUT_DETAILED": False, "PLOT_CURVES": False, "OUTPUT_EMPTY_CLASSES": False})
    dcfg = trackeval.datasets.Kitti2DBox.get_default_dataset_config()
    dcfg.update({"GT_FOLDER": gt, "TRACKERS_FOLDER": tf, "OUTPUT_FOLDER": os.path.join(tmp, "out"),
                 "TRACKERS_TO_EVAL": list(trackers), "CLASSES_TO_EVAL": CLASSES, "SPLIT_TO_EVAL": "training",
                 "PRINT_CONFIG": False})
    ev = trackeval.Evaluator(ecfg)
    metrics = [trackeval.metrics.HOTA(), trackeval.metrics.CLEAR({"PRINT_CONFIG": False}),
               trackeval.metrics.Identity({"PRINT_CONFIG": False})]
    res, _ = ev.evaluate([trackeval.datasets.Kitti2DBox(dcfg)], metrics)
    out = {}
    for name in trackers:
        r = res["Kitti2DBox"][name]
        out[name] = {}
        for seq, per in r.items():
            out[name][seq] = {}
            for cls in CLASSES:
                if cls not in per:
                    continue
                m = per[cls]
                out[name][seq][cls] = {
                    "HOTA": 100.0 * float(np.mean(m["HOTA"]["HOTA"])),
                    "DetA": 100.0 * float(np.mean(m["HOTA"]["DetA"])),
                    "AssA": 100.0 * float(np.mean(m["HOTA"]["AssA"])),
                    "MOTA": 100.0 * float(m["CLEAR"]["MOTA"]),
                    "IDSW": int(m["CLEAR"]["IDSW"]),
                    "IDF1": 100.0 * float(m["Identity"]["IDF1"]),
                    "n_gt": int(m["CLEAR"]["CLR_TP"] + m["CLEAR"]["CLR_FN"]),
                }
                if raw:
                    out[name][seq][cls]["hota_raw"] = m["HOTA"]
    return out


def pooled_hota(res_name, seqs, cls):
    """HOTA of the sequences seqs pooled as TrackEval pools them (COMBINED_SEQ), from evaluate(raw=True)'s
    entries of one tracker."""
    per = {s: res_name[s][cls]["hota_raw"] for s in seqs if cls in res_name.get(s, {})}
    if not per:
        return None
    return 100.0 * float(np.mean(trackeval.metrics.HOTA().combine_sequences(per)["HOTA"]))


def table(res, names):
    seqs = [s for s in next(iter(res.values())) if s != "COMBINED_SEQ"] + ["COMBINED_SEQ"]
    lines = []
    for cls in CLASSES:
        lines.append(f"\n### {cls.capitalize()}: HOTA / MOTA / IDSW\n")
        lines.append("| seq | GT | " + " | ".join(names) + " |")
        lines.append("|---|---:|" + "---|" * len(names))
        for s in seqs:
            cells = []
            ngt = None
            for n in names:
                m = res[n].get(s, {}).get(cls)
                if m is None:
                    cells.append("n/a")
                    continue
                ngt = m["n_gt"]
                cells.append(f"{m['HOTA']:.2f} / {m['MOTA']:.2f} / {m['IDSW']}")
            label = "all" if s == "COMBINED_SEQ" else s
            lines.append(f"| {label} | {ngt if ngt is not None else ''} | " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"


CHECK_SEQS = "0000,0001,0002,0004,0011,0017"


def check(a):
    """Fails (exit 1) unless: good-kitti writes track ids (each id one class, once per frame); Car HOTA of
    the tracker >= the AB3DMOT-equivalent's on every sequence checked with Car ground truth; pooled
    Pedestrian HOTA >= too; detection AP (3D and BEV, every class and difficulty) with the tracker >= without."""
    import subprocess
    here = os.path.dirname(os.path.abspath(__file__))
    sys.path.insert(0, os.path.join(os.path.dirname(here), "common"))
    from shared_data import missing  # noqa: E402
    root = os.path.join(a.data, "kitti_tracking")
    rc = missing(root)
    if rc is not None:
        return rc
    seqs = (a.seqs or CHECK_SEQS).split(",")
    work = tempfile.mkdtemp(prefix="good-track-check-")
    dirs = {n: os.path.join(work, n) for n in ("track", "notrack", "ab3dmot")}
    for n in ("track", "notrack"):
        os.makedirs(dirs[n])
        for s in seqs:
            cmd = [a.good_kitti, "--root", root, "--seq", s, "--det3d", "pointrcnn", "--det2d", "rrc",
                   "--out", os.path.join(dirs[n], s + ".txt"), "--quiet"] + (["--no-track"] if n == "notrack" else [])
            subprocess.run(cmd, check=True)
    subprocess.run([sys.executable, os.path.join(here, "ab3dmot_ref.py"), "--root", root, "--dets", dirs["notrack"],
                    "--out", dirs["ab3dmot"], "--seqs", ",".join(seqs)], check=True)
    fails = 0
    # ids: real, one class each, at most once per frame
    n_id = 0
    for s in seqs:
        cls_of, seen = {}, set()
        for line in open(os.path.join(dirs["track"], s + ".txt")):
            f = line.split()
            tid = int(f[1])
            if tid < 0:
                continue
            n_id += 1
            if cls_of.setdefault(tid, f[2]) != f[2] or (f[0], tid) in seen:
                print(f"FAIL seq {s}: track id {tid} reused (frame {f[0]}, class {f[2]})")
                fails += 1
            seen.add((f[0], tid))
    if n_id == 0:
        print("FAIL no track ids written")
        fails += 1
    res = evaluate(root, {"good": dirs["track"], "ab3dmot": dirs["ab3dmot"]}, seqs)
    for s in seqs + ["COMBINED_SEQ"]:
        for cls in CLASSES:
            g, r = res["good"][s].get(cls), res["ab3dmot"][s].get(cls)
            if g is None or r is None or g["n_gt"] == 0:
                continue
            must = cls == "car" or s == "COMBINED_SEQ"
            ok = g["HOTA"] >= r["HOTA"] - 1e-9
            tag = "ok  " if ok else ("FAIL" if must else "note")
            print(f"{tag} {cls:10s} {s:12s} HOTA {g['HOTA']:6.2f} (AB3DMOT-equivalent {r['HOTA']:6.2f}) "
                  f"MOTA {g['MOTA']:7.2f} ({r['MOTA']:7.2f}) IDSW {g['IDSW']} ({r['IDSW']})")
            fails += (not ok) and must
    ap_res = {}
    for n in ("track", "notrack"):
        js = os.path.join(work, n + ".json")
        subprocess.run([sys.executable, os.path.join(here, "kitti_eval.py"), "--root", root, "--results", dirs[n],
                        "--seqs", ",".join(seqs), "--json", js], check=True, stdout=subprocess.DEVNULL,
                       stderr=subprocess.DEVNULL)
        ap_res[n] = json.load(open(js))
    def walk(a_, b_, path):
        """yields (path, track value, no-track value) for every AP number"""
        if isinstance(a_, dict):
            for k in a_:
                if k in b_:
                    yield from walk(a_[k], b_[k], path + [k])
        elif isinstance(a_, (int, float)) and not isinstance(a_, bool) and path and path[-1] in ("ap", "AP"):
            yield path, a_, b_
    n_ap = 0
    for path, t, b in walk(ap_res["track"]["pooled"], ap_res["notrack"]["pooled"], []):
        if t is None or b is None:
            continue
        n_ap += 1
        if t < b - 1e-6:
            print(f"FAIL detection AP {'/'.join(path)}: {t:.2f} with the tracker < {b:.2f} without")
            fails += 1
    print(f"{len(seqs)} sequences, {n_id} rows with a track id, {n_ap} AP values compared, {fails} failing checks")
    if n_ap == 0:
        print("FAIL no AP values found in the kitti_eval JSON")
        return 1
    return 1 if fails else 0


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--check", action="store_true")
    ap.add_argument("--good-kitti")
    ap.add_argument("--data", default="../shared/data")
    ap.add_argument("--root")
    ap.add_argument("--tracker", action="append", help="NAME=DIR (repeatable)")
    ap.add_argument("--seqs")
    ap.add_argument("--out")
    ap.add_argument("--json")
    a = ap.parse_args()
    if a.check:
        return check(a)
    if not a.root or not a.tracker:
        ap.error("--root and --tracker are required (or --check)")
    trackers = dict(t.split("=", 1) for t in a.tracker)
    res = evaluate(a.root, trackers, a.seqs.split(",") if a.seqs else None)
    txt = table(res, list(trackers))
    sys.stdout.write(txt)
    if a.out:
        open(a.out, "w").write(txt)
    if a.json:
        json.dump(res, open(a.json, "w"), indent=1)


if __name__ == "__main__":
    sys.exit(main())
