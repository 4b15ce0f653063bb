#!/usr/bin/env bash
# Configures and builds rockcut in build/ (Release, -O3, OpenMP; portable flags).
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/deps.sh
cmake --preset release >/dev/null
cmake --build build -j"$(nproc)"
