#!/usr/bin/env bash
# Would one cut per corner radius, as the paper ran, show its ordering? From a finished
# corner-radius study (rockcut study corner-radius --seeds N --out DIR), draws one seed's
# run at random for each r = 0, 1, 2, 3 mm, many times, and prints per result how often
# the draw is strictly ordered in the paper's direction (with no trend and no ties, 1/24 =
# 0.042) and how often r = 3 lies beyond r = 0 (0.5 with no trend).
# Usage: bench/cut/single_draw.sh STUDY_DIR [draws]
set -euo pipefail
dir="${1:?usage: bench/cut/single_draw.sh STUDY_DIR [draws]}"; draws="${2:-200000}"
/usr/bin/python3 - "$dir" "$draws" <<'PY'
import glob, json, random, sys
d, draws = sys.argv[1], int(sys.argv[2])
# The study's trend checks (studies/report_trends.cpp): +1 grows with r, -1 shrinks.
keys = [("crushing_zone_area_mm2", +1), ("radial_cracks", +1), ("radial_branches", +1),
        ("fragments.count", +1), ("main_chip_length_mm", -1), ("outlined_chip_length_mm", -1),
        ("specific_energy.crack_proxy_per_mm2", +1)]
def get(s, key):
    if key == "fragments.count":
        return len(s["fragments"])
    for part in key.split("."):
        s = s.get(part) if isinstance(s, dict) else None
    return s
runs = [[json.load(open(f)) for f in sorted(glob.glob("%s/runs/r%d-s*/summary.json" % (d, r)))]
        for r in range(4)]
if min(len(x) for x in runs) == 0:
    sys.exit("no runs r0-s* ... r3-s* under %s/runs" % d)
print("%d / %d / %d / %d runs for r = 0 / 1 / 2 / 3 mm, %d draws" % (tuple(map(len, runs)) + (draws,)))
print("| result | direction | strictly ordered | r = 3 beyond r = 0 |\n|---|---|---|---|")
rng = random.Random(1)
for key, sign in keys:
    vals = [[v for v in (get(s, key) for s in x) if v is not None] for x in runs]
    if min(len(v) for v in vals) == 0:
        print("| %s | | n/a | n/a |" % key)
        continue
    strict = ends = 0
    for _ in range(draws):
        y = [sign * rng.choice(v) for v in vals]
        strict += y[0] < y[1] < y[2] < y[3]
        ends += y[3] > y[0]
    print("| %s | %s | %.3f | %.3f |" % (key, "grows" if sign > 0 else "shrinks", strict / draws, ends / draws))
PY
