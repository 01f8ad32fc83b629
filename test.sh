#!/usr/bin/env bash
# The whole check, as CI runs it: installs what is missing, checks the formatting, builds everything
# (Release), runs every test through ctest, runs the readers' fuzzers, then builds and runs the core
# tests again under AddressSanitizer + UndefinedBehaviorSanitizer (built while the Release tests and the
# fuzzers run). Ends with the time of each stage.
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
  if [ -n "${sanitize_pid:-}" ] && kill -0 "$sanitize_pid" 2> /dev/null; then kill -- -"$sanitize_pid" 2> /dev/null; fi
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
# clang (as the fuzzers), -O1 -g1: quick to build (clang's sanitizers take about 60% of GCC's time on
# the kernels), still line numbers in every report. The lean set (tests/CMakeLists.txt) is the core
# tests of everything that parses files or indexes raw memory.
configure_sanitize() {
  local cxx
  cxx="$(command -v clang++-14 || command -v clang++ || command -v c++)"
  CXX="$cxx" cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1" \
    -DCAGELAB_SANITIZE=ON -DCAGELAB_SANITIZE_ALL="${CAGELAB_SANITIZE_ALL:-OFF}" -DCAGELAB_BUILD_APP=OFF > /dev/null
}
build_sanitize() { cmake --build build-asan --parallel "$jobs" --target cagelab_core_tests; }
# The sanitizer build runs beside the Release tests and the fuzzers, which leave cores idle while
# they wait on processes and windows; its output goes to build-asan/build.log.
start_sanitize_build() {
  mkdir -p build-asan
  set -m  # its own process group, so that an early exit stops the whole build
  (configure_sanitize && build_sanitize) > build-asan/build.log 2>&1 &
  sanitize_pid=$!
  set +m
}
finish_sanitize_build() {
  if ! wait "$sanitize_pid"; then
    tail -n 60 build-asan/build.log >&2
    echo "the sanitizer build failed (whole log: build-asan/build.log)" >&2
    return 1
  fi
}
run_sanitize() {
  ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 ctest --test-dir build-asan --output-on-failure \
    --parallel "$jobs"
}

stage "install missing packages" third_party/install-deps.sh
stage "formatting (clang-format)" tests/check_format.sh
stage "configure" configure_release
stage "build (Release)" build_release
start_sanitize_build
stage "ctest (Release; ASan build beside)" run_ctest
# The readers under libFuzzer (clang), 10 s each, all at once; `tests/fuzz/run.sh 3600` for a long campaign.
stage "fuzzers (build + 10 s; ASan build beside)" tests/fuzz/run.sh 10
stage "ASan + UBSan build, rest" finish_sanitize_build
stage "ctest (ASan + UBSan)" run_sanitize
