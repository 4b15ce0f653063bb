#!/usr/bin/env bash
# Block-size check of the cut (issue 4): a block against the block enlarged by half, on
# the SAME packing and bond strengths (the smaller block, "default" in the output, is
# carved out of the large one at the entry face and the top), so that each seed gives a
# paired difference caused by the boundary alone. The sizes are W x H = 60 x 35 mm (the
# default block until 2026-12-16) and BW x BH = 90 x 52.5 mm unless set in the environment.
# Usage: bench/cut/block_size.sh OUTDIR [seeds] [jobs] [extra --set args...]
#   (after tools/build.sh; each job runs one thread). PACK_W=100 PACK_H=60 packs a
#   block larger than both and carves both out of it, so that both have carved faces.
set -euo pipefail
cd "$(dirname "$0")/../.."
out="${1:-out/block_size}"; seeds="${2:-5}"; jobs="${3:-2}"
shift $(( $# < 3 ? $# : 3 ))
mkdir -p "$out"
W="${W:-60}"; H="${H:-35}"; BW="${BW:-90}"; BH="${BH:-52.5}"
PW="${PACK_W:-$BW}"; PH="${PACK_H:-$BH}"
export out W H BW BH PW PH
export EXTRA="$*"
pair() {  # seed: the large block first (it writes the packing), then the carved one
  local s=$1 common
  common="--quiet --threads 1 --set seed=$s --set output.movie_every_mm=0 --set output.results_h5=false
          --set output.maps_at_mm=[2.0] --set block.specimen_file=$out/packing-$s.txt $EXTRA"
  [ -f "$out/large-$s/summary.json" ] || ./build/rockcut run scenes/cut.toml --out "$out/large-$s" \
      $common --set block.width_mm=$BW --set block.height_mm=$BH \
      --set block.carve_from_width_mm=$PW --set block.carve_from_height_mm=$PH
  [ -f "$out/default-$s/summary.json" ] || ./build/rockcut run scenes/cut.toml --out "$out/default-$s" \
      $common --set block.width_mm=$W --set block.height_mm=$H \
      --set block.carve_from_width_mm=$PW --set block.carve_from_height_mm=$PH
}
export -f pair
seq 1 "$seeds" | xargs -P "$jobs" -I{} bash -c 'pair {}'
/usr/bin/python3 - "$out" "$seeds" <<'PY'
import json, statistics as st, sys
out, n = sys.argv[1], int(sys.argv[2])
keys = [("peak F_c kN/m", lambda s: s["peak_cutting_force_N"] / 1e3),
        ("cracks", lambda s: s["cracks"]["tensile"] + s["cracks"]["shear"]),
        ("outlined chip mm", lambda s: s.get("outlined_chip_length_mm") or 0.0),
        ("main chip mm", lambda s: s.get("main_chip_length_mm") or 0.0)]
print("| seed | discs default / large | " + " | ".join("%s default / large" % k for k, _ in keys) + " | wall s |")
print("|" + "---|" * (len(keys) + 3))
diffs = {k: [] for k, _ in keys}
for seed in range(1, n + 1):
    a = json.load(open("%s/default-%d/summary.json" % (out, seed)))
    b = json.load(open("%s/large-%d/summary.json" % (out, seed)))
    cells = []
    for k, f in keys:
        va, vb = f(a), f(b)
        cells.append("%.1f / %.1f" % (va, vb))
        if va: diffs[k].append((vb - va) / va * 100)
    print("| %d | %d / %d | %s | %.1f / %.1f |" % (seed, a["discs"], b["discs"], " | ".join(cells),
                                                  a["wall_time_s"], b["wall_time_s"]))
print()
# Per seed the two cuts diverge (brittle fracture is chaotic), so the means of each
# block and the paired differences are both shown, each with its standard error.
print("| quantity | default mean ± SE | large mean ± SE | change of the means (%) ± SE | paired change mean (%) ± SE |")
print("|---|---|---|---|---|")
for k, f in keys:
    va = [f(json.load(open("%s/default-%d/summary.json" % (out, s)))) for s in range(1, n + 1)]
    vb = [f(json.load(open("%s/large-%d/summary.json" % (out, s)))) for s in range(1, n + 1)]
    ma, mb = st.mean(va), st.mean(vb)
    sa, sb = st.stdev(va) / n ** 0.5, st.stdev(vb) / n ** 0.5
    dd = [b - a for a, b in zip(va, vb)]
    se_d = st.stdev(dd) / n ** 0.5
    d = diffs[k]
    print("| %s | %.1f ± %.1f | %.1f ± %.1f | %+.1f ± %.1f | %+.1f ± %.1f |" % (
        k, ma, sa, mb, sb, (mb - ma) / ma * 100, se_d / ma * 100, st.mean(d), st.stdev(d) / len(d) ** 0.5))
PY
