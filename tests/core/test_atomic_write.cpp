// Atomic writes: a failed save (writer error, exception, full disk, unwritable folder) leaves the old
// file byte-identical and no temporary file behind.
#include <signal.h>
#include <stdlib.h>
#include <sched.h>
#include <sys/mount.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "cagelab/io/atomic_write.h"
#include "cagelab/io/write_mesh.h"
#include "cagelab/weights_io.h"
#include "test_util.h"

using cagelab::Status;
using cagelab::write_file_atomically;
namespace fs = std::filesystem;

using cagelab_test::TempDir;

namespace {

using cagelab_test::listing;
using cagelab_test::slurp;

const std::string kOld = "old content\nsecond line\n";

}  // namespace

TEST_CASE("atomic write: success replaces the file and keeps its permissions", "[io]") {
  TempDir dir;
  const std::string p = dir.file("doc.txt");
  REQUIRE(write_file_atomically(p, kOld).ok);
  CHECK(slurp(p) == kOld);
  ::chmod(p.c_str(), 0640);
  REQUIRE(write_file_atomically(p, [](std::ostream& os) {
            for (int i = 0; i < 100000; ++i) os << i << '\n';  // bigger than the stream buffer
            return true;
          }).ok);
  const std::string now = slurp(p);
  CHECK(now.size() > 500000);
  CHECK(now.substr(0, 4) == "0\n1\n");
  struct stat st;
  REQUIRE(::stat(p.c_str(), &st) == 0);
  CHECK((st.st_mode & 0777) == 0640);
  CHECK(listing(dir.path) == std::vector<std::string>{"doc.txt"});
}

TEST_CASE("atomic write: a writer that fails midway leaves the old file", "[io]") {
  TempDir dir;
  const std::string p = dir.file("doc.txt");
  REQUIRE(write_file_atomically(p, kOld).ok);
  Status s = write_file_atomically(p, [](std::ostream& os) {
    os << std::string(1 << 20, 'x');  // enough to reach the disk before failing
    return false;
  });
  CHECK_FALSE(s.ok);
  CHECK_THAT(s.message, Catch::Contains(p));
  CHECK(slurp(p) == kOld);
  CHECK(listing(dir.path) == std::vector<std::string>{"doc.txt"});

  s = write_file_atomically(p, [](std::ostream& os) -> bool {
    os << "partial";
    throw std::runtime_error("boom");
  });
  CHECK_FALSE(s.ok);
  CHECK_THAT(s.message, Catch::Contains("boom"));
  CHECK(slurp(p) == kOld);
  CHECK(listing(dir.path) == std::vector<std::string>{"doc.txt"});

  s = write_file_atomically(p, [](std::ostream& os) {
    os.setstate(std::ios::badbit);  // a stream error reported only through the stream
    return true;
  });
  CHECK_FALSE(s.ok);
  CHECK(slurp(p) == kOld);
  CHECK(listing(dir.path) == std::vector<std::string>{"doc.txt"});
}

TEST_CASE("atomic write: a full disk leaves the old file", "[io]") {
  // A file-size limit makes write() fail with EFBIG exactly as a full disk fails with ENOSPC.
  TempDir dir;
  const std::string p = dir.file("big.txt");
  REQUIRE(write_file_atomically(p, kOld).ok);
  struct rlimit old_limit;
  REQUIRE(::getrlimit(RLIMIT_FSIZE, &old_limit) == 0);
  auto old_handler = ::signal(SIGXFSZ, SIG_IGN);
  struct rlimit lim = old_limit;
  lim.rlim_cur = 64 * 1024;
  REQUIRE(::setrlimit(RLIMIT_FSIZE, &lim) == 0);
  Status s = write_file_atomically(p, [](std::ostream& os) {
    const std::string chunk(4096, 'y');
    for (int i = 0; i < 100 && os; ++i) os << chunk;
    return bool(os);
  });
  // Also through the mesh and weights writers.
  cagelab::Mesh m;
  m.V = Eigen::MatrixXd::Random(20000, 3);
  m.F = Eigen::MatrixXi::Zero(10, 3);
  Status sm = cagelab::write_mesh(p, m);
  Status sw = cagelab::write_weights(p, Eigen::MatrixXd::Random(300, 100));
  ::setrlimit(RLIMIT_FSIZE, &old_limit);
  ::signal(SIGXFSZ, old_handler);
  CHECK_FALSE(s.ok);
  CHECK_THAT(s.message, Catch::Contains(p));
  CHECK_THAT(s.message, Catch::Contains("too large"));  // strerror(EFBIG)
  CHECK_FALSE(sm.ok);
  CHECK_FALSE(sw.ok);
  CHECK_THAT(sw.message, Catch::Contains(p));
  CHECK(slurp(p) == kOld);
  CHECK(listing(dir.path) == std::vector<std::string>{"big.txt"});
}

