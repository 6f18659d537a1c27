#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""The GOOD ladder on a nuScenes pack (the paper's Tables III / IV in the nuScenes metrics): good-nusc
per rung, scored by nusc_eval.py (the devkit's functions), one line per rung with NDS (AAE:=1), mAP,
mATE, mASE, mAOE, mAVE and the per-class AP, and the change against the baseline.

The camera evidence is Fast-BEV's 3D boxes projected into the six cameras (a camera detector's output,
not independent 2D detections). The pack has no LiDAR points: add runs only in its camera-only mode.

    nusc_ladder.py --good-nusc EXE --pack DIR [--det3d centerpoint,megvii,pointpillars] [--rungs 'NAME;NAME...']
                   [--out-dir DIR] [--json OUT.json] [--markdown]
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import nusc_eval  # noqa: E402
from crossval import read_stats  # noqa: E402

# name -> good-nusc switches (good-nusc's defaults: match mutual, refine with the KITTI gates, KoD off,
# add on (adds nothing without points), tracker on in the global frame)
RUNGS = {
    # the ladder (the paper's Table III shape)
    'baseline': ['--baseline'],
    'match+score': ['--no-refine', '--no-kod', '--no-add', '--no-track'],
    'kod': ['--no-refine', '--kod', '--no-add', '--no-track'],
    'kod 0.3': ['--no-refine', '--kod'] + sum((['--kod-thr', f'{c}=0.3'] for c in nusc_eval.CLASSES), []) +
               ['--no-add', '--no-track'],
    'refine': ['--no-kod', '--no-add', '--no-track'],
    'add-camera-only': ['--no-kod', '--add-camera-only', '--no-track'],
    'fused, no track': ['--no-track'],
    'fused (default, +3D MOT)': [],
    # matching (Table IV shape)
    'fused, one-sided': ['--matching', 'one-sided'],
    # the tracking frame
    'fused, track sensor frame': ['--track-frame', 'sensor'],
    # sensitivity (in-sample, reported, not adopted)
    'fused, tentative 1': ['--track-tentative-scale', '1'],
    'fused, bicycle track gate 2 m': ['--track-class', 'bicycle.threshold=-2'],
    'fused, bicycle gate 2 m, sensor frame': ['--track-class', 'bicycle.threshold=-2', '--track-frame', 'sensor'],
    'fused, score lidar': ['--score-fuse', 'lidar'],
    'fused, score noisy-or': ['--score-fuse', 'noisy-or'],
    'fused, score mean': ['--score-fuse', 'mean'],
    'fused, boost 0.5': ['--score-boost', '0.5'],
    'fused, max-refine 512': ['--max-refine', '512'],
    'fused, refine-paper': ['--refine-paper'],
    'fused, camera score >= 0.3': ['--cam-min-score', '0.3'],
    'fused +kod': ['--kod'],
}
DEFAULT_RUNGS = list(RUNGS)
PRESENT = ['car', 'truck', 'pedestrian', 'motorcycle', 'bicycle', 'traffic_cone']


def run(exe, pack, det, args, out):
    stats = out + '.stats'
    cmd = [exe, '--pack', pack, '--det3d', det, '--cam-det', 'fastbev', '--out', out, '--stats', stats] + args
    t0 = time.time()
    subprocess.run(cmd, check=True)
    dt = time.time() - t0
    return read_stats(stats), dt, ' '.join(cmd[1:])


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument('--good-nusc', required=True)
    ap.add_argument('--pack', required=True)
    ap.add_argument('--det3d', default='centerpoint,megvii,pointpillars')
    ap.add_argument('--rungs', default=';'.join(DEFAULT_RUNGS))
    ap.add_argument('--extra', default='', help='switches added to every rung but the baseline')
    ap.add_argument('--out-dir')
    ap.add_argument('--json')
    ap.add_argument('--markdown', help='write the tables (Table I shape and the ladders) here')
    a = ap.parse_args()
    pack_data = nusc_eval.load_pack(a.pack)
    out_dir = a.out_dir or tempfile.mkdtemp(prefix='nusc_ladder_')
    os.makedirs(out_dir, exist_ok=True)
    res = {}
    for det in a.det3d.split(','):
        base = None
        res[det] = {}
        print(f'== {det} (camera evidence: Fast-BEV 3D boxes projected into the six cameras)')
        for name in a.rungs.split(';'):
            args = RUNGS[name] + (a.extra.split() if a.extra and name != 'baseline' else [])
            out = os.path.join(out_dir, f"{det}_{name.replace(' ', '_').replace(',', '').replace('(', '').replace(')', '')}.json")
            st, dt, cmd = run(a.good_nusc, a.pack, det, args, out)
            m = nusc_eval.evaluate_file(pack_data, out)
            te = m['tp_errors']
            row = {'NDS': m['NDS_aae1'], 'mAP': m['mean_ap'], 'mATE': te['trans_err'], 'mASE': te['scale_err'],
                   'mAOE': te['orient_err'], 'mAVE': te['vel_err'],
                   'AP': {c: m['mean_dist_aps'][c] for c in m['class_names']},
                   'AVE': {c: m['label_tp_errors'][c]['vel_err'] for c in m['class_names']},
                   'stats': st, 'cmd': cmd, 'us_per_sample': st.get('us_per_sample_fuse_track')}
            res[det][name] = row
            if base is None:
                base = row
            cls = ' '.join(f"{c[:5]} {100 * row['AP'][c]:5.1f}({100 * (row['AP'][c] - base['AP'][c]):+5.1f})"
                           for c in PRESENT)
            print(f"{name:28s} NDS {row['NDS']:.4f} ({100 * (row['NDS'] - base['NDS']) / base['NDS']:+5.1f} %) "
                  f"mAP {row['mAP']:.4f} ({100 * (row['mAP'] - base['mAP']) / base['mAP']:+5.1f} %) "
                  f"mATE {row['mATE']:.3f} mASE {row['mASE']:.3f} mAOE {row['mAOE']:.3f} mAVE {row['mAVE']:.3f} | {cls}"
                  f" | m {st.get('matched', 0):.0f} del {st.get('deleted', 0):.0f} add {st.get('added', 0):.0f}"
                  f" {st.get('us_per_sample_fuse_track', 0):.0f} us", flush=True)
    if a.json:
        with open(a.json, 'w') as f:
            json.dump(nusc_eval.nan_to_none(res), f, indent=1)
    if a.markdown:
        with open(a.markdown, 'w') as f:
            f.write(markdown(res))
    return 0


