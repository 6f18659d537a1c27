#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Installs the build into a temporary prefix, builds tests/consumer (a user's
# project: find_package(good), the quick start) against it and runs it.
#   check_install.sh BUILD_DIR SOURCE_DIR
set -euo pipefail
build="$1"; src="$2"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
cmake --install "$build" --prefix "$tmp/prefix" >/dev/null
cmake -S "$src/tests/consumer" -B "$tmp/build" -DCMAKE_PREFIX_PATH="$tmp/prefix" \
      -DQUICKSTART="$src/examples/quickstart.c" >/dev/null
cmake --build "$tmp/build" >/dev/null
"$tmp/build/consumer"
echo "installed package: $(cd "$tmp/prefix" && find . -name '*.a' | sort | tr '\n' ' ')"
