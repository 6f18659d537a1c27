#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# A fresh copy of the sources configures and builds the whole library with nothing run before it but
# the distribution's package install (tools/scripts/install-deps.sh: Debian's packages, and NLopt's
# source package unpacked into /usr/local/src/nlopt-2.7.1), with no preset and CMake's default generator:
#   host     cmake -S COPY -B B                                   (no toolchain file)
#   aarch64  cmake -S COPY -B B -DCMAKE_TOOLCHAIN_FILE=plain.cmake  (written here: the system name and
#            processor, the two compilers and CMAKE_SYSROOT "/": on Debian multiarch the target's
#            libraries are in / itself, /usr/lib/aarch64-linux-gnu, as the cross gcc's --with-sysroot=/
#            says). LCM is then off by default (cross-compiling with pkg-config not pointed at the
#            target: liblcm-dev is not multi-arch, pkg-config would give the build machine's lcm.pc)
# Both with tests, tools and examples off (the library alone: the tests need the clone's .venv).
# Checks: every stage library is built, for the right machine (readelf); libgood_nlopt.a defines
# only good_nl_* symbols (the toolchain's nm); no library references an unprefixed nlopt_* symbol and
# libgood_refine.a calls good_nl_nlopt_optimize; the NLopt build used the toolchain's nm and objcopy.
#   check_fresh_build.sh SOURCE_DIR [host|aarch64]...   (default: both)
# The copy is the working tree as git sees it: tracked files and untracked ones that are not ignored.
# Skips (77) where SOURCE_DIR is not a git work tree or the aarch64 cross gcc is missing; fails there
# instead where GOOD_NO_SKIP is set (.ci/run).
set -euo pipefail
src="$(cd "$1" && pwd)"; shift
skip() { if [ -n "${GOOD_NO_SKIP:-}" ]; then echo "FAIL (GOOD_NO_SKIP): $*"; exit 1; fi; echo "SKIPPED: $*"; exit 77; }
git -C "$src" rev-parse --is-inside-work-tree >/dev/null 2>&1 || skip "$src is not a git work tree"
cfgs=("$@")
[ "${#cfgs[@]}" -gt 0 ] || cfgs=(host aarch64)
for c in "${cfgs[@]}"; do
  [ "$c" != aarch64 ] || command -v aarch64-linux-gnu-gcc >/dev/null || skip "no aarch64-linux-gnu-gcc (tools/scripts/install-deps.sh)"
done
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
jobs="$(nproc)"
fail=0
say() { printf '[fresh-build] %s\n' "$*"; }
bad() { say "FAILED: $*"; fail=1; }

# the copy: ls-files + the working tree (git archive would miss uncommitted work)
mkdir -p "$tmp/src"
git -C "$src" ls-files -z --cached --others --exclude-standard \
  | (cd "$src" && while IFS= read -r -d '' f; do [ -e "$f" ] && printf '%s\0' "$f"; done) \
  | (cd "$src" && tar --null -T - -cf -) | tar -xf - -C "$tmp/src"
say "copied $(find "$tmp/src" -type f | wc -l) files (no build/, no .venv)"

cat >"$tmp/aarch64-plain.cmake" <<'EOF'
# a plain toolchain file: the compilers and a sysroot, nothing else
set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_SYSTEM_PROCESSOR aarch64)
set(CMAKE_C_COMPILER aarch64-linux-gnu-gcc)
set(CMAKE_CXX_COMPILER aarch64-linux-gnu-g++)
set(CMAKE_SYSROOT /)
EOF

