#include "app/cli/output.h"

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <iostream>
#include <memory>

namespace cagelab::app {

int fail(const Status& s) {
  std::cerr << "cagelab: " << s.message << "\n";
  return 1;
}

void print_warnings(const Status& s) {
  for (const std::string& w : s.warnings) std::cerr << "cagelab: warning: " << w << "\n";
}

Progress stderr_progress(const std::string& what, bool terminal_only) {
  const bool tty = ::isatty(2);
  if (!tty && terminal_only) return no_progress();
  auto last = std::make_shared<int>(-1);
  const auto start = std::chrono::steady_clock::now();
  return [=](double f) {
    const int pct = static_cast<int>(f * 100.0);
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (elapsed < 0.3 && f < 1.0) return true;
    if (*last < 0 && f >= 1.0) return true;  // finished before the first report
    if (tty ? pct != *last : pct / 10 != *last / 10 || *last < 0) {
      if (tty)
        std::fprintf(stderr, "\r%s %3d%%%s", what.c_str(), pct, f >= 1.0 ? "\n" : "");
      else
        std::fprintf(stderr, "%s %d%%\n", what.c_str(), pct);
      *last = pct;
    }
    return true;
  };
}

}  // namespace cagelab::app
