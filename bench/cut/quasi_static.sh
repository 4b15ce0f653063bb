#!/usr/bin/env bash
# Quasi-static check of the cut (issue 4): peak force, crack count and chip length
# against pick speed, with the run time of each, on seed 1 in a 60 x 35 mm block (the
# default seed and block when it was measured; block size: bench/cut/block_size.sh).
# Usage: bench/cut/quasi_static.sh OUTDIR [threads]   (after tools/build.sh)
set -euo pipefail
cd "$(dirname "$0")/../.."
out="${1:-out/quasi_static}"; threads="${2:-2}"
mkdir -p "$out"
common=(--quiet --threads "$threads" --set seed=1 --set block.width_mm=60 --set block.height_mm=35 --set output.movie_every_mm=0 --set output.results_h5=false
        --set "output.maps_at_mm=[2.0]" --set block.specimen_file="$out/specimen-seed1.txt")
run() {  # name, extra --set arguments...
  local name=$1; shift
  [ -f "$out/$name/summary.json" ] || ./build/rockcut run scenes/cut.toml --out "$out/$name" "${common[@]}" "$@"
}
for v in 2.0 1.0 0.5 0.25; do run "speed-$v" --set pick.speed_m_s=$v; done
/usr/bin/python3 - "$out" <<'PY'
import json, os, sys
out = sys.argv[1]
rows = []
for name in sorted(os.listdir(out)):
    f = os.path.join(out, name, "summary.json")
    if not os.path.isfile(f): continue
    s = json.load(open(f))
    rows.append((name, s["pick"]["speed_m_s"], s["discs"], s["peak_cutting_force_N"] / 1e3,
                 s["cracks"]["tensile"] + s["cracks"]["shear"], s.get("main_chip_length_mm") or 0.0,
                 s.get("outlined_chip_length_mm") or 0.0,
                 s["steps"], s["wall_time_s"]))
hdr = "| run | speed m/s | discs | peak F_c kN/m | cracks | main chip mm | outlined chip mm | steps | wall s |"
print(hdr); print("|" + "---|" * 9)
for r in rows:
    print("| %s | %.3g | %d | %.1f | %d | %.1f | %.1f | %d | %.1f |" % r)
PY
