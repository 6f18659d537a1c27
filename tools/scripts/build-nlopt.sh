#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Builds a static NLopt (Debian 12's source package, 2.7.1) per target and
# derives libnlopt_good.a from it: the same objects with their allocator
# symbols renamed, so that NLopt's malloc / calloc / realloc / free land in
# the caller's fixed arena (lib/refine/nlopt_arena.c) and nothing else in the
# process is affected (no link-wide --wrap=malloc).
#
#   tools/scripts/build-nlopt.sh [host|aarch64|armhf|all]      (default: all)
#
# Output per target, under build/nlopt-<target>/:
#   include/nlopt.h  lib/libnlopt.a (stock)  lib/libnlopt_good.a (renamed)
#   logs/            configure / build / install / nm logs
# Idempotent: what is done (stamped with this script's hash) is skipped, and
# a second run only re-checks libnlopt_good.a with the target's nm.
# Output is quiet: logs go to files and are shown only when a step fails.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
self="$here/tools/scripts/$(basename "${BASH_SOURCE[0]}")"
log() { printf '[build-nlopt] %s\n' "$*"; }
die() { log "FAILED: $*"; exit 1; }

NLOPT_UPSTREAM=2.7.1
src_root="$here/build/nlopt-src"
src_dir="$src_root/nlopt-$NLOPT_UPSTREAM"
# every allocator NLopt's objects may reference, renamed to good_nlopt_*
renames=(malloc calloc realloc free)

SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive

case "${1:-all}" in
  all) targets=(host aarch64 armhf) ;;
  host|aarch64|armhf) targets=("$1") ;;
  *) echo "usage: $0 [host|aarch64|armhf|all]" >&2; exit 2 ;;
esac
[ $# -le 1 ] || { echo "usage: $0 [host|aarch64|armhf|all]" >&2; exit 2; }

mkdir -p "$here/build"
# one run at a time (install-deps.sh and a manual run may overlap)
exec 9>"$here/build/.nlopt.lock"
flock 9
tmplog="$(mktemp)"
trap 'rm -f "$tmplog"' EXIT
# quiet LOG CMD...: runs CMD with its output in LOG, shown (tail) on failure
quiet() {
  local logf="$1"; shift
  if ! "$@" >"$logf" 2>&1; then
    tail -n 60 "$logf" >&2
    die "$* (full log: $logf)"
  fi
}

triple_of() {
  case "$1" in
    host) echo "" ;;
    aarch64) echo "aarch64-linux-gnu" ;;
    armhf) echo "arm-linux-gnueabihf" ;;
  esac
}

# ---------------------------------------------------------------- packages
missing() { # prints the packages of "$@" that are not installed (one dpkg-query)
  local have p
  have=" $(dpkg-query -W -f='${Package} ${Status}\n' "$@" 2>/dev/null \
    | awk '$NF == "installed" && $(NF-1) == "ok" {print $1}' | tr '\n' ' ') "
  for p in "$@"; do
    [[ "$have" == *" $p "* ]] || echo "$p"
  done
}
updated=0
apt_update() {
  if [ "$updated" -eq 0 ]; then
    log "apt-get update"
    quiet "$tmplog" $SUDO apt-get update
    updated=1
  fi
}

pkgs=(build-essential cmake ninja-build)
for t in "${targets[@]}"; do
  tr="$(triple_of "$t")"
  # NLopt's CMake project enables C and C++, so the cross g++ is needed too
  [ -z "$tr" ] || pkgs+=("gcc-$tr" "g++-$tr" "binutils-$tr")
done
[ -f "$src_dir/CMakeLists.txt" ] || pkgs+=(dpkg-dev) # apt-get source runs dpkg-source
need=($(missing "${pkgs[@]}"))
if [ "${#need[@]}" -gt 0 ]; then
  apt_update
  log "installing: ${need[*]}"
  quiet "$tmplog" $SUDO apt-get install -y --no-install-recommends "${need[@]}"
fi

# ------------------------------------------------------------------ source
get_source() {
  [ -f "$src_dir/CMakeLists.txt" ] && return 0
  # a deb-src entry for bookworm, added once (a separate deb822 file)
  local srcfile=/etc/apt/sources.list.d/good-deb-src.sources
  if ! apt-cache showsrc nlopt 2>/dev/null | grep -q '^Package: nlopt'; then
    if [ ! -f "$srcfile" ]; then
      local uri
      uri="$(sed -n 's/^URIs:[[:space:]]*//p' /etc/apt/sources.list.d/debian.sources 2>/dev/null | head -n 1)"
      [ -n "$uri" ] || uri="http://deb.debian.org/debian"
      log "adding a deb-src entry: $srcfile ($uri bookworm)"
      printf 'Types: deb-src\nURIs: %s\nSuites: bookworm\nComponents: main\nSigned-By: /usr/share/keyrings/debian-archive-keyring.gpg\n' \
        "$uri" | $SUDO tee "$srcfile" >/dev/null
    fi
    apt_update
  fi
  log "apt-get source nlopt -> $src_root"
  rm -rf "$src_root"
  mkdir -p "$src_root"
  # (as root apt downloads unsandboxed; the directory must be writable for _apt otherwise)
  chmod 755 "$src_root"
  ( cd "$src_root" && quiet "$src_root/apt-get-source.log" apt-get source nlopt )
  [ -f "$src_dir/CMakeLists.txt" ] \
    || die "apt-get source did not give nlopt-$NLOPT_UPSTREAM (found: $(ls "$src_root" | tr '\n' ' '))"
}
get_source

# The recipe: what the stamps hash (this script + the unpacked source's dsc).
recipe_hash="$(cat "$self" "$src_root"/*.dsc 2>/dev/null | sha256sum | cut -c1-16)"

