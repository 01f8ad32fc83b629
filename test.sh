#!/usr/bin/env bash
# The whole check, as CI runs it: installs what is missing, checks the formatting, builds everything
# (Release), runs every test through ctest, runs the readers' fuzzers, then builds and runs the core
# tests again under AddressSanitizer + UndefinedBehaviorSanitizer. Ends with the time of each stage.
#
#   ./test.sh                  # everything
#   CAGELAB_SANITIZE_ALL=1 ./test.sh   # the sanitizers on every core test, not only the lean set
set -euo pipefail
cd "$(dirname "$0")"
jobs=$(nproc)
start=$SECONDS
times=()
stage() {  # stage NAME COMMAND...: runs COMMAND and records how long it took
  local name="$1" t0=$SECONDS
  shift
  echo "== $name" >&2
  "$@"
  times+=("$(printf '  %-38s %5d s' "$name" $((SECONDS - t0)))")
}
summary() {
  local rc=$?
  echo >&2
  echo "Stage times (${jobs} cores):" >&2
  printf '%s\n' "${times[@]}" >&2
  printf '  %-38s %5d s (%d min %d s)%s\n' "total" $((SECONDS - start)) $(((SECONDS - start) / 60)) \
    $(((SECONDS - start) % 60)) "$([ $rc -eq 0 ] && echo "" || echo ", FAILED")" >&2
}
trap summary EXIT

configure_release() { cmake -S . -B build -DCMAKE_BUILD_TYPE=Release > /dev/null; }
build_release() { cmake --build build --parallel "$jobs"; }
run_ctest() {
  # GUI tests need a display: run them under a virtual X server with Mesa's software OpenGL.
  export LIBGL_ALWAYS_SOFTWARE=1
  if [ -z "${DISPLAY:-}" ] && command -v xvfb-run > /dev/null; then
    xvfb-run -a -s "-screen 0 1600x1000x24" ctest --test-dir build --output-on-failure --parallel "$jobs"
  else
    ctest --test-dir build --output-on-failure --parallel "$jobs"
  fi
}
# -O1 -g1: quick to build, still line numbers in every report. The lean set (tests/CMakeLists.txt) is
# the core tests of everything that parses files or indexes raw memory.
configure_sanitize() {
  cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1" \
    -DCAGELAB_SANITIZE=ON -DCAGELAB_SANITIZE_ALL="${CAGELAB_SANITIZE_ALL:-OFF}" -DCAGELAB_BUILD_APP=OFF > /dev/null
}
build_sanitize() { cmake --build build-asan --parallel "$jobs" --target cagelab_core_tests; }
run_sanitize() {
  ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 ctest --test-dir build-asan --output-on-failure \
    --parallel "$jobs"
}

stage "install missing packages" third_party/install-deps.sh
stage "formatting (clang-format)" tests/check_format.sh
stage "configure" configure_release
stage "build (Release)" build_release
stage "ctest (Release)" run_ctest
# The readers under libFuzzer (clang), 20 s each, all at once; `tests/fuzz/run.sh 3600` for a long campaign.
stage "fuzzers (build + 20 s)" tests/fuzz/run.sh 20
stage "configure (sanitizers)" configure_sanitize
stage "build (ASan + UBSan)" build_sanitize
stage "ctest (ASan + UBSan)" run_sanitize
