#!/usr/bin/env bash
# The main job: installs what is missing, builds, and runs the default pick-cutting
# scene into out/cut (crack maps, movie, force plot, results.h5, summary.json).
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/build.sh
out="${1:-out/cut}"
./build/rockcut run scenes/cut.toml --out "$out"
echo "rockcut: results in $out (summary.json, history.csv, cracks.csv, *.png, crack_movie.mp4, results.h5)"
