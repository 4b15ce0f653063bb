#!/usr/bin/env bash
# One scene in rockcut and in LAMMPS, from the same initial state (docs/user/lammps.md):
#   bash bench/peers/compare_lammps.sh SCENE [STEPS] [DT_S] [BUILD_DIR]
# Exports SCENE with rockcut export-lammps, runs it with lmp (serial) and with rockcut at
# the same fixed step, and prints the kinetic energies of both (LAMMPS' at the half step
# after each step against rockcut's history row of the next step) and the first step at
# which they part by more than 1 %. Work files in ${PEERS_OUT:-/tmp/rockcut-compare}.
# Timing is bench/peers/run.sh's business; this checks that both codes run the same model.
set -euo pipefail
cd "$(dirname "$0")/../.."
scene=${1:?usage: compare_lammps.sh SCENE [STEPS] [DT_S] [BUILD_DIR]}
steps=${2:-500}
dt=${3:-}
build=${4:-build}
out=${PEERS_OUT:-/tmp/rockcut-compare}
command -v lmp >/dev/null || { echo "compare_lammps.sh: lmp not found (apt-get install lammps openmpi-bin)" >&2; exit 1; }
rm -rf "$out" && mkdir -p "$out"
"$build/rockcut" export-lammps "$scene" --out "$out/lmp" --steps "$steps" ${dt:+--dt "$dt"}
dt=$(/usr/bin/python3 -c "import json,sys; print(repr(json.load(open(sys.argv[1]))['timestep_s']))" "$out/lmp/export.json")
(cd "$out/lmp" && OMPI_MCA_btl_vader_single_copy_mechanism=none lmp -in in.lmp -log log.lammps -screen none >/dev/null)
"$build/rockcut" run "$scene" --out "$out/rc" --quiet --set "sim.dt_s=$dt" --set "run.steps=$steps" \
  --set output.history_every=1
/usr/bin/python3 - "$out" "$steps" <<'PY'
import csv, sys
out, steps = sys.argv[1], int(sys.argv[2])
rows = list(csv.DictReader(open(out + "/rc/history.csv")))
lm, on = [], False
for line in open(out + "/lmp/log.lammps"):
    if line.startswith("Step"): on = True; continue
    if line.startswith("Loop"): break
    p = line.split()
    if on and len(p) == 6: lm.append([float(x) for x in p])
print("| step | rockcut KE trans [J] | LAMMPS | diff | rockcut KE rot [J] | LAMMPS | diff |")
print("|---|---|---|---|---|---|---|")
first = None
for k in range(min(len(lm), len(rows) - 1)):
    kt, kr = float(rows[k + 1]["kinetic_translation_J"]), float(rows[k + 1]["kinetic_rotation_J"])
    lt, lr = lm[k][4], lm[k][5]
    dt_ = abs(kt / lt - 1) if lt else 0.0
    dr = abs(kr / lr - 1) if lr > 1e-3 * lt else 0.0
    if first is None and max(dt_, dr) > 0.01: first = k
    if k % max(1, steps // 10) == 0 or k == steps - 1:
        print("| %d | %.6g | %.6g | %.2g | %.6g | %.6g | %.2g |" % (k, kt, lt, dt_, kr, lr, dr))
print("first step at which they part by more than 1 %%: %s" % ("none" if first is None else first))
PY
