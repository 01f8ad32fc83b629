#!/usr/bin/env bash
# Installs what is missing, builds everything, runs every test through ctest, then the core tests
# again in an AddressSanitizer + UndefinedBehaviorSanitizer build.
set -euo pipefail
cd "$(dirname "$0")"
third_party/install-deps.sh
jobs=$(nproc)
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build --parallel "$jobs"
# GUI tests need a display: run them under a virtual X server with Mesa's software OpenGL.
export LIBGL_ALWAYS_SOFTWARE=1
if [ -z "${DISPLAY:-}" ] && command -v xvfb-run >/dev/null; then
  xvfb-run -a -s "-screen 0 1600x1000x24" ctest --test-dir build --output-on-failure --parallel "$jobs"
else
  ctest --test-dir build --output-on-failure --parallel "$jobs"
fi
# The readers under libFuzzer (clang), 20 s each; `tests/fuzz/run.sh 3600` for a long campaign.
tests/fuzz/run.sh 20
# -O1 -g1: quick to build, still line numbers in every report.
cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1" \
  -DCAGELAB_SANITIZE=ON -DCAGELAB_BUILD_APP=OFF >/dev/null
cmake --build build-asan --parallel "$jobs" --target cagelab_core_tests
ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 ctest --test-dir build-asan --output-on-failure \
  --parallel "$jobs"
