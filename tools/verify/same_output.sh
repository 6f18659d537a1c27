#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Byte-identical output of two builds: the check a refactor must pass ("no change in output").
#
#   tools/verify/same_output.sh REF_BUILD NEW_BUILD [DATA_DIR]
#
# REF_BUILD and NEW_BUILD are CMake build trees (host-release, say) of the two revisions; a reference
# build of another revision:  git worktree add /tmp/ref REV && cmake --preset host-release -S /tmp/ref
# (or any build folder of it). The binaries are found by name inside each tree, so a change of layout
# between the revisions does not matter.
# What is compared, every file byte for byte:
#   - good-replay over the bundled LCM log (examples/data/kitti_0001): the output log, the CAN log, and
#     lcm2kitti's KITTI results of the output log;
#   - good-kitti over every development sequence of DATA_DIR/kitti_tracking (default ../shared/data), for
#     PointRCNN + RRC with the defaults, --no-track and --baseline, and Point-GNN + RRC with the defaults:
#     the results, the --stats counters (timings left out) and the CAN log.
# Prints one line per comparison and "same: N of N"; exits 1 on the first difference's run end, 2 on usage.
set -uo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
if [ $# -lt 2 ] || [ $# -gt 3 ]; then
  sed -n '3,17p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//'
  exit 2
fi
ref="$1"; new="$2"; data="${3:-$here/../shared/data}"
find_bin() { find "$1" -name "$2" -type f -perm -u+x -not -path '*/CMakeFiles/*' | head -n 1; }
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
n=0; same=0
compare() { # compare LABEL FILE(relative to each side's folder)
  n=$((n + 1))
  if cmp -s "$work/ref/$2" "$work/new/$2"; then
    same=$((same + 1)); printf 'same      %s\n' "$1"
  else
    printf 'DIFFERENT %s (%s)\n' "$1" "$2"
  fi
}
# the counters without the timing lines (they differ from run to run)
strip_stats() { grep -v -E '(_us|_ms|time|seconds)' "$1" >"$1.cmp" || true; }

for side in ref new; do
  b="$ref"; [ "$side" = new ] && b="$new"
  mkdir -p "$work/$side"
  for t in good-kitti good-replay lcm2kitti; do
    p="$(find_bin "$b" "$t")"
    [ -n "$p" ] || { echo "no $t under $b"; exit 2; }
    printf -v "bin_${side}_${t//-/_}" '%s' "$p"
  done
done

log="$here/examples/data/kitti_0001/0001_0-149.lcmlog"
for side in ref new; do
  kitti="bin_${side}_good_kitti"; replay="bin_${side}_good_replay"; l2k="bin_${side}_lcm2kitti"
  d="$work/$side"
  "${!replay}" "$log" "$d/replay.lcmlog" --can-log "$d/replay.can" >"$d/replay.stdout" 2>&1 \
    || { echo "$side: good-replay failed:"; tail -5 "$d/replay.stdout"; exit 1; }
  "${!l2k}" "$d/replay.lcmlog" "$d/replay.txt" >/dev/null 2>&1 || { echo "$side: lcm2kitti failed"; exit 1; }
done
compare "replay: bundled log, output LCM log" replay.lcmlog
compare "replay: bundled log, CAN log" replay.can
compare "replay: bundled log, lcm2kitti results" replay.txt

root="$data/kitti_tracking"
if [ ! -f "$root/seqmaps/dev.seqmap" ]; then
  echo "SKIPPED: $root not found: only the bundled log was compared"
else
  seqs=$(awk 'NF {print $1}' "$root/seqmaps/dev.seqmap")
  runs=("pointrcnn:defaults:" "pointrcnn:no-track:--no-track" "pointrcnn:baseline:--baseline"
        "pointgnn:defaults:")
  for s in $seqs; do
    for r in "${runs[@]}"; do
      det="${r%%:*}"; rest="${r#*:}"; name="${rest%%:*}"; extra="${rest#*:}"
      for side in ref new; do
        kitti="bin_${side}_good_kitti"; d="$work/$side"; f="$s.$det.$name"
        # shellcheck disable=SC2086
        "${!kitti}" --root "$root" --seq "$s" --det3d "$det" --det2d rrc --out "$d/$f.txt" \
          --stats "$d/$f.stats" --can-log "$d/$f.can" $extra >/dev/null 2>&1 \
          || { echo "$side: good-kitti $s $det $name failed"; exit 1; }
        strip_stats "$d/$f.stats"
      done
      compare "kitti $s $det $name: results" "$f.txt"
      compare "kitti $s $det $name: counters" "$f.stats.cmp"
      compare "kitti $s $det $name: CAN log" "$f.can"
    done
  done
fi
echo "same: $same of $n"
[ "$same" -eq "$n" ]
