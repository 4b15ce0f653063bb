#!/usr/bin/env bash
# A/B timing of two bench_engine binaries, interleaved (A B A B ...), R rounds:
#   bench/engine/ab.sh A B [R] [bench_engine options...]
# Prints each one's best and median particle-steps/s and the ratio of the medians. The
# machine must be quiet (nothing else running): the load average is printed.
set -euo pipefail
a=$1 b=$2 r=${3:-5}
shift 3 || shift $#
opts=("$@")
[ ${#opts[@]} -gt 0 ] || opts=(--discs 20000 --steps 1000 --threads 1 --scenes bonded)
run() { "$1" --repeats 1 "${opts[@]}" 2>&1 >/dev/null | grep -o 'median [0-9.e+]*' | awk '{print $2}'; }
A=() B=()
for ((k = 0; k < r; ++k)); do A+=("$(run "$a")"); B+=("$(run "$b")"); done
stats() { printf '%s\n' "$@" | sort -g | awk '{v[NR]=$1} END {m = NR % 2 ? v[(NR+1)/2] : (v[NR/2]+v[NR/2+1])/2; printf "best %.3g median %.3g", v[NR], m}'; }
med() { printf '%s\n' "$@" | sort -g | awk '{v[NR]=$1} END {print NR % 2 ? v[(NR+1)/2] : (v[NR/2]+v[NR/2+1])/2}'; }
echo "load: $(cut -d' ' -f1-3 /proc/loadavg); options: ${opts[*]}"
echo "A $a: $(stats "${A[@]}")"
echo "B $b: $(stats "${B[@]}")"
awk -v a="$(med "${A[@]}")" -v b="$(med "${B[@]}")" 'BEGIN {printf "B / A (medians): %.2f\n", b / a}'
