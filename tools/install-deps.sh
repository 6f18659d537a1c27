#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Installs what the build and the tests need on Debian 12 (run as root), and
# only what is missing: a second run does nothing but check.
#   host:   compilers, Eigen, NLopt, LCM, libccd, cmocka, can-utils, Boost (benchmark peer)
#   cross:  aarch64 / armhf gcc, qemu-user, arm64 libraries via multiarch,
#           arm-none-eabi gcc + newlib for the bare-metal `minimal` build,
#           Debian's arm64 LCM unpacked into build/sysroot-lcm-arm64 (not multi-arch)
#   python: a venv in .venv with the PyPI tools (shapely, numpy)
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$here"
log() { printf '[install-deps] %s\n' "$*"; }

SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive

host_pkgs=(build-essential cmake ninja-build pkg-config git python3 python3-venv python3-pip
  libeigen3-dev libnlopt-dev liblcm-dev liblcm-bin libglib2.0-dev libccd-dev libcmocka-dev
  can-utils libboost-dev
  gcc-aarch64-linux-gnu g++-aarch64-linux-gnu gcc-arm-linux-gnueabihf g++-arm-linux-gnueabihf
  qemu-user qemu-user-static gcc-arm-none-eabi libnewlib-arm-none-eabi binutils-arm-none-eabi)
arm64_pkgs=(libnlopt-dev:arm64 libccd-dev:arm64 libcmocka-dev:arm64 libglib2.0-dev:arm64)

missing() { # prints the packages of "$@" that are not installed
  local p
  for p in "$@"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || echo "$p"
  done
}

updated=0
apt_update() { if [ "$updated" -eq 0 ]; then log "apt-get update"; $SUDO apt-get update -qq; updated=1; fi; }

if ! dpkg --print-foreign-architectures | grep -qx arm64; then
  log "adding the arm64 architecture"
  $SUDO dpkg --add-architecture arm64
  updated=0
fi

need=( $(missing "${host_pkgs[@]}") )
if [ "${#need[@]}" -gt 0 ]; then
  apt_update
  log "installing: ${need[*]}"
  $SUDO apt-get install -y -qq --no-install-recommends "${need[@]}"
fi
need=( $(missing "${arm64_pkgs[@]}") )
if [ "${#need[@]}" -gt 0 ]; then
  apt_update
  log "installing: ${need[*]}"
  $SUDO apt-get install -y -qq --no-install-recommends "${need[@]}"
fi

# LCM for arm64: liblcm-dev is not multi-arch, so unpack it privately.
lcm_root="$here/build/sysroot-lcm-arm64"
if [ ! -f "$lcm_root/usr/lib/aarch64-linux-gnu/pkgconfig/lcm.pc" ]; then
  apt_update
  log "unpacking arm64 LCM into $lcm_root"
  tmp="$(mktemp -d)"
  ( cd "$tmp" && apt-get download liblcm-dev:arm64 liblcm1:arm64 >/dev/null )
  mkdir -p "$lcm_root"
  for deb in "$tmp"/*.deb; do dpkg-deb -x "$deb" "$lcm_root"; done
  sed -i "s|^prefix=.*|prefix=$lcm_root/usr|" "$lcm_root/usr/lib/aarch64-linux-gnu/pkgconfig/lcm.pc"
  rm -rf "$tmp"
fi

# Python tools in a project venv.
venv="$here/.venv"
if [ ! -x "$venv/bin/python" ]; then
  log "creating $venv"
  /usr/bin/python3 -m venv "$venv"
fi
if ! "$venv/bin/python" -c "import shapely, numpy" 2>/dev/null; then
  log "pip install -r tools/requirements.txt"
  "$venv/bin/pip" install -q -r "$here/tools/requirements.txt"
fi
log "ok"
