#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# The README's test command (and CI's, through .ci/run): installs what is
# missing, then builds and runs every test configuration:
#   minimal       bare-metal core with arm-none-eabi-gcc (compile + code size)
#   host-debug    unit + integration tests (incl. 10^6 pairs against Shapely, a fresh copy of the sources
#                 configured and built with no preset for the host and with a plain aarch64 toolchain file)
#   host-asan     the same under ASan + UBSan
#   host-notests  GOOD_BUILD_TESTS=OFF: the library, tools and examples build without the tests (build only)
#   host-shared   GOOD_SHARED=ON: libgood.so; the unit tests and the package tests (the consumer of
#                 libgood.so beside the system's NLopt, the installed package)
#   aarch64       cross-built, tests under qemu-user
#   armhf         cross-built (32-bit), tests under qemu-user
#   fuzz          clang, ASan + UBSan: the libFuzzer harnesses over their seeds and regressions, a brief
#                 fuzz run of each, and the static analysis (cppcheck, MISRA baseline, clang-tidy)
# Ends with one line "total: N passed, N failed, N skipped" (every configuration's tests; a skipped test
# is not a passed one, and the skipped ones are listed by name above that line). A test that needs
# ../shared/data skips without it, unless GOOD_NO_SKIP is set (.ci/run sets it): then it fails.
set -uo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
cd "$here"
bash tools/scripts/install-deps.sh || exit 1

jobs="$(nproc)"
total_pass=0
total_fail=0
failed_cfgs=()
skipped_names=()
step() { printf '\n==== %s ====\n' "$*"; }

run_cfg() { # run_cfg PRESET [test]
  local p="$1" out
  step "$p: configure + build"
  if ! cmake --preset "$p" >"build/$p.configure.log" 2>&1; then
    cat "build/$p.configure.log"; failed_cfgs+=("$p(configure)"); total_fail=$((total_fail + 1)); return
  fi
  if ! cmake --build --preset "$p" -j "$jobs"; then
    failed_cfgs+=("$p(build)"); total_fail=$((total_fail + 1)); return
  fi
  [ "${2:-}" = test ] || return 0
  step "$p: ctest"
  out="$(mktemp)"
  ctest --preset "$p" -j "$jobs" 2>&1 | tee "$out"
  # ctest's "N% tests passed" counts a skipped test (SKIP_RETURN_CODE, exit 77) as passed: the skips are
  # the "(Skipped)" rows of its "The following tests did not run:" list, counted apart here
  local line pass=0 fail=0 n skipped=()
  line="$(grep -E 'tests passed, [0-9]+ tests failed out of [0-9]+' "$out" | tail -1)"
  if [ -n "$line" ]; then
    fail="$(sed -E 's/.* ([0-9]+) tests failed out of ([0-9]+).*/\1/' <<<"$line")"
    n="$(sed -E 's/.* tests failed out of ([0-9]+).*/\1/' <<<"$line")"
    mapfile -t skipped < <(sed -nE 's/^[[:space:]]*[0-9]+ - ([^ ]+) \(Skipped\)[[:space:]]*$/\1/p' "$out")
    pass=$((n - fail - ${#skipped[@]}))
  else
    fail=1
  fi
  rm -f "$out"
  local s
  for s in ${skipped[@]+"${skipped[@]}"}; do skipped_names+=("$p/$s"); done
  total_pass=$((total_pass + pass))
  total_fail=$((total_fail + fail))
  [ "$fail" -eq 0 ] || failed_cfgs+=("$p")
}

mkdir -p build
start=$(date +%s)
run_cfg minimal
run_cfg host-debug test
run_cfg host-asan test
run_cfg host-notests
run_cfg host-shared test
run_cfg aarch64 test
run_cfg armhf test
run_cfg fuzz test
echo
echo "elapsed: $(( $(date +%s) - start )) s"
[ "${#failed_cfgs[@]}" -eq 0 ] || echo "failed configurations: ${failed_cfgs[*]}"
if [ "${#skipped_names[@]}" -gt 0 ]; then
  echo "skipped (${#skipped_names[@]}): ${skipped_names[*]}"
  [ -d "$here/../shared/data" ] || echo "(../shared/data is not beside the clone: the real-data tests skip)"
fi
echo "total: $total_pass passed, $total_fail failed, ${#skipped_names[@]} skipped"
[ "$total_fail" -eq 0 ]
