#pragma once
// Helpers shared by the tests: where the datasets are, and how to skip without them.
#include <algorithm>
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace cagelab_test {

/// ../shared/data beside the repository (research datasets, never copied into the repository).
inline std::string shared_data(const std::string& rel = "") { return std::string(CAGELAB_SHARED_DATA) + "/" + rel; }
inline bool have_shared_data() { return std::filesystem::is_directory(CAGELAB_SHARED_DATA); }
/// tests/data of this repository.
inline std::string test_data(const std::string& rel = "") { return std::string(CAGELAB_TEST_DATA) + "/" + rel; }

/// A file's bytes ("" when it cannot be read).
inline std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// The names in a folder, sorted (to check that no temporary file is left behind).
inline std::vector<std::string> listing(const std::filesystem::path& folder) {
  std::vector<std::string> names;
  for (const auto& e : std::filesystem::directory_iterator(folder)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

}  // namespace cagelab_test

/// Skips the rest of a test case, with a message, when ../shared/data is absent.
#define CAGELAB_REQUIRE_SHARED_DATA()                                                          \
  do {                                                                                         \
    if (!cagelab_test::have_shared_data()) {                                                   \
      WARN("skipped: " << CAGELAB_SHARED_DATA << " is absent (research datasets not present)"); \
      SUCCEED();                                                                               \
      return;                                                                                  \
    }                                                                                          \
  } while (0)