def markdown(res):
    keys = ['NDS', 'mAP', 'mATE', 'mASE', 'mAOE', 'mAVE']
    lower = {'mATE', 'mASE', 'mAOE', 'mAVE'}
    out = ['| 3D detector | | ' + ' | '.join(k if k != 'NDS' else 'NDS (AAE:=1)' for k in keys) + ' |',
           '|---|---|' + '---|' * len(keys)]
    fused = 'fused (default, +3D MOT)'
    for det, rows in res.items():
        if 'baseline' not in rows or fused not in rows:
            continue
        b, f = rows['baseline'], rows[fused]
        out.append(f'| {det} | baseline | ' + ' | '.join(f'{b[k]:.4f}' for k in keys) + ' |')
        out.append('| | GOOD (good-nusc defaults) | ' + ' | '.join(f'{f[k]:.4f}' for k in keys) + ' |')
        out.append('| | relative change | ' + ' | '.join(
            f"{100 * ((b[k] - f[k]) if k in lower else (f[k] - b[k])) / b[k]:+.1f} %" for k in keys) + ' |')
    out.append('')
    out.append('(relative change: positive = better; for the errors (b - f) / b)')
    for det, rows in res.items():
        b = rows.get('baseline')
        out.append('')
        out.append(f'{det}:')
        out.append('')
        out.append('| rung | NDS | mAP | mATE | mASE | mAOE | mAVE | ' + ' | '.join(PRESENT) + ' | us / sample |')
        out.append('|---|' + '---|' * (7 + len(PRESENT)))
        for name, r in rows.items():
            rel = (lambda k: f" ({100 * (r[k] - b[k]) / b[k]:+.1f} %)") if b and name != 'baseline' else (lambda k: '')
            cls = ' | '.join(f"{100 * r['AP'][c]:.1f}" + (f" ({100 * (r['AP'][c] - b['AP'][c]):+.1f})"
                                                           if b and name != 'baseline' else '') for c in PRESENT)
            out.append(f"| {name} | {r['NDS']:.4f}{rel('NDS')} | {r['mAP']:.4f}{rel('mAP')} | {r['mATE']:.3f} | "
                       f"{r['mASE']:.3f} | {r['mAOE']:.3f} | {r['mAVE']:.3f} | {cls} | {r['us_per_sample'] or 0:.0f} |")
    out.append('')
    out.append('velocity (AVE, m/s, the devkit\'s; TPs at 2 m):')
    out.append('')
    out.append('| 3D detector | rung | mAVE | car | truck | pedestrian | motorcycle | bicycle |')
    out.append('|---|---|---|---|---|---|---|---|')
    for det, rows in res.items():
        for name in ('baseline', 'fused, no track', 'fused (default, +3D MOT)', 'fused, track sensor frame',
                     'fused, bicycle track gate 2 m', 'fused, bicycle gate 2 m, sensor frame'):
            if name in rows:
                r = rows[name]
                out.append(f"| {det} | {name} | {r['mAVE']:.3f} | " + ' | '.join(
                    f"{r['AVE'][c]:.3f}" for c in ('car', 'truck', 'pedestrian', 'motorcycle', 'bicycle')) + ' |')
    return '\n'.join(out) + '\n'


if __name__ == '__main__':
    sys.exit(main())
