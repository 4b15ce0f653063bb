#!/usr/bin/env bash
# rockcut against LAMMPS on the same bonded 2D box (docs/dev/performance.md, "Peer benchmark").
#   bash bench/peers/run.sh [BUILD_DIR]      (default build/, made by bash tools/build.sh)
# For 5k, 20k and 80k discs: rockcut on 2 and 1 OpenMP threads, LAMMPS on 2 MPI ranks,
# median of 3 runs each; particle-steps/s, the ratio, 1->2 thread scaling and the cost
# per particle-step. Env: PEERS_OUT (work folder, default /tmp/rockcut-peers),
# PEERS_SIZES ("discs:steps ...", default "5000:2000 20000:500 80000:150"), PEERS_REPEATS.
set -euo pipefail
cd "$(dirname "$0")/../.."
BUILD=${1:-build}
PB=$BUILD/bench/peer_bench
if [ ! -x "$PB" ]; then
  echo "run.sh: $PB not found: build first (bash tools/build.sh, or cmake --build $BUILD --target peer_bench)" >&2
  exit 1
fi
if ! command -v lmp >/dev/null || ! command -v mpirun >/dev/null; then
  echo "run.sh: installing Debian's lammps and openmpi-bin" >&2
  apt-get update -qq
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq lammps openmpi-bin >/dev/null
fi
OUT=${PEERS_OUT:-/tmp/rockcut-peers}
SIZES=${PEERS_SIZES:-"5000:2000 20000:500 80000:150"}
REPEATS=${PEERS_REPEATS:-3}
mkdir -p "$OUT"
CORES=$(nproc --all)
# Idle OpenMP threads sleep instead of spinning (OMP_WAIT_POLICY=passive), as idle MPI
# ranks yield under --oversubscribe: on the shared, loaded 2 cores a spinning thread
# takes the core its partner needs (10x slower at 20k discs). PEERS_WAIT overrides.
export OMP_WAIT_POLICY=${PEERS_WAIT:-passive}
export OMP_NUM_THREADS=1 OMPI_MCA_btl_vader_single_copy_mechanism=none

median() { sort -g | awk '{a[NR]=$1} END {print (NR%2 ? a[(NR+1)/2] : 0.5*(a[NR/2]+a[NR/2+1]))}'; }
field() { sed -n "s/.*\b$1=\([^ ]*\).*/\1/p"; }

echo "load average at start: $(cut -d' ' -f1-3 /proc/loadavg) on $CORES cores, OMP_WAIT_POLICY=$OMP_WAIT_POLICY"
echo "lammps: $(lmp -h 2>/dev/null | sed -n 's/^Large-scale.*Simulator - //p' | head -1)"
ROWS=()
for spec in $SIZES; do
  n=${spec%%:*}; steps=${spec##*:}
  dir=$OUT/n$n
  mkdir -p "$dir"
  "$PB" --discs "$n" --steps "$steps" --repeats "$REPEATS" --threads 2,1 --out "$dir" >/dev/null
  rc2=$(grep 'threads=2' "$dir/rockcut.txt"); rc1=$(grep 'threads=1' "$dir/rockcut.txt")
  discs=$(echo "$rc2" | field discs)
  : > "$dir/lammps_rates.txt"
  ke_l=""; broken=""
  for rep in $(seq 1 "$REPEATS"); do
    (cd "$dir" && mpirun -np 2 --allow-run-as-root --oversubscribe lmp -in in.lmp -log "log.$rep" -screen none)
    # "Loop time of T on 2 procs for S steps with N atoms": the run, without setup.
    t=$(sed -n 's/^Loop time of \([0-9.eE+-]*\) on .*/\1/p' "$dir/log.$rep")
    awk -v n="$discs" -v s="$steps" -v t="$t" 'BEGIN {printf "%.6g\n", n*s/t}' >> "$dir/lammps_rates.txt"
    last=$(awk '/^ *Step/ {h=1; next} /^Loop time/ {print prev; exit} h {prev=$0}' "$dir/log.$rep")
    ke_l=$(echo "$last" | awk '{print $3}'); broken=$(echo "$last" | awk '{print $4}')
  done
  lmp_psps=$(median < "$dir/lammps_rates.txt")
  r2=$(echo "$rc2" | field median_psps); r1=$(echo "$rc1" | field median_psps)
  ROWS+=("$(awk -v n="$discs" -v b="$(echo "$rc2" | field bonds)" -v s="$steps" -v r2="$r2" -v r1="$r1" \
    -v l="$lmp_psps" -v ke="$(echo "$rc2" | field ke_J)" -v kl="$ke_l" -v cr="$(echo "$rc2" | field cracks)" \
    -v br="$broken" -v load="$(cut -d' ' -f1 /proc/loadavg)" \
    'BEGIN {printf "| %d | %d | %d | %.3g | %.3g | %.3g | **%.1fx** | %.2f | %.1f | %.4g / %.4g | %s / %s | %s |", \
      n, b, s, r2, l, r1, r2/l, r2/r1, 1e9/r1, ke, kl, cr, br, load}')")
done
echo
echo "| discs | bonds | steps | rockcut 2 thr [p-steps/s] | LAMMPS 2 ranks [p-steps/s] | rockcut 1 thr | rockcut/LAMMPS (2 vs 2) | scaling 1->2 thr | rockcut 1 thr ns per p-step | final KE rockcut / LAMMPS [J] | broken bonds rockcut / LAMMPS | load avg |"
echo "|---|---|---|---|---|---|---|---|---|---|---|---|"
printf '%s\n' "${ROWS[@]}"
echo
echo "medians of $REPEATS runs; load average at the end: $(cut -d' ' -f1-3 /proc/loadavg) on $CORES cores, OMP_WAIT_POLICY=$OMP_WAIT_POLICY"
echo "(work files, LAMMPS inputs and logs in $OUT)"
