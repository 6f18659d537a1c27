#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# The README's main job: installs what is missing, builds the release
# configuration and runs the geometry benchmark on its bundled default
# (10^6 seeded random box pairs): this kernel vs Boost.Geometry vs Shapely.
# Extra arguments go to tools/bench_iou.py (e.g. --pairs 100000).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$here"
bash tools/install-deps.sh
cmake --preset host-release >/dev/null
cmake --build --preset host-release -j "$(nproc)"
.venv/bin/python tools/bench_iou.py build/host-release/tools/good-bench-iou "$@"
