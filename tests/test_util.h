#pragma once
// Helpers shared by the tests: where the datasets are, and how to skip without them.
#include <sched.h>
#include <stdlib.h>
#include <sys/mount.h>

#include <Eigen/Core>

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "test_skip.h"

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

/// A fresh folder under the system's temporary folder, removed with everything in it (read-only
/// entries included) on destruction.
struct TempDir {
  std::filesystem::path path;
  TempDir() {
    std::string t = (std::filesystem::temp_directory_path() / "cagelab_test_XXXXXX").string();
    REQUIRE(::mkdtemp(&t[0]) != nullptr);
    path = t;
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::permissions(path, std::filesystem::perms::owner_all, std::filesystem::perm_options::add, ec);
    std::filesystem::remove_all(path, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  std::string file(const std::string& name) const { return (path / name).string(); }
};

/// Largest absolute entry (a plain loop: GCC 12 warns falsely on Eigen's AVX-512 max reduction).
inline double max_abs(const Eigen::MatrixXd& M) {
  double m = 0;
  for (Eigen::Index j = 0; j < M.cols(); ++j)
    for (Eigen::Index i = 0; i < M.rows(); ++i) m = std::max(m, std::abs(M(i, j)));
  return m;
}

/// Same shape and the same bits.
inline bool bit_equal(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return a.rows() == b.rows() && a.cols() == b.cols() &&
         std::memcmp(a.data(), b.data(), sizeof(double) * static_cast<size_t>(a.size())) == 0;
}

/// The names in a folder, sorted (to check that no temporary file is left behind).
inline std::vector<std::string> listing(const std::filesystem::path& folder) {
  std::vector<std::string> names;
  for (const auto& e : std::filesystem::directory_iterator(folder)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

/// A tmpfs of `size` (e.g. "64k") mounted over `folder` in a private mount namespace of this process
/// (invisible outside it), unmounted again on destruction. ok() is false, and nothing is mounted,
/// without the privileges for it (ordinary users, most CI runners): the caller skips.
class PrivateTmpfs {
 public:
  PrivateTmpfs(const std::string& folder, const char* size) : folder_(folder) {
    const std::string options = std::string("size=") + size;
    ok_ = ::unshare(CLONE_NEWNS) == 0 && ::mount(nullptr, "/", nullptr, MS_REC | MS_PRIVATE, nullptr) == 0 &&
          ::mount("tmpfs", folder.c_str(), "tmpfs", 0, options.c_str()) == 0;
  }
  ~PrivateTmpfs() {
    if (ok_) ::umount2(folder_.c_str(), MNT_DETACH);
  }
  PrivateTmpfs(const PrivateTmpfs&) = delete;
  PrivateTmpfs& operator=(const PrivateTmpfs&) = delete;
  bool ok() const { return ok_; }
  /// Makes it read-only.
  bool remount_read_only() { return ::mount(nullptr, folder_.c_str(), nullptr, MS_REMOUNT | MS_RDONLY, nullptr) == 0; }

 private:
  std::string folder_;
  bool ok_ = false;
};

}  // namespace cagelab_test

/// Skips the rest of a test case, with a message, when ../shared/data is absent.
#define CAGELAB_REQUIRE_SHARED_DATA()                                                    \
  do {                                                                                   \
    if (!cagelab_test::have_shared_data())                                               \
      CAGELAB_SKIP(CAGELAB_SHARED_DATA << " is absent (research datasets not present)"); \
  } while (0)
