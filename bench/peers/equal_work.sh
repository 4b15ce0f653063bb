#!/usr/bin/env bash
# rockcut against LAMMPS doing the same work (docs/dev/performance.md, "Peer benchmark"):
#   bash bench/peers/equal_work.sh [BUILD_DIR]
# (a) the unbonded granular box and (b) the bonded box in which no bond breaks
# (bench/peers/*_box.toml), scaled to 20k and 80k discs. Each starts from one state that
# `rockcut export-lammps` writes for both codes, at one fixed timestep. rockcut runs on 1
# and 2 OpenMP threads, LAMMPS on 1 and 2 MPI ranks; the four runs of a round are
# interleaved, and the medians of the rounds are compared. Times are the stepping loops
# only: rockcut's summary `wall_time_s`, LAMMPS' "Loop time".
# Env: PEERS_OUT (default /tmp/rockcut-equal), PEERS_ROUNDS (3), PEERS_SIZES
# ("141:1000 282:250": side N of the N x N hexagonal lattice : steps), PEERS_LMP_SKIN_R
# (LAMMPS' neighbour skin in disc radii; default: the export's, rockcut's 0.2 r), PEERS_DT
# (the timestep, default 4e-7 s: about 0.4 of the critical step, as docs/user/lammps.md).
set -euo pipefail
cd "$(dirname "$0")/../.."
BUILD=${1:-build}
RC=$BUILD/rockcut
[ -x "$RC" ] || { echo "equal_work.sh: $RC not found: build first (bash tools/build.sh)" >&2; exit 1; }
if ! command -v lmp >/dev/null || ! command -v mpirun >/dev/null; then
  echo "equal_work.sh: installing Debian's lammps and openmpi-bin" >&2
  apt-get update -qq
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq lammps openmpi-bin >/dev/null
fi
OUT=${PEERS_OUT:-/tmp/rockcut-equal}
ROUNDS=${PEERS_ROUNDS:-3}
SIZES=${PEERS_SIZES:-"141:1000 282:250"}
export OMPI_MCA_btl_vader_single_copy_mechanism=none
rm -rf "$OUT" && mkdir -p "$OUT"

median() { sort -g | awk '{a[NR]=$1} END {print (NR%2 ? a[(NR+1)/2] : 0.5*(a[NR/2]+a[NR/2+1]))}'; }
json() { /usr/bin/python3 -c "import json,sys; print(json.load(open(sys.argv[1]))$2)" "$1"; }

# The lattice and, for the granular box, its walls: the 400-disc scenes' margins kept.
scene_sets() {
  local kind=$1 n=$2
  echo "--set lattice.nx=$n --set lattice.ny=$n"
  if [ "$kind" = granular ]; then
    local w h
    w=$(awk -v n="$n" 'BEGIN {printf "%.2f", 1 + (n - 1) * 1.02 + 0.51 + 0.55}')
    h=$(awk -v n="$n" 'BEGIN {printf "%.2f", 1 + (n - 1) * 1.02 * sqrt(3) / 2 + 0.55}')
    echo "--set wall[1].points_mm=[0,0,$w,0,$w,$h,0,$h]"
  fi
}

lammps_once() {  # dir ranks round -> seconds
  local dir=$1 np=$2 k=$3
  (cd "$dir/lmp" && mpirun -np "$np" --allow-run-as-root lmp -in in.lmp -log "log.$np.$k" -screen none)
  sed -n 's/^Loop time of \([0-9.eE+-]*\) on .*/\1/p' "$dir/lmp/log.$np.$k"
}

rockcut_once() {  # dir threads round -> seconds
  local dir=$1 t=$2 k=$3 sets
  sets=$(cat "$dir/sets")
  # shellcheck disable=SC2086
  "$RC" run "$dir/scene.toml" --out "$dir/rc$t.$k" --quiet --threads "$t" $sets \
    --set "sim.dt_s=$(cat "$dir/dt")" --set "run.steps=$(cat "$dir/steps")" \
    --set output.history_every=100000 --set output.results_h5=false >/dev/null
  json "$dir/rc$t.$k/summary.json" "['wall_time_s']"
}

