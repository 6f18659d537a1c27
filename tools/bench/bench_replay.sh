#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Throughput of good-replay (frames per second, one core) on the KITTI tracking
# development sequences, and the share of its time in read / decode / fusion /
# track / encode+write. Logs without points (every dev sequence), then
# sequence 0001 frames 0-30 with the full scans (about 117k points each).
#   tools/bench/bench_replay.sh [BUILD_DIR (default build/host-release)] [extra good-replay flags]
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
bin="${1:-$here/build/host-release}"; shift || true
extra=("$@")
root="$here/../shared/data/kitti_tracking"
tmp="$(mktemp -d)"; trap 'rm -rf "$tmp"' EXIT
seqs=$(awk 'NF >= 4 {print $1}' "$root/seqmaps/dev.seqmap")
printf '| log | frames | events | MB | frames/s | read | decode | fusion | track | encode+write |\n|---|---|---|---|---|---|---|---|---|---|\n'
row() { # name log
  local out; out=$("$bin/tools/good-replay" "$2" "$tmp/out.lcmlog" ${extra[@]+"${extra[@]}"} 2>&1 >/dev/null | head -2)
  echo "$out" | awk -v name="$1" -v mb="$(du -m "$2" | cut -f1)" '
    NR == 1 { ev = $2; fr = $4; fps = $(NF - 1) }
    NR == 2 { for (i = 1; i <= NF; i++) { if ($i == "read") r = $(i+1); if ($i == "decode") d = $(i+1);
              if ($i == "fusion") f = $(i+1); if ($i == "track") t = $(i+1); if ($i == "encode+write") e = $(i+1) } }
    END { printf "| %s | %s | %s | %s | %s | %s | %s | %s | %s | %s |\n", name, fr, ev, mb, fps, r, d, f, t, e }'
}
for s in $seqs; do
  "$bin/tools/kitti2lcm" --root "$root" --seq "$s" --det3d pointrcnn --det2d rrc --no-points --out "$tmp/$s.lcmlog" 2>/dev/null
  row "$s, no points" "$tmp/$s.lcmlog"
done
"$bin/tools/kitti2lcm" --root "$root" --seq 0001 --det3d pointrcnn --det2d rrc --frames 0:30 --out "$tmp/pts.lcmlog" 2>/dev/null
row "0001 frames 0-30, full scans" "$tmp/pts.lcmlog"
