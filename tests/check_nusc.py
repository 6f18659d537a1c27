#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""good-nusc on the real nuScenes pack and on the keyframe (../shared/data):

- nuscenes_minival, CenterPoint + Fast-BEV: the baseline passes every box through the frames unchanged
  (centre within 1 mm, yaw within 1e-5 rad, size, score and class kept) and scores as the input file with
  the devkit; the fused run accounts for every input box (the fuser's, the tracker's and the harness's
  counters add up) and writes a valid submission (every sample, <= 500 boxes, unit yaw-only quaternions,
  the ten class names, finite numbers); the project-own centre-distance mAP equals the devkit's;
- bad input gives a clear message and a non-zero exit: unknown detector, missing pack, malformed JSON,
  a sample token missing from the results, a token not in the pack, a class name outside the ten;
- the keyframe of nuscenes/mmdet3d_demo_sample (written as a pack by nusc_keyframe_pack.py, the ground
  truth as both detectors): every box matched in one camera, the boxes seen by two cameras leave their
  second 2D box unmatched, the output equals the input.

    check_nusc.py GOOD_NUSC DATA_DIR
Exit 77 (skipped) when DATA_DIR/nuscenes_minival is absent, unless GOOD_NO_SKIP is set (.ci/run) or CI=true:
then it fails.
"""
import json
import math
import os
import shutil
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, '..', 'tools', 'common'))
sys.path.insert(0, os.path.join(HERE, '..', 'tools', 'eval'))
import shared_data  # noqa: E402

CLASSES = {'car', 'truck', 'bus', 'trailer', 'construction_vehicle', 'pedestrian', 'motorcycle', 'bicycle',
           'traffic_cone', 'barrier'}
FAILS = []


def check(cond, what):
    print(('ok   ' if cond else 'FAIL ') + what)
    if not cond:
        FAILS.append(what)


def run(exe, *args):
    return subprocess.run([exe] + list(args), capture_output=True, text=True)


def stats_of(path):
    st = {}
    for line in open(path):
        p = line.split()
        if len(p) == 2:
            try:
                st[p[0]] = int(float(p[1]))
            except ValueError:
                pass
        elif len(p) == 8 and p[0] == 'cam_2d':
            st.setdefault('cam_made_sum', 0)
            st['cam_made_sum'] += int(p[3])
    return st


def yaw_of(q):
    return math.atan2(2 * (q[0] * q[3] + q[1] * q[2]), 1 - 2 * (q[2] ** 2 + q[3] ** 2))


def valid_submission(res, tokens):
    ok = set(res) == set(tokens)
    for tok, boxes in res.items():
        ok &= len(boxes) <= 500
        for b in boxes:
            q = b['rotation']
            ok &= abs(sum(x * x for x in q) - 1) < 1e-5 and q[1] == 0 and q[2] == 0
            ok &= b['detection_name'] in CLASSES and b['attribute_name'] == '' and b['sample_token'] == tok
            ok &= all(math.isfinite(x) for x in b['translation'] + b['size'] + b['velocity'] + [b['detection_score']])
            ok &= all(x > 0 for x in b['size']) and 0 <= b['detection_score'] <= 1
    return ok


def same_boxes(inp, out, tol_t=1e-3, tol_yaw=1e-5, score=True):
    """Every input box has an output box of the same class and score within tol (and the counts agree)."""
    worst = 0.0
    for tok, boxes in inp.items():
        ob = list(out[tok])
        if len(ob) != len(boxes):
            return False, f'{tok}: {len(boxes)} in, {len(ob)} out'
        for b in boxes:
            best = min(ob, key=lambda o: sum((x - y) ** 2 for x, y in zip(o['translation'], b['translation'])))
            dt = math.dist(best['translation'], b['translation'])
            dy = abs(math.remainder(yaw_of(best['rotation']) - yaw_of(b['rotation']), 2 * math.pi))
            if (dt > tol_t or dy > tol_yaw or best['detection_name'] != b['detection_name']
                    or (score and abs(best['detection_score'] - b['detection_score']) > 1e-6)
                    or max(abs(x - y) for x, y in zip(best['size'], b['size'])) > 1e-4):
                return False, f'{tok}: box at {b["translation"]} not found (nearest {dt:.4f} m, yaw {dy:.4f})'
            worst = max(worst, dt)
            ob.remove(best)
    return True, f'largest centre change {worst:.2e} m'


def accounting(st):
    fuser_3d = (st['in_3d'] == st['det3d_in'] == st['drop_3d_invalid'] + st['drop_3d_class'] + st['drop_3d_capacity']
                + st['refined'] + st['matched_unrefined'] + st['refine_skipped'] + st['kept'] + st['deleted']
                + st['drop_3d_output'])
    fuser_2d = (st['in_2d'] == st['cam_made_sum'] == st['drop_2d_invalid'] + st['drop_2d_class']
                + st['drop_2d_capacity'] + st['drop_2d_camera'] + st['drop_2d_outside'] + st['matched_2d']
                + st['unmatched_2d'])
    add = st['unmatched_2d'] == (st['added'] + st['add_off'] + st['add_ineligible'] + st['add_explained']
                                 + st['add_horizon'] + st['add_no_points'] + st['add_duplicate'] + st['add_capacity'])
    fused = st['fused_out'] == st['refined'] + st['matched_unrefined'] + st['refine_skipped'] + st['kept'] + st['added']
    if 'track_in' in st:
        track = (st['track_in'] == st['fused_out'] == st['track_drop_invalid'] + st['track_drop_class']
                 + st['track_drop_capacity'] + st['track_drop_output'] + st['track_out_confirmed']
                 + st['track_out_tentative'] + st['track_out_untracked'])
        emitted = (st['track_out_confirmed'] + st['track_out_tentative'] + st['track_out_untracked']
                   + st['track_out_coast'])
    else:
        track, emitted = True, st['fused_out']
    out = st['out_written'] + st['out_over_500'] == emitted
    cam = st['cam_in'] >= st['cam_below_min_score'] + st['cam_seen_by_no_camera']
    return fuser_3d and fuser_2d and add and fused and track and out and cam


def minival(exe, pack, tmp):
    samples = json.load(open(os.path.join(pack, 'samples.json')))
    tokens = [s['sample_token'] for s in samples]
    inp = json.load(open(os.path.join(pack, 'detections', 'centerpoint.json')))['results']
    base = os.path.join(tmp, 'base.json')
    r = run(exe, '--pack', pack, '--det3d', 'centerpoint', '--cam-det', 'fastbev', '--out', base, '--baseline',
            '--stats', base + '.stats')
    check(r.returncode == 0, f'baseline runs ({r.stderr.strip()[:200]})')
    res = json.load(open(base))['results']
    check(valid_submission(res, tokens), 'baseline: a valid submission')
    ok, msg = same_boxes(inp, res)
    check(ok, f'baseline: every box through global -> LiDAR -> global unchanged ({msg})')
    st = stats_of(base + '.stats')
    check(accounting(st) and st['kept'] == st['in_3d'], 'baseline: accounting (every box kept)')
    fused = os.path.join(tmp, 'fused.json')
    r = run(exe, '--pack', pack, '--det3d', 'centerpoint', '--cam-det', 'fastbev', '--out', fused,
            '--stats', fused + '.stats')
    check(r.returncode == 0, f'fused runs ({r.stderr.strip()[:200]})')
    st = stats_of(fused + '.stats')
    res = json.load(open(fused))['results']
    check(valid_submission(res, tokens), 'fused: a valid submission')
    check(accounting(st), f"fused: accounting adds up (3D {st['in_3d']}: matched {st['matched']}, kept {st['kept']}; "
                          f"2D {st['in_2d']}; tracker {st.get('track_in')}; written {st['out_written']})")
    check(st['matched'] > 0 and st['track_matched'] > 0, 'fused: boxes matched and tracked')
    try:
        import nusc_eval
    except ImportError as e:
        check(False, f'nusc_eval imports ({e})')
        return
    pd = nusc_eval.load_pack(pack)
    mb = nusc_eval.evaluate_file(pd, base, crosscheck=True)
    mi = nusc_eval.evaluate_file(pd, os.path.join(pack, 'detections', 'centerpoint.json'))
    check(abs(mb['mean_ap'] - mi['mean_ap']) < 1e-4 and abs(mb['NDS_aae1'] - mi['NDS_aae1']) < 1e-4,
          f"devkit: baseline mAP {mb['mean_ap']:.4f} / NDS {mb['NDS_aae1']:.4f} = the input's "
          f"{mi['mean_ap']:.4f} / {mi['NDS_aae1']:.4f}")
    check(mb['own_vs_devkit_max_abs_ap_diff'] < 1e-9,
          f"own centre-distance mAP {mb['own_mean_ap']:.4f} = devkit {mb['mean_ap']:.4f}")


def bad_input(exe, pack, tmp):
    def expect(args, text, what):
        r = run(exe, *args)
        check(r.returncode != 0 and text in r.stderr, f'{what}: exit {r.returncode}, "{r.stderr.strip()[:150]}"')
    out = os.path.join(tmp, 'x.json')
    std = ['--cam-det', 'fastbev', '--out', out]
    expect(['--pack', pack, '--det3d', 'second'] + std, "unknown --det3d 'second'", 'unknown detector')
    expect(['--pack', pack, '--det3d', 'centerpoint', '--cam-det', 'yolo', '--out', out], "unknown --cam-det",
           'unknown camera detector')
    expect(['--pack', os.path.join(tmp, 'nope'), '--det3d', 'centerpoint'] + std, 'samples.json: cannot open',
           'missing pack')
    expect(['--pack', pack, '--det3d', 'centerpoint', '--cam-det', 'fastbev'], 'required', 'missing --out')
    expect(['--pack', pack, '--det3d', 'centerpoint'] + std + ['--track-frame', 'map'], 'global or sensor',
           'bad --track-frame')
    # a small pack: the first two samples, with broken detection files
    bad = os.path.join(tmp, 'bad')
    os.makedirs(os.path.join(bad, 'detections'))
    samples = json.load(open(os.path.join(pack, 'samples.json')))[:2]
    json.dump(samples, open(os.path.join(bad, 'samples.json'), 'w'))
    cam = json.load(open(os.path.join(pack, 'detections', 'fastbev.json')))
    cam['results'] = {s['sample_token']: cam['results'][s['sample_token']] for s in samples}
    json.dump(cam, open(os.path.join(bad, 'detections', 'fastbev.json'), 'w'))
    t0, t1 = samples[0]['sample_token'], samples[1]['sample_token']
    box = dict(cam['results'][t0][0])

    def det(name, text):
        open(os.path.join(bad, 'detections', name + '.json'), 'w').write(text)
        return ['--pack', bad, '--det3d', name] + std
    expect(det('trunc', json.dumps(cam)[:5000]), 'line 1 col', 'malformed JSON (truncated)')
    expect(det('nan', '{"results": {"%s": [{"translation": [NaN, 0, 0]}]}}' % t0), 'line 1 col', 'NaN in JSON')
    expect(det('notok', json.dumps({'results': {t0: [box]}})), f'{t1} (samples.json) missing', 'sample token missing')
    expect(det('extra', json.dumps({'results': {t0: [], t1: [], 'f' * 32: []}})), 'not in the pack',
           'unknown sample token')
    expect(det('cls', json.dumps({'results': {t0: [{**box, 'detection_name': 'animal'}], t1: []}})),
           "'animal' is not one of the 10", 'unknown class name')
    expect(det('nores', json.dumps({'meta': {}})), "no 'results'", 'not a submission file')
    broken = dict(box)
    broken.pop('size')
    expect(det('nosize', json.dumps({'results': {t0: [broken], t1: []}})), 'size[3]', 'a box without size')
    json.dump([{**samples[0], 'cameras': {}}], open(os.path.join(bad, 'samples.json'), 'w'))
    expect(['--pack', bad, '--det3d', 'cls'] + std, 'camera CAM_FRONT missing', 'a sample without cameras')


def keyframe(exe, data, tmp):
    info = os.path.join(data, 'nuscenes', 'mmdet3d_demo_sample', 'info_mmdet3d_v1.1.json')
    if not os.path.exists(info):
        check(not os.environ.get('GOOD_NO_SKIP'), f'keyframe: {info} missing')
        return
    kf = os.path.join(tmp, 'kf')
    subprocess.run([sys.executable, os.path.join(HERE, '..', 'tools', 'eval', 'nusc_keyframe_pack.py'), info, kf],
                   check=True)
    out = os.path.join(tmp, 'kf_out.json')
    r = run(exe, '--pack', kf, '--det3d', 'gt_lidar', '--cam-det', 'gt_camera', '--out', out, '--no-refine',
            '--stats', out + '.stats')
    check(r.returncode == 0, f'keyframe runs ({r.stderr.strip()[:200]})')
    st = stats_of(out + '.stats')
    check(accounting(st), 'keyframe: accounting adds up')
    check(st['matched'] == st['in_3d'] == 68, f"keyframe: every box matched in some camera ({st['matched']} of 68)")
    check(st['unmatched_2d'] == st['cam_made_sum'] - st['in_3d'] and st['cam_seen_by_2plus_cameras'] > 0,
          f"keyframe: the {st['cam_seen_by_2plus_cameras']} boxes seen by two cameras leave their second 2D box "
          f"unmatched ({st['unmatched_2d']} of {st['cam_made_sum']})")
    inp = json.load(open(os.path.join(kf, 'detections', 'gt_lidar.json')))['results']
    res = json.load(open(out))['results']
    ok, msg = same_boxes(inp, res, score=False)
    check(ok, f'keyframe: the output boxes are the input boxes, camera-confirmed scores ({msg})')


def main():
    exe, data = sys.argv[1], sys.argv[2]
    pack = os.path.join(data, 'nuscenes_minival')
    if os.environ.get('CI') == 'true':  # CI must have the data: fail rather than skip (as GOOD_NO_SKIP)
        os.environ['GOOD_NO_SKIP'] = '1'
    rc = shared_data.missing(os.path.join(pack, 'samples.json'))
    if rc is not None:
        return rc
    tmp = tempfile.mkdtemp(prefix='check_nusc_')
    try:
        minival(exe, pack, tmp)
        bad_input(exe, pack, tmp)
        keyframe(exe, data, tmp)
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    print(f"{'FAIL' if FAILS else 'ok'}: {len(FAILS)} failed checks")
    return 1 if FAILS else 0


if __name__ == '__main__':
    sys.exit(main())
