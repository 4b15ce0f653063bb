#!/usr/bin/env bash
# Fuzzes the scene parser for SECONDS (default 30): builds tests/fuzz/fuzz_config.cpp and
# io/config.cpp with clang++-14 -fsanitize=fuzzer,address,undefined in BUILD_DIR
# (default build-fuzz), seeds the corpus with scenes/*.toml and runs libFuzzer.
# Exit 0: no finding. A crash leaves its input as BUILD_DIR/crash-* (rerun:
# BUILD_DIR/fuzz_config BUILD_DIR/crash-...). Needs clang-14 and libclang-rt-14-dev.
set -euo pipefail
secs=${1:-30}
root=$(cd "$(dirname "$0")/../.." && pwd)
bdir=${BUILD_DIR:-$root/build-fuzz}
cxx=${CXX_FUZZ:-clang++-14}
command -v "$cxx" >/dev/null || { echo "run.sh: $cxx not found (apt-get install clang-14 libclang-rt-14-dev)"; exit 77; }
mkdir -p "$bdir/corpus"
exe=$bdir/fuzz_config
srcs=("$root/tests/fuzz/fuzz_config.cpp" "$root/io/config.cpp")
if [ ! -x "$exe" ] || [ -n "$(find "${srcs[@]}" "$root/io/config.hpp" "$0" -newer "$exe")" ]; then
  echo "run.sh: building $exe"
  # -DNDEBUG as in the Release build: toml++ 3.3.0 has debug-only assertions that fire on
  # input its release code handles (e.g. "[\\npick]": parse_key asserts, release reports
  # "expected bare key starting character"); the sanitizers still see real memory errors.
  "$cxx" -std=c++17 -O1 -g -DNDEBUG -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined \
    -I"$root" "${srcs[@]}" -o "$exe.new"
  mv "$exe.new" "$exe"
fi
# The scenes, and the inputs of past findings (tests/fuzz/regressions), replayed first.
cp "$root"/scenes/*.toml "$root"/tests/fuzz/regressions/* "$bdir/corpus/"
cd "$bdir"
export ROCKCUT_SCENE_KEYS=$root/docs/user/scene-keys.md
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1}
# -rss_limit_mb guards the 1 MiB size cap; -max_len keeps inputs scene-sized.
"$exe" -max_total_time="$secs" -max_len=4096 -rss_limit_mb=1024 -print_final_stats=1 corpus