# ------------------------------------------------------------------- check
# check_good ARCHIVE NM LOG: no undefined heap function may remain
check_good() {
  local lib="$1" nm="$2" logf="$3" bad
  "$nm" -u -A "$lib" >"$logf" 2>&1 || { cat "$logf" >&2; die "$nm -u $lib"; }
  # C allocators, the libc functions that return heap memory, C++ new / delete
  bad="$(awk '{print $NF}' "$logf" | grep -E \
    '^(malloc|calloc|realloc|reallocarray|free|cfree|posix_memalign|aligned_alloc|memalign|valloc|pvalloc|strdup|strndup|wcsdup|asprintf|vasprintf|open_memstream|open_wmemstream|getline|getdelim|realpath|tempnam|_Zn[wa].*|_Zd[la].*|__cxa_allocate_exception|__libc_(malloc|calloc|realloc|free|memalign)|__strdup|__strndup)(@.*)?$' \
    | sort -u | tr '\n' ' ' || true)"
  if [ -n "$bad" ]; then
    grep -E "[[:space:]]($(echo "$bad" | sed 's/ $//; s/ /|/g'))(@.*)?$" "$logf" >&2 || true
    die "$lib still references heap functions: $bad"
  fi
  # and the renamed ones must be there (else the rename silently did nothing)
  local s
  for s in "${renames[@]}"; do
    grep -qE "[[:space:]]good_nlopt_$s\$" "$logf" || die "$lib: no reference to good_nlopt_$s"
  done
}

# ------------------------------------------------------------------- build
build_target() {
  local t="$1" tr prefix bdir logs stamp tp=""
  tr="$(triple_of "$t")"
  [ -z "$tr" ] || tp="$tr-"
  prefix="$here/build/nlopt-$t"
  bdir="$prefix/cmake-build"
  logs="$prefix/logs"
  stamp="$prefix/.good-stamp"
  local objcopy="${tp}objcopy" nm="${tp}nm"
  command -v "${tp}gcc" >/dev/null || die "${tp}gcc not found"

  if [ -f "$stamp" ] && [ "$(cat "$stamp")" = "$recipe_hash" ] \
     && [ -f "$prefix/lib/libnlopt_good.a" ] && [ -f "$prefix/include/nlopt.h" ]; then
    check_good "$prefix/lib/libnlopt_good.a" "$nm" "$logs/nm-undefined.log"
    log "$t: up to date ($prefix/lib/libnlopt_good.a)"
    return 0
  fi

  local t0=$SECONDS
  rm -rf "$prefix"
  mkdir -p "$logs"
  local args=(-G Ninja -S "$src_dir" -B "$bdir"
    -DCMAKE_BUILD_TYPE=Release
    -DCMAKE_INSTALL_PREFIX="$prefix"
    -DCMAKE_INSTALL_LIBDIR=lib
    -DCMAKE_POSITION_INDEPENDENT_CODE=ON
    -DCMAKE_C_FLAGS="-ffunction-sections -fdata-sections"
    -DCMAKE_CXX_FLAGS="-ffunction-sections -fdata-sections"
    -DBUILD_SHARED_LIBS=OFF
    -DNLOPT_PYTHON=OFF -DNLOPT_OCTAVE=OFF -DNLOPT_MATLAB=OFF -DNLOPT_GUILE=OFF
    -DNLOPT_SWIG=OFF -DNLOPT_CXX=OFF -DNLOPT_FORTRAN=OFF -DNLOPT_TESTS=OFF)
  if [ -n "$tr" ]; then
    local proc=aarch64
    [ "$t" = armhf ] && proc=armv7
    args+=(-DCMAKE_SYSTEM_NAME=Linux -DCMAKE_SYSTEM_PROCESSOR="$proc"
      -DCMAKE_C_COMPILER="$tr-gcc" -DCMAKE_CXX_COMPILER="$tr-g++"
      -DCMAKE_AR="$(command -v "$tr-ar")" -DCMAKE_RANLIB="$(command -v "$tr-ranlib")"
      -DCMAKE_FIND_ROOT_PATH="/usr/$tr"
      -DCMAKE_FIND_ROOT_PATH_MODE_PROGRAM=NEVER
      -DCMAKE_FIND_ROOT_PATH_MODE_LIBRARY=ONLY
      -DCMAKE_FIND_ROOT_PATH_MODE_INCLUDE=ONLY
      -DCMAKE_FIND_ROOT_PATH_MODE_PACKAGE=ONLY)
  fi
  quiet "$logs/configure.log" cmake "${args[@]}"
  quiet "$logs/build.log" cmake --build "$bdir"
  quiet "$logs/install.log" cmake --install "$bdir"
  [ -f "$prefix/lib/libnlopt.a" ] || die "$t: no $prefix/lib/libnlopt.a after install"

  local redef=() s
  for s in "${renames[@]}"; do redef+=(--redefine-sym "$s=good_nlopt_$s"); done
  quiet "$logs/objcopy.log" "$objcopy" "${redef[@]}" "$prefix/lib/libnlopt.a" "$prefix/lib/libnlopt_good.a.tmp"
  check_good "$prefix/lib/libnlopt_good.a.tmp" "$nm" "$logs/nm-undefined.log"
  mv "$prefix/lib/libnlopt_good.a.tmp" "$prefix/lib/libnlopt_good.a"
  rm -rf "$bdir"
  echo "$recipe_hash" >"$stamp"
  log "$t: built $prefix/lib/libnlopt_good.a in $((SECONDS - t0)) s"
}

for t in "${targets[@]}"; do
  build_target "$t"
done
