#pragma once
// Skipping a test case that cannot run here (no display, no ../shared/data): the executable then exits
// with kSkipExitCode unless something failed, and ctest shows the test file as skipped, not passed.
#include <catch2/catch.hpp>
#include <sstream>
#include <string>

namespace cagelab_test {

/// The exit code of a run in which a test case skipped and none failed (SKIP_RETURN_CODE in
/// tests/CMakeLists.txt, and the shell tests' skip code).
constexpr int kSkipExitCode = 77;

/// Records that the running test case skips the rest of its checks, and prints
/// "SKIPPED: <test case>: <reason>" (defined in catch_main.cpp).
void skip_test_case(const std::string& reason);

}  // namespace cagelab_test

/// Skips the rest of the running test case; `message` is streamed like Catch's INFO.
#define CAGELAB_SKIP(message)                                 \
  do {                                                        \
    std::ostringstream cagelab_skip_reason_;                  \
    cagelab_skip_reason_ << message;                          \
    cagelab_test::skip_test_case(cagelab_skip_reason_.str()); \
    return;                                                   \
  } while (0)