echo "load average at start: $(cut -d' ' -f1-3 /proc/loadavg) on $(nproc --all) cores"
echo "lammps: $(lmp -h 2>/dev/null | sed -n 's/^Large-scale.*Simulator - //p' | head -1)"
echo
echo "| scene | discs | steps | rockcut 1 thr [s] | LAMMPS 1 rank [s] | ratio | rockcut 2 thr [s] | LAMMPS 2 ranks [s] | ratio | KE at the end, rockcut / LAMMPS [J] | load |"
echo "|---|---|---|---|---|---|---|---|---|---|---|"
for spec in $SIZES; do
  n=${spec%%:*}; steps=${spec##*:}
  for kind in granular bonded; do
    dir=$OUT/$kind-$n
    mkdir -p "$dir"
    cp "bench/peers/${kind}_box.toml" "$dir/scene.toml"
    scene_sets "$kind" "$n" > "$dir/sets"
    echo "$steps" > "$dir/steps"
    # shellcheck disable=SC2046
    "$RC" export-lammps "$dir/scene.toml" --out "$dir/lmp" --steps "$steps" \
      --thermo-every "$((steps - 1))" --dt "${PEERS_DT:-4e-7}" $(cat "$dir/sets") >/dev/null
    json "$dir/lmp/export.json" "['timestep_s']" > "$dir/dt"
    discs=$(json "$dir/lmp/export.json" "['discs']")
    if [ -n "${PEERS_LMP_SKIN_R:-}" ]; then
      skin=$(awk -v k="$PEERS_LMP_SKIN_R" 'BEGIN {print k * 0.5e-3}')
      sed -i "s/^neighbor [^ ]* bin/neighbor $skin bin/" "$dir/lmp/in.lmp"
    fi
    for k in $(seq 1 "$ROUNDS"); do
      rockcut_once "$dir" 1 "$k" >> "$dir/rc1.txt"
      lammps_once "$dir" 1 "$k" >> "$dir/lmp1.txt"
      rockcut_once "$dir" 2 "$k" >> "$dir/rc2.txt"
      lammps_once "$dir" 2 "$k" >> "$dir/lmp2.txt"
    done
    # The same work: the kinetic energy (translation + rotation) at the end. rockcut's
    # velocities after step N are those of step N - 1/2, which LAMMPS' keh and erh give at
    # step N - 1 (docs/user/lammps.md): hence thermo every N - 1.
    ke_r=$(json "$dir/rc1.1/summary.json" "['kinetic_energy_J']")
    ke_l=$(awk -v s=$((steps - 1)) '$1 == s && NF == 6 {printf "%.10g", $5 + $6}' "$dir/lmp/log.1.1")
    r1=$(median < "$dir/rc1.txt"); l1=$(median < "$dir/lmp1.txt")
    r2=$(median < "$dir/rc2.txt"); l2=$(median < "$dir/lmp2.txt")
    awk -v s="$kind" -v d="$discs" -v st="$steps" -v r1="$r1" -v l1="$l1" -v r2="$r2" -v l2="$l2" \
      -v kr="$ke_r" -v kl="$ke_l" -v load="$(cut -d' ' -f1 /proc/loadavg)" \
      'BEGIN {printf "| %s | %d | %d | %.3f | %.3f | **%.2fx** | %.3f | %.3f | **%.2fx** | %.6g / %.6g | %s |\n", \
              s, d, st, r1, l1, l1 / r1, r2, l2, l2 / r2, kr, kl, load}'
  done
done
echo
echo "Each time is the median of $ROUNDS rounds; every run's time is in $OUT/*/{rc,lmp}{1,2}.txt."
