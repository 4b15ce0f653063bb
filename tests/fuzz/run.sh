#!/usr/bin/env bash
# Fuzzes rockcut's parsers for SECONDS in all (default 48), shared by the targets:
#   config      scene files (load_config_text)              3/8 of the time
#   checkpoint  checkpoints (parse_checkpoint, check_model)  5/24
#   specimen    specimen caches (parse_specimen)             5/24
#   material    material files (parse_material)              5/24
# TARGETS="checkpoint specimen" runs only those (with the whole budget shared by them).
# Each target is a libFuzzer binary, BUILD_DIR/fuzz_<target> (default BUILD_DIR build-fuzz),
# built with clang++-14 -fsanitize=fuzzer,address,undefined from tests/fuzz/fuzz_<target>.cpp
# and the sources it parses with (objects in BUILD_DIR/obj, two compiled at a time, rebuilt
# when a source or header is newer). Its corpus BUILD_DIR/corpus-<target> starts from the
# shipped files and the inputs of past findings (tests/fuzz/regressions/<target>/), which
# are replayed first. Exit 0: no finding. A finding leaves its input as
# BUILD_DIR/crash-<target>-* (rerun: BUILD_DIR/fuzz_<target> FILE; then add the file to
# tests/fuzz/regressions/<target>/). Needs clang-14 and libclang-rt-14-dev.
# FUZZ_RNG_SEED=S and FUZZ_RUNS=N make a run nearly repeatable: libFuzzer's mutations from
# seed S on the shipped inputs alone, at most N inputs a target; FUZZ_TARGET_RUNS="config=N
# ..." sets N per target. The ctest sets the seed and the per-target counts, so that CI
# runs nearly what passed here; an open-ended search for new findings leaves them unset,
# and runs longer.
set -euo pipefail
secs=${1:-48}
root=$(cd "$(dirname "$0")/../.." && pwd)
bdir=${BUILD_DIR:-$root/build-fuzz}
cxx=${CXX_FUZZ:-clang++-14}
targets=${TARGETS:-config checkpoint specimen material}
command -v "$cxx" >/dev/null || { echo "run.sh: $cxx not found (apt-get install clang-14 libclang-rt-14-dev)"; exit 77; }
mkdir -p "$bdir/obj"

sources() {
  case $1 in
    config) echo tests/fuzz/fuzz_config.cpp io/config.cpp io/config_write.cpp io/toml_guard.cpp \
      io/read_file.cpp ;;
    checkpoint) echo tests/fuzz/fuzz_checkpoint.cpp io/checkpoint.cpp io/checkpoint_check.cpp \
      io/atomic_file.cpp io/read_file.cpp engine/state.cpp engine/walls.cpp engine/contacts.cpp ;;
    specimen) echo tests/fuzz/fuzz_specimen.cpp setup/specimen_file.cpp io/atomic_file.cpp io/read_file.cpp ;;
    material) echo tests/fuzz/fuzz_material.cpp setup/material_io.cpp io/atomic_file.cpp io/config.cpp io/config_write.cpp \
      io/toml_guard.cpp io/read_file.cpp ;;
    *) echo "run.sh: unknown target '$1'" >&2; exit 2 ;;
  esac
}
share() {  # the target's seconds out of secs, by the weights above
  local w total=0
  for t in $targets; do case $t in config) total=$((total + 9)) ;; *) total=$((total + 5)) ;; esac; done
  case $1 in config) w=9 ;; *) w=5 ;; esac
  echo $(((secs * w + total - 1) / total))
}

# -DNDEBUG as in the Release build: toml++ 3.3.0 has debug-only assertions that fire on
# input its release code handles (e.g. "[\\npick]": parse_key asserts, release reports
# "expected bare key starting character"); the sanitizers still see real memory errors.
flags=(-std=c++17 -O1 -g -DNDEBUG -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined
       -I"$root")
