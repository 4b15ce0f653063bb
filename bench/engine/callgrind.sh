#!/usr/bin/env bash
# Instructions per disc-step of the engine (the repeatable figure; docs/dev/performance.md):
# callgrind counts a bench_engine run of S and of 2S steps of the same box, and the
# difference over S x discs is the cost of a step without the set-up.
#   bench/engine/callgrind.sh [BENCH_ENGINE] [--discs N] [--steps S]
#                             [--scene bonded|unbonded|parallel] [--energy on|off]
#                             [--skin FRACTION of r_max]
# Needs valgrind. Prints the total and the functions above 1 instruction a disc-step.
set -euo pipefail
bin=${1:-build/bench/bench_engine}
shift || true
discs=5000 steps=200 scene=bonded energy=off skin=()
while [ $# -gt 0 ]; do
  case $1 in
    --discs) discs=$2; shift 2 ;;
    --steps) steps=$2; shift 2 ;;
    --scene) scene=$2; shift 2 ;;
    --energy) energy=$2; shift 2 ;;
    --skin) skin=(--skin "$2"); shift 2 ;;
    *) echo "callgrind.sh: unknown option $1" >&2; exit 2 ;;
  esac
done
command -v valgrind >/dev/null || { echo "callgrind.sh: valgrind not installed" >&2; exit 77; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
for s in "$steps" $((2 * steps)); do
  valgrind --tool=callgrind --callgrind-out-file="$tmp/cg.$s" "$bin" --discs "$discs" --steps "$s" \
    --repeats 1 --threads 1 --scenes "$scene" --energy "$energy" "${skin[@]}" > "$tmp/out.$s" 2> "$tmp/err.$s"
  callgrind_annotate "$tmp/cg.$s" 2>/dev/null | grep -E '^ *[0-9,]+ ' | grep -v 'PROGRAM TOTALS' |
    sed -E 's/ \([ 0-9.]+%\)//' | awk '{n=$1; gsub(",","",n); $1=""; print n "\t" $0}' |
    sort -t$'\t' -k2 > "$tmp/fn.$s"
  grep -o 'refs: *[0-9,]*' "$tmp/err.$s" | tr -d ',' | awk '{print $2}' > "$tmp/total.$s"
done
n=$(grep -oE '^[a-z]+ +[0-9]+ discs' "$tmp/err.$steps" | awk '{print $2}')
a=$(cat "$tmp/total.$steps") b=$(cat "$tmp/total.$((2 * steps))")
awk -v a="$a" -v b="$b" -v n="$n" -v s="$steps" -v sc="$scene" \
  'BEGIN { printf "%s, %d discs: %.1f instructions per disc-step\n", sc, n, (b - a) / (n * s) }'
join -t$'\t' -1 2 -2 2 "$tmp/fn.$steps" "$tmp/fn.$((2 * steps))" |
  awk -F'\t' -v n="$n" -v s="$steps" '{ d = ($3 - $2) / (n * s); if (d >= 1) printf "%8.1f  %s\n", d, substr($1, 1, 100) }' |
  sort -rn
