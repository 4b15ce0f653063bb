#!/usr/bin/env bash
# Block-size check of the chip's loading, free of the seed scatter of fracture (issue 4):
# the 60 x 35 mm block (the default until 2026-12-16) and the block enlarged by half,
# carved from one packing (as in block_size.sh), with bonds too strong to break, pushed by
# the pick to PEN mm (before the real rock's first peak). No fracture, so no fracture
# scatter: the force and the displacement of the discs where the chip forms (between the tip
# and the free top surface) are compared between the two blocks. Found (docs/findings/block-size.md): they still differ by ~16 %,
# because the two settled blocks are not quite the same rock.
# Usage: bench/cut/block_size_elastic.sh OUTDIR [seeds] [PEN_mm] [jobs]   (after tools/build.sh)
set -euo pipefail
cd "$(dirname "$0")/../.."
out="${1:-out/block_size_elastic}"; seeds="${2:-8}"; pen="${3:-0.2}"; jobs="${4:-2}"
bin="${ROCKCUT:-./build/rockcut}"
mkdir -p "$out"
# Rock 5 with every bond strength a million times larger: the same packing, bonds and
# stiffness, no crack.
/usr/bin/python3 - materials/rock5.toml "$out/rock5-elastic.toml" <<'PY'
import re, sys
s = open(sys.argv[1]).read()
s = re.sub(r'^(t[ns]_(?:mean|std)_N = )([0-9.eE+-]+)', lambda m: m.group(1) + repr(float(m.group(2)) * 1e6), s, flags=re.M)
open(sys.argv[2], 'w').write(s.replace('name = "rock5"', 'name = "rock5-unbreakable"'))
PY
export out pen bin
one() {  # seed size: size is "default" (60 x 35) or "large" (90 x 52.5), both carved from 100 x 60
  local s=$1 kind=$2 w=60 h=35
  [ "$kind" = large ] && w=90 h=52.5
  [ -f "$out/$kind-$s/summary.json" ] || "$bin" run scenes/cut.toml --out "$out/$kind-$s" --quiet --threads 1 \
    --set seed="$s" --set material="$out/rock5-elastic.toml" --set block.specimen_file="$out/packing-$s.txt" \
    --set block.width_mm=$w --set block.height_mm=$h --set block.carve_from_width_mm=100 \
    --set block.carve_from_height_mm=60 --set cut.stop_penetration_mm="$pen" --set output.movie_every_mm=0 \
    --set "output.maps_at_mm=[0.0,$pen]" --set output.image_width_px=64 --set output.image_height_px=64
}
export -f one
for s in $(seq 1 "$seeds"); do one "$s" large; done   # writes the packings, one seed at a time
seq 1 "$seeds" | xargs -P "$jobs" -I{} bash -c 'one {} default'
/usr/bin/python3 - "$out" "$seeds" "$pen" <<'PY'
import json, sys, statistics as st
import h5py, numpy as np
out, n = sys.argv[1], int(sys.argv[2])
def load(d):
    with h5py.File(d + "/results.h5", "r") as f:
        pos = f["/particles/rock/position/value"][...]
    return pos[0], pos[-1] - pos[0]          # frame at 0 mm, displacement to the last frame
def region(x0):                             # where the chip forms: tip to free top surface
    return (x0[:, 0] > 0) & (x0[:, 0] < 0.035) & (x0[:, 1] > -0.015)
print("| seed | discs in the chip region | F_c at %s mm default / large kN/m | displacement difference | scale large/default | shape difference after the scale |" % sys.argv[3])
print("|---|---|---|---|---|---|")
rel, fr, sc, shp = [], [], [], []
for s in range(1, n + 1):
    xd, ud = load("%s/default-%d" % (out, s)); xl, ul = load("%s/large-%d" % (out, s))
    # The two blocks share the packing's discs near the pick; match them by position at 0 mm.
    key = {(round(x / 2e-4), round(y / 2e-4)): k for k, (x, y) in enumerate(xl)}
    a, b = [], []
    for k in np.nonzero(region(xd))[0]:
        x, y = xd[k]
        for dx in (-1, 0, 1):
            for dy in (-1, 0, 1):
                q = key.get((round(x / 2e-4) + dx, round(y / 2e-4) + dy))
                if q is not None and np.hypot(*(xl[q] - xd[k])) < 2e-4: a.append(ud[k]); b.append(ul[q])
    a, b = np.array(a), np.array(b)
    c = float((a * b).sum() / (a * a).sum())   # the best single factor b ~ c a
    rel.append(100 * np.sqrt(((b - a) ** 2).sum() / (a ** 2).sum()))
    shp.append(100 * np.sqrt(((b - c * a) ** 2).sum() / ((c * a) ** 2).sum())); sc.append(c)
    hd = [l.split(",") for l in open("%s/default-%d/history.csv" % (out, s))][-1]
    hl = [l.split(",") for l in open("%s/large-%d/history.csv" % (out, s))][-1]
    fd, fl = float(hd[3]) / 1e3, float(hl[3]) / 1e3
    fr.append((fl - fd) / fd * 100)
    print("| %d | %d | %.0f / %.0f | %.2f %% | %.3f | %.2f %% |" % (s, len(a), fd, fl, rel[-1], c, shp[-1]))
se = lambda v: st.stdev(v) / len(v) ** 0.5 if len(v) > 1 else 0.0
print("\nchip region (x 0-35 mm, above the tip): displacement differs by %.2f +- %.2f %% (mean +- SE), "
      "by %.2f +- %.2f %% after the best scale (%.3f +- %.3f); F_c at %s mm by %+.2f +- %.2f %%"
      % (st.mean(rel), se(rel), st.mean(shp), se(shp), st.mean(sc), se(sc), sys.argv[3], st.mean(fr), se(fr)))
PY