TEST_CASE("atomic write: an unwritable folder is reported and changes nothing", "[io]") {
  TempDir dir;
  const std::string p = dir.file("doc.txt");
  REQUIRE(write_file_atomically(p, kOld).ok);
  // A path through a regular file can never be created, even by root.
  Status s = write_file_atomically(dir.file("doc.txt/inner.txt"), kOld);
  CHECK_FALSE(s.ok);
  CHECK_THAT(s.message, Catch::Contains("doc.txt/inner.txt"));
  s = write_file_atomically(dir.file("no/such/folder.txt"), kOld);
  CHECK_FALSE(s.ok);
  CHECK_THAT(s.message, Catch::Contains("no/such/folder.txt"));
  s = write_file_atomically(dir.path.string(), kOld);  // a directory as the target
  CHECK_FALSE(s.ok);
  CHECK_THAT(s.message, Catch::Contains("is a directory"));

  // A read-only folder (root ignores permissions, so this part is only meaningful for other users).
  REQUIRE(::chmod(dir.path.c_str(), 0555) == 0);
  const bool enforced = ::access(dir.path.c_str(), W_OK) != 0;
  s = write_file_atomically(p, "new content\n");
  ::chmod(dir.path.c_str(), 0755);
  if (enforced) {
    CHECK_FALSE(s.ok);
    CHECK_THAT(s.message, Catch::Contains(p));
    CHECK(slurp(p) == kOld);
  } else {
    WARN("running as root: a read-only folder cannot be simulated by permissions");
    CHECK(s.ok);
  }
  CHECK(listing(dir.path) == std::vector<std::string>{"doc.txt"});
}

TEST_CASE("atomic write: through a symbolic link the link survives", "[io]") {
  TempDir dir;
  const std::string real = dir.file("real.txt"), link = dir.file("link.txt");
  REQUIRE(write_file_atomically(real, kOld).ok);
  fs::create_symlink(real, link);
  REQUIRE(write_file_atomically(link, "via link\n").ok);
  CHECK(fs::is_symlink(link));
  CHECK(slurp(real) == "via link\n");
  CHECK(listing(dir.path) == std::vector<std::string>{"link.txt", "real.txt"});
}

TEST_CASE("atomic write: on a tiny tmpfs, full and then read-only", "[io]") {
  TempDir dir;
  cagelab_test::PrivateTmpfs tmpfs(dir.path.string(), "64k");
  if (!tmpfs.ok()) CAGELAB_SKIP("cannot mount a tmpfs here (needs CAP_SYS_ADMIN)");
  const std::string p = dir.file("doc.txt");
  REQUIRE(write_file_atomically(p, kOld).ok);
  Status s = write_file_atomically(p, [](std::ostream& os) {
    const std::string chunk(4096, 'z');
    for (int i = 0; i < 64 && os; ++i) os << chunk;  // 256 KB into a 64 KB file system
    return bool(os);
  });
  CHECK_FALSE(s.ok);
  CHECK_THAT(s.message, Catch::Contains(p));
  CHECK_THAT(s.message, Catch::Contains("No space left on device"));
  CHECK(slurp(p) == kOld);
  CHECK(listing(dir.path) == std::vector<std::string>{"doc.txt"});
  // Room again once the failed temporary is gone: a small write succeeds.
  REQUIRE(write_file_atomically(p, "fits\n").ok);
  CHECK(slurp(p) == "fits\n");

  REQUIRE(tmpfs.remount_read_only());
  s = write_file_atomically(p, "read-only\n");
  CHECK_FALSE(s.ok);
  CHECK_THAT(s.message, Catch::Contains(p));
  CHECK_THAT(s.message, Catch::Contains("Read-only file system"));
  CHECK(slurp(p) == "fits\n");
  CHECK(listing(dir.path) == std::vector<std::string>{"doc.txt"});
}
