#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Runs the libFuzzer harnesses (the `fuzz` preset) and prints one table:
executions, exec/s, coverage (edges, features), corpus size and findings.

  tools/verify/fuzz.py --bin build/fuzz/tests/fuzz --time 600          # each harness 10 minutes
  tools/verify/fuzz.py --bin build/fuzz/tests/fuzz --runs 10000000     # each harness 10^7 executions
  tools/verify/fuzz.py --bin build/fuzz/tests/fuzz --replay-only       # every seed and regression input once
  tools/verify/fuzz.py --bin build/fuzz/tests/fuzz --check-seeds LOG   # committed seeds == fuzz-seeds LOG

Each harness reads tests/fuzz/corpus/<h> (seeds from the bundled KITTI log,
read-only) and tests/fuzz/regressions/<h> (inputs of past findings); new
inputs go to WORK/<h>, findings (crash-*, leak-*, timeout-*, oom-*) to
WORK/<h>-findings (SIGINT stops a run early with its figures). A finding makes the exit status 1: reproduce it with
`<bin>/<h> FILE`, fix it, and copy the file into tests/fuzz/regressions/<h>.
"""
import argparse
import filecmp
import json
import os
import re
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
HARNESSES = ["fuzz_lcm", "fuzz_assembly", "fuzz_step"]
FINDING = re.compile(r"^(crash|leak|timeout|oom|slow-unit)-")


def kind(h):
    return h[len("fuzz_"):]


def files(d):
    return sorted(os.path.join(d, f) for f in os.listdir(d)) if os.path.isdir(d) else []


def replay(bindir, harnesses):
    bad = 0
    for h in harnesses:
        inputs = files(os.path.join(ROOT, "tests/fuzz/corpus", kind(h))) + \
            files(os.path.join(ROOT, "tests/fuzz/regressions", kind(h)))
        if not inputs:
            print(f"{h}: no inputs", file=sys.stderr)
            bad += 1
            continue
        # libFuzzer runs each file given on the command line once
        r = subprocess.run([os.path.join(bindir, h), "-timeout=60"] + inputs,
                           stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
        status = "ok" if r.returncode == 0 else f"FAILED (exit {r.returncode})"
        print(f"{h}: {len(inputs)} inputs replayed: {status}")
        if r.returncode != 0:
            print(r.stdout[-4000:])
            bad += 1
    return bad


def check_seeds(bindir, log):
    with tempfile.TemporaryDirectory() as tmp:
        env = dict(os.environ, ASAN_OPTIONS="detect_leaks=0")
        subprocess.run([os.path.join(bindir, "fuzz-seeds"), log, tmp], check=True, env=env)
        bad = 0
        for k in ("lcm", "assembly", "step"):
            a, b = os.path.join(tmp, k), os.path.join(ROOT, "tests/fuzz/corpus", k)
            na, nb = sorted(os.listdir(a)), sorted(os.listdir(b))
            same = na == nb and all(filecmp.cmp(os.path.join(a, f), os.path.join(b, f), shallow=False) for f in na)
            print(f"{k}: {len(na)} seeds written, {len(nb)} committed: {'same' if same else 'DIFFERENT'}")
            bad += 0 if same else 1
        if bad:
            print("regenerate: build/fuzz/tests/fuzz/fuzz-seeds examples/data/kitti_0001/0001_0-149.lcmlog tests/fuzz/corpus")
        return bad


def run(bindir, h, args):
    work = os.path.join(args.work, kind(h))
    found = os.path.join(args.work, kind(h) + "-findings")
    os.makedirs(work, exist_ok=True)
    os.makedirs(found, exist_ok=True)
    before = set(os.listdir(found))
    cmd = [os.path.join(bindir, h), f"-seed={args.seed}", "-print_final_stats=1", "-timeout=20",
           "-rss_limit_mb=2560", f"-artifact_prefix={found}/", "-print_pcs=0"]
    if args.runs:
        cmd.append(f"-runs={args.runs}")
    if args.time:
        cmd.append(f"-max_total_time={args.time}")
    cmd += [work, os.path.join(ROOT, "tests/fuzz/corpus", kind(h))]
    t0 = time.time()
    last = 0.0
    stats = {"harness": h}
    p = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True, errors="replace")
    tail = []
    for line in p.stderr:
        tail = (tail + [line])[-60:]
        m = re.match(r"^#(\d+)\s+(\w+)\s+cov: (\d+) ft: (\d+) corp: (\d+)/", line)
        if m:
            stats.update(execs=int(m[1]), cov=int(m[3]), ft=int(m[4]), corpus=int(m[5]))
            if time.time() - last > args.progress:
                last = time.time()
                print(f"  {h}: {int(m[1]):>11,} execs  cov {m[3]}  ft {m[4]}  corpus {m[5]}  "
                      f"{time.time() - t0:6.0f} s", flush=True)
        m = re.match(r"^stat::(\w+):\s+(\d+)", line)
        if m:
            stats[m[1]] = int(m[2])
    p.wait()
    stats["seconds"] = round(time.time() - t0, 1)
    if "number_of_executed_units" in stats:
        stats["execs"] = stats["number_of_executed_units"]
    new = sorted(f for f in set(os.listdir(found)) - before if FINDING.match(f))
    stats["findings"] = [os.path.join(found, f) for f in new]
    stats["exit"] = p.returncode
    stats["interrupted"] = p.returncode == 72 and not new  # libFuzzer's exit code after SIGINT
    if p.returncode != 0 and not new and not stats["interrupted"]:
        stats["findings"].append(f"exit {p.returncode}")
    if stats["findings"]:
        sys.stdout.write("".join(tail[-25:]))
    return stats


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--bin", required=True, help="folder of the harness binaries (build/fuzz/tests/fuzz)")
    ap.add_argument("--harness", action="append", choices=HARNESSES, help="default: all")
    ap.add_argument("--runs", type=int, default=0, help="executions per harness")
    ap.add_argument("--time", type=int, default=0, help="seconds per harness")
    ap.add_argument("--seed", type=int, default=0, help="libFuzzer's random seed (0: from the clock)")
    ap.add_argument("--work", default=os.path.join(ROOT, "build/fuzz-work"))
    ap.add_argument("--progress", type=float, default=60.0, help="seconds between progress lines")
    ap.add_argument("--json", help="also write the figures here")
    ap.add_argument("--replay-only", action="store_true")
    ap.add_argument("--check-seeds", metavar="LOG")
    args = ap.parse_args()
    hs = args.harness or HARNESSES
    if args.replay_only:
        return 1 if replay(args.bin, hs) else 0
    if args.check_seeds:
        return 1 if check_seeds(args.bin, args.check_seeds) else 0
    if not args.runs and not args.time:
        ap.error("give --runs or --time (or --replay-only)")
    if replay(args.bin, hs):
        return 1
    rows = [run(args.bin, h, args) for h in hs]
    print(f"\n| harness | executions | seconds | exec/s | edges (cov) | features (ft) | corpus | findings |")
    # (a run stopped with SIGINT keeps its figures: libFuzzer prints them and exits 72)
    print("|---|---:|---:|---:|---:|---:|---:|---|")
    for r in rows:
        eps = r.get("average_exec_per_sec", int(r.get("execs", 0) / max(r["seconds"], 1e-9)))
        print(f"| {r['harness']} | {r.get('execs', 0):,} | {r['seconds']:.0f} | {eps:,} | {r.get('cov', 0)} | "
              f"{r.get('ft', 0)} | {r.get('corpus', 0)} | {len(r['findings']) or 'none'} |")
        for f in r["findings"]:
            print(f"    finding: {f}")
    if args.json:
        with open(args.json, "w") as f:
            json.dump(rows, f, indent=1)
    return 1 if any(r["findings"] for r in rows) else 0


if __name__ == "__main__":
    sys.exit(main())
