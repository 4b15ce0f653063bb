#!/usr/bin/env bash
# How often the default cut shows the paper's three stages (issue 4), over a seed ensemble:
# each seed's default cut (scenes/cut.toml, any --set overrides appended) is run to its stop
# and its summary's `stages` block read (definitions in docs/dev/model.md). Prints a row
# per seed, how many seeds show each stage, and the default-seed rule of docs/findings/cutting.md:
# among the seeds that show every stage, the one nearest the ensemble's medians of six
# results (sum of |x - median| / IQR over peak F_c, cracks, crushing zone, radial cracks,
# outlined chip and crushed area).
# Usage: bench/cut/stages.sh OUTDIR [seeds] [jobs] [extra --set args...]
#   (after tools/build.sh; each job runs one thread; ROCKCUT=path picks another binary)
set -euo pipefail
cd "$(dirname "$0")/../.."
out="${1:-out/stages}"; seeds="${2:-40}"; jobs="${3:-2}"
shift $(( $# < 3 ? $# : 3 ))
bin="${ROCKCUT:-./build/rockcut}"
mkdir -p "$out"
export out bin
export EXTRA="$*"
one() {
  [ -f "$out/s$1/summary.json" ] || "$bin" run scenes/cut.toml --out "$out/s$1" --quiet --threads 1 \
      --set seed="$1" --set output.movie_every_mm=0 --set output.results_h5=false \
      --set output.maps_at_mm=[2.0] $EXTRA
}
export -f one
seq 1 "$seeds" | xargs -P "$jobs" -I{} bash -c 'one {}'
/usr/bin/python3 - "$out" "$seeds" <<'PY'
import json, statistics as st, sys
out, n = sys.argv[1], int(sys.argv[2])
runs = {s: json.load(open("%s/s%d/summary.json" % (out, s))) for s in range(1, n + 1)}
mm = lambda v: "-" if v is None else "%.2f" % v
print("| seed | first cracks ahead (of 10) | zone + radial at mm | main crack to surface at mm "
      "| F_c before / after kN/m | all stages | outlined chip mm | peak F_c kN/m (at mm) |")
print("|---|---|---|---|---|---|---|---|")
for s, r in runs.items():
    g = r["stages"]
    fb, fa = g.get("force_before_chip_N"), g.get("force_after_chip_N")
    force = "-" if fb is None or fa is None else "%.0f / %.0f" % (fb / 1e3, fa / 1e3)
    print("| %d | %d | %s | %s | %s | %s | %.1f | %.0f (%.2f) |" % (
        s, g["first_cracks_ahead_of_tip"], mm(g["zone_with_radial_crack_mm"]),
        mm(g["main_crack_to_surface_mm"]), force, "yes" if g["all_stages"] else "no",
        r["outlined_chip_length_mm"], r["peak_cutting_force_N"] / 1e3, r["peak_penetration_mm"]))
print()
for key, what in [("stage1_first_cracks_at_tip", "first cracks ahead of the tip"),
                  ("stage2_crushing_zone_radial_cracks", "crushing zone with a radial crack"),
                  ("stage3_main_crack_to_surface", "main crack from the zone to the surface"),
                  ("force_drops_at_chip", "F_c falls as the chip forms"),
                  ("all_stages", "all of them")]:
    print("%-42s %d of %d seeds" % (what, sum(bool(r["stages"][key]) for r in runs.values()), n))
p3 = [r["stages"]["main_crack_to_surface_mm"] for r in runs.values()
      if r["stages"]["main_crack_to_surface_mm"] is not None]
if p3:
    print("main crack reaches the surface at %.2f mm (median), %.2f-%.2f" % (st.median(p3), min(p3), max(p3)))
keys = [("peak F_c", lambda r: r["peak_cutting_force_N"]),
        ("cracks", lambda r: r["cracks"]["total"]),
        ("crushing zone", lambda r: r["crushing_zone_area_mm2"]),
        ("radial cracks", lambda r: r["radial_cracks"]),
        ("outlined chip", lambda r: r["outlined_chip_length_mm"]),
        ("crushed area", lambda r: r["crushed_area_mm2"])]
def quantile(v, p):
    v = sorted(v); i = p * (len(v) - 1); lo = int(i); hi = min(lo + 1, len(v) - 1)
    return v[lo] + (v[hi] - v[lo]) * (i - lo)
med, iqr = {}, {}
for k, f in keys:
    v = [f(r) for r in runs.values()]
    med[k], iqr[k] = st.median(v), (quantile(v, 0.75) - quantile(v, 0.25)) or 1.0
score = lambda r: sum(abs(f(r) - med[k]) / iqr[k] for k, f in keys)
ranked = sorted((score(r), s) for s, r in runs.items() if r["stages"]["all_stages"])
print("medians: " + ", ".join("%s %.4g" % (k, med[k]) for k, _ in keys))
for sc, s in ranked[:3]:
    print("nearest the medians among the seeds with every stage: seed %d (distance %.2f)" % (s, sc))
PY