for cfg in "${cfgs[@]}"; do
  b="$tmp/b-$cfg"
  args=(-S "$tmp/src" -B "$b" -DGOOD_BUILD_TESTS=OFF -DGOOD_BUILD_TOOLS=OFF -DGOOD_BUILD_EXAMPLES=OFF)
  case "$cfg" in
    host) machine="X86-64"; nm=nm ;;
    aarch64) machine="AArch64"; nm=aarch64-linux-gnu-nm
             args+=(-DCMAKE_TOOLCHAIN_FILE="$tmp/aarch64-plain.cmake") ;;
    *) echo "usage: check_fresh_build.sh SOURCE_DIR [host|aarch64]..." >&2; exit 2 ;;
  esac
  # undefined ARCHIVE: the names ARCHIVE's members reference and do not define (nm -P: "name U")
  undefined() { "$nm" -P -u "$1" | awk 'NF >= 2 && $2 ~ /^[Uwv]$/ {print $1}' | sort -u; }
  t0=$SECONDS
  say "$cfg: cmake ${args[*]#-S }"
  if ! cmake "${args[@]}" >"$tmp/$cfg.configure.log" 2>&1; then
    tail -n 40 "$tmp/$cfg.configure.log"; bad "$cfg: configure"; continue
  fi
  lcm="$(sed -n 's/^GOOD_WITH_LCM:BOOL=//p' "$b/CMakeCache.txt")"
  if ! cmake --build "$b" -j "$jobs" >"$tmp/$cfg.build.log" 2>&1; then
    tail -n 40 "$tmp/$cfg.build.log"; bad "$cfg: build"; continue
  fi
  say "$cfg: configured and built in $((SECONDS - t0)) s"
  # the stage libraries (and the LCM binding where LCM is on)
  libs=(core match ground track can refine add fuser)
  if [ "$cfg" = aarch64 ]; then
    [ "$lcm" = OFF ] || bad "$cfg: GOOD_WITH_LCM is '$lcm' with a plain toolchain file (the host's LCM)"
    grep -q "GOOD_WITH_LCM defaults to OFF" "$tmp/$cfg.configure.log" || bad "$cfg: no message about LCM"
  else
    [ "$lcm" = ON ] || bad "$cfg: GOOD_WITH_LCM is '$lcm' natively"
    libs+=(lcm)
  fi
  for l in "${libs[@]}"; do
    a="$(find "$b/lib" -name "libgood_$l.a" | head -n 1)"
    if [ -z "$a" ]; then bad "$cfg: no libgood_$l.a"; continue; fi
    m="$(readelf -h "$a" | sed -n 's/^ *Machine: *//p' | sort -u | tr '\n' ' ')"
    case "$m" in *"$machine"*) ;; *) bad "$cfg: libgood_$l.a is for '$m', not $machine" ;; esac
    u="$(undefined "$a" | grep -E '^nlopt_' | head -n 3 | tr '\n' ' ' || true)"
    [ -z "$u" ] || bad "$cfg: libgood_$l.a references unprefixed NLopt symbols: $u"
  done
  nl="$b/nlopt/lib/libgood_nlopt.a"
  if [ ! -f "$nl" ]; then bad "$cfg: no $nl"; continue; fi
  defs="$("$nm" -P -g --defined-only "$nl" | awk 'NF >= 2 && $2 ~ /^[A-Za-z]$/ {print $1}' | sort -u)"
  n_def="$(grep -c . <<<"$defs")"
  unpref="$(grep -v '^good_nl_' <<<"$defs" | head -n 5 | tr '\n' ' ' || true)"
  [ -z "$unpref" ] || bad "$cfg: libgood_nlopt.a defines unprefixed symbols: $unpref"
  undefined "$b/lib/libgood_refine.a" | grep -qx 'good_nl_nlopt_optimize' \
    || bad "$cfg: libgood_refine.a does not call good_nl_nlopt_optimize"
  m="$(readelf -h "$nl" | sed -n 's/^ *Machine: *//p' | sort -u | tr '\n' ' ')"
  case "$m" in *"$machine"*) ;; *) bad "$cfg: libgood_nlopt.a is for '$m', not $machine" ;; esac
  # the rename ran with the toolchain's nm and objcopy (CMake's CMAKE_NM / CMAKE_OBJCOPY)
  for tool in NM OBJCOPY; do
    v="$(sed -n "s/^CMAKE_$tool:[A-Z]*=//p" "$b/CMakeCache.txt")"
    if [ "$cfg" = aarch64 ]; then
      case "$v" in */aarch64-linux-gnu-*) ;; *) bad "$cfg: CMAKE_$tool is '$v', not the toolchain's" ;; esac
    fi
    grep -rqs -- "-D$tool=$v" "$b/CMakeFiles" || bad "$cfg: the NLopt rename does not run $v"
  done
  say "$cfg: ${#libs[@]} stage libraries for $machine; libgood_nlopt.a: $n_def symbols, all good_nl_*"
done
if [ "$fail" -ne 0 ]; then
  say "FAILED"
  exit 1
fi
say "ok: ${cfgs[*]}"