obj_of() { echo "$bdir/obj/$(echo "$1" | tr / _).o"; }
# An object is stale when it is missing or older than its source, a header it includes (its
# .d file, written by -MMD) or this script.
stale() {
  local o=$1 s=$2 deps
  [ -f "$o" ] && [ -f "$o.d" ] || return 0
  deps=$(sed -e 's/^[^:]*://' -e 's/\\$//' "$o.d")
  [ -n "$(find "$root/$s" $deps "$0" -newer "$o" 2>/dev/null | head -1)" ]
}
compile() {
  local s=$1 o
  o=$(obj_of "$s")
  # Built into a temp and renamed: a killed build leaves no half object.
  "$cxx" "${flags[@]}" -MMD -MF "$o.d" -c "$root/$s" -o "$o.new" && mv "$o.new" "$o"
}
todo=()
for t in $targets; do
  for s in $(sources "$t"); do
    if stale "$(obj_of "$s")" "$s" && [[ " ${todo[*]} " != *" $s "* ]]; then todo+=("$s"); fi
  done
done
[ ${#todo[@]} -eq 0 ] || echo "run.sh: compiling ${todo[*]}"
running=0 failed=0
for s in "${todo[@]}"; do  # two at a time
  compile "$s" &
  running=$((running + 1))
  if [ $running -ge 2 ]; then wait -n || failed=1; running=$((running - 1)); fi
done
while [ $running -gt 0 ]; do wait -n || failed=1; running=$((running - 1)); done
[ $failed -eq 0 ] || { echo "run.sh: compiling failed"; exit 2; }
for t in $targets; do
  objs=()
  for s in $(sources "$t"); do objs+=("$(obj_of "$s")"); done
  exe=$bdir/fuzz_$t
  if [ ! -x "$exe" ] || [ -n "$(find "${objs[@]}" -newer "$exe" | head -1)" ]; then
    "$cxx" -fsanitize=fuzzer,address,undefined "${objs[@]}" -o "$exe"
  fi
done

export ROCKCUT_SCENE_KEYS=$root/docs/user/scene-keys.md
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1}
status=0
for t in $targets; do
  corpus=$bdir/corpus-$t
  # A repeatable run starts from the shipped inputs alone, not from what earlier runs added.
  [ -z "${FUZZ_RNG_SEED:-}" ] || rm -rf "$corpus"
  mkdir -p "$corpus"
  len=4096
  case $t in
    config) cp "$root"/scenes/*.toml "$corpus/" ;;
    checkpoint) ROCKCUT_FUZZ_SEED="$corpus/seed-small-model.bin" "$bdir/fuzz_$t" >/dev/null 2>&1
      len=32768 ;;
    specimen) ROCKCUT_FUZZ_SEED="$corpus/seed-grid.txt" "$bdir/fuzz_$t" >/dev/null 2>&1
      len=8192 ;;
    material) cp "$root"/materials/*.toml "$corpus/" ;;
  esac
  cp "$root"/tests/fuzz/regressions/"$t"/* "$corpus/" 2>/dev/null || true
  s=$(share "$t")
  echo "run.sh: fuzzing $t for $s s"
  # -rss_limit_mb guards the size caps; -max_len keeps inputs file-sized; -timeout finds hangs.
  repeat=()
  [ -z "${FUZZ_RNG_SEED:-}" ] || repeat+=(-seed="$FUZZ_RNG_SEED" -reload=0)
  runs=${FUZZ_RUNS:-}
  for tr in ${FUZZ_TARGET_RUNS:-}; do [ "${tr%%=*}" != "$t" ] || runs=${tr#*=}; done
  [ -z "$runs" ] || repeat+=(-runs="$runs")
  if ! (cd "$bdir" && "$bdir/fuzz_$t" -max_total_time="$s" -max_len=$len -rss_limit_mb=1024 \
        -timeout=10 -print_final_stats=1 "${repeat[@]}" -artifact_prefix="$bdir/crash-$t-" \
        "$corpus"); then
    echo "run.sh: the $t target found an input that breaks its parser: $bdir/crash-$t-*"
    status=1
  fi
done
exit $status
