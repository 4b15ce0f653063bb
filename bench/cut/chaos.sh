#!/usr/bin/env bash
# How much of a cut's seed scatter is the fracture's own sensitivity (issue 4): each seed's
# default cut is repeated with the pick's start moved by k nanometres (k = 0 .. K-1), the
# same specimen, bonds and settling. A result that changes as much under a 1 nm shift as
# from seed to seed cannot be paired between two scenes on one specimen; only ensemble
# means compare. Prints, per result, the pooled sd within a specimen (the 1 nm shifts) and
# the sd over all cuts.
# Usage: bench/cut/chaos.sh OUTDIR [seeds] [shifts] [jobs] [extra --set args...]
#   (after tools/build.sh; each job runs one thread)
set -euo pipefail
cd "$(dirname "$0")/../.."
out="${1:-out/chaos}"; seeds="${2:-4}"; shifts="${3:-6}"; jobs="${4:-2}"
shift $(( $# < 4 ? $# : 4 ))
bin="${ROCKCUT:-./build/rockcut}"
mkdir -p "$out"
export out bin
export EXTRA="$*"
one() {  # "seed k": the pick starts 0.05 mm + k nm from the block
  local s=${1% *} k=${1#* }
  [ -f "$out/s$s-k$k/summary.json" ] || "$bin" run scenes/cut.toml --out "$out/s$s-k$k" \
      --quiet --threads 1 --set seed="$s" --set pick.start_gap_mm="$(printf '0.05%04d' "$k")" \
      --set output.movie_every_mm=0 --set output.results_h5=false --set output.maps_at_mm=[2.0] $EXTRA
}
export -f one
for s in $(seq 1 "$seeds"); do for k in $(seq 0 $((shifts - 1))); do echo "$s $k"; done; done |
  xargs -P "$jobs" -I{} bash -c 'one "{}"'
/usr/bin/python3 - "$out" "$seeds" "$shifts" <<'PY'
import json, statistics as st, sys
out, n, m = sys.argv[1], int(sys.argv[2]), int(sys.argv[3])
keys = [("peak F_c kN/m", lambda s: s["peak_cutting_force_N"] / 1e3),
        ("cracks", lambda s: s["cracks"]["tensile"] + s["cracks"]["shear"]),
        ("crushing zone mm2", lambda s: s["crushing_zone_area_mm2"]),
        ("crushed area mm2", lambda s: s["crushed_area_mm2"]),
        ("radial cracks", lambda s: s["radial_cracks"]),
        ("outlined chip mm", lambda s: s.get("outlined_chip_length_mm") or 0.0),
        ("detached chip mm", lambda s: s.get("main_chip_length_mm") or 0.0)]
runs = {(s, k): json.load(open("%s/s%d-k%d/summary.json" % (out, s, k)))
        for s in range(1, n + 1) for k in range(m)}
print("| seed | " + " | ".join("%s: mean +- sd over the shifts" % k for k, _ in keys) + " |")
print("|" + "---|" * (len(keys) + 1))
for s in range(1, n + 1):
    cells = []
    for _, f in keys:
        v = [f(runs[(s, k)]) for k in range(m)]
        cells.append("%.4g +- %.2g" % (st.mean(v), st.stdev(v) if m > 1 else 0.0))
    print("| %d | %s |" % (s, " | ".join(cells)))
print("\n| result | sd within a specimen (1 nm shifts, pooled) | sd over all %d cuts | within / all |" % (n * m))
print("|---|---|---|---|")
for name, f in keys:
    within = st.mean([st.variance([f(runs[(s, k)]) for k in range(m)]) for s in range(1, n + 1)]) ** 0.5
    total = st.stdev([f(r) for r in runs.values()])
    print("| %s | %.3g | %.3g | %.2f |" % (name, within, total, within / total if total else float("nan")))
PY
