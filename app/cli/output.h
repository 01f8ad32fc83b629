#pragma once
// What the command-line subcommands print on stderr: the one-line failure, warnings, progress.
#include <string>

#include "cagelab/progress.h"
#include "cagelab/status.h"

namespace cagelab::app {

/// Prints "cagelab: <message>" on stderr; returns the exit code 1.
int fail(const Status& s);

/// Prints each of the status's warnings on stderr.
void print_warnings(const Status& s);

/// Progress of `what` on stderr: a rewritten line on a terminal, otherwise a line every 10% (or
/// nothing when `terminal_only`). Quiet for jobs that finish within 0.3 s.
Progress stderr_progress(const std::string& what, bool terminal_only = false);

}  // namespace cagelab::app
