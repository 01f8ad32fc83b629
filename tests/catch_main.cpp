// Catch's own main, except that a run in which a test case skipped and none failed exits with
// kSkipExitCode, which ctest reports as skipped (Catch 2 has no skip of its own).
#define CATCH_CONFIG_RUNNER
#include <catch2/catch.hpp>
#include <iostream>
#include <string>

#include "test_skip.h"

namespace {
int skipped_test_cases = 0;
}  // namespace

void cagelab_test::skip_test_case(const std::string& reason) {
  ++skipped_test_cases;
  std::cout << "SKIPPED: " << Catch::getResultCapture().getCurrentTestName() << ": " << reason << std::endl;
  WARN("skipped: " << reason);
  SUCCEED();  // a skipped test case is not one without assertions
}

int main(int argc, char* argv[]) {
  const int failed = Catch::Session().run(argc, argv);
  // Catch returns the number of failed assertions: never let a failure read as a skip.
  if (failed != 0) return failed == cagelab_test::kSkipExitCode ? cagelab_test::kSkipExitCode + 1 : failed;
  return skipped_test_cases > 0 ? cagelab_test::kSkipExitCode : 0;
}
