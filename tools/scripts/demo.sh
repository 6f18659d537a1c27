#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# The README's main job: installs what is missing, builds the release
# configuration, runs the geometry benchmark on its bundled default (10^6
# seeded random box pairs: this kernel vs Boost.Geometry vs Shapely) and, when
# ../shared/data is beside the clone, the fusion on KITTI tracking sequence 0001
# (baseline vs fused AP table, and a PNG of frame 10 in build/demo/).
# Extra arguments go to tools/bench/bench_iou.py (e.g. --pairs 100000).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
cd "$here"
bash tools/scripts/install-deps.sh
cmake --preset host-release >/dev/null
cmake --build --preset host-release -j "$(nproc)"
.venv/bin/python tools/bench/bench_iou.py build/host-release/tools/good-bench-iou "$@"

data="$here/../shared/data/kitti_tracking"
if [ ! -d "$data" ]; then
  echo "demo: $data not found: the KITTI part of the demo is skipped"
  exit 0
fi
out="$here/build/demo"
mkdir -p "$out/baseline" "$out/fused"
echo
echo "[demo] fusion on KITTI tracking 0001 (PointRCNN + RRC)"
k=build/host-release/tools/good-kitti
$k --root "$data" --seq 0001 --det3d pointrcnn --det2d rrc --out "$out/baseline/0001.txt" --baseline --quiet
$k --root "$data" --seq 0001 --det3d pointrcnn --det2d rrc --out "$out/fused/0001.txt" \
   --objects "$out/fused/0001.obj" --stats "$out/fused/0001.stats"
for r in baseline fused; do
  echo "--- $r"
  .venv/bin/python tools/eval/kitti_eval.py --root "$data" --results "$out/$r" --seqs 0001 | grep -E "^\| (class|Car|Pedestrian) \| "
done
.venv/bin/python tools/eval/plot_kitti.py --root "$data" --seq 0001 --frame 10 --fused "$out/fused/0001.txt" \
  --objects "$out/fused/0001.obj" --baseline "$out/baseline/0001.txt" --min-score 0.5 --out "$out/0001_000010.png"
