#!/usr/bin/env bash
# Optional coverage-guided fuzzing of the scene reader with clang's libFuzzer
# under ASan and UBSan (tests/fuzz/README.md). Not part of CI: the CI
# machines have g++ only (debian-packages.txt); Debian's `clang` package
# brings libFuzzer. Compiles the reader and this target alone (no OpenMP,
# no Eigen solver: scene.cpp and geometry.cpp), then runs RUNS inputs
# starting from the committed corpus and the shipped scenes:
#   bash tests/fuzz/run_libfuzzer.sh [RUNS] [WORK_DIR]
# New inputs libFuzzer finds go to WORK_DIR/corpus, crashes to
# WORK_DIR/crash-*; copy a crash into tests/fuzz_corpus/regression_*.json and
# give it a named test (tests/scene/scene_reader_regressions_test.cpp).
set -euo pipefail
source_dir="$(cd "$(dirname "$0")/../.." && pwd)"
runs="${1:-200000}"
work="${2:-/tmp/isph-libfuzzer-$(id -u)}"
command -v clang++ >/dev/null || { echo "run_libfuzzer: clang++ not found (apt-get install clang)" >&2; exit 2; }
mkdir -p "$work/corpus"
exe="$work/scene_reader_fuzzer"
clang++ -std=c++20 -O1 -g -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined \
  -I"$source_dir/src" -I"$source_dir/tests" -I/usr/include/eigen3 \
  "$source_dir/tests/fuzz/libfuzzer_scene_reader.cpp" "$source_dir/tests/fuzz/scene_reader_target.cpp" \
  "$source_dir/src/scene/scene.cpp" "$source_dir/src/isph/boundaries/geometry.cpp" -o "$exe"
cp "$source_dir"/tests/fuzz_corpus/*.json "$source_dir"/reproduce/scenes/*.json "$work/corpus/"
cd "$work"
"$exe" -runs="$runs" -max_len=8192 -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 corpus
