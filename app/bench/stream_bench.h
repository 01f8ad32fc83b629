#pragma once
// cagelab-bench rows for files and one-pose commands: MB/s of reading and writing a big OBJ (and OFF,
// ascii PLY) and a big weights file, and the one-pose deformation with stored weights against the
// streamed one (stream_bind.h): time and peak memory, each in a fresh child process, beside the targets.
#include <functional>

#include "cagelab/mesh.h"

namespace cagelab::app {

/// Starts the peak memory (VmHWM) again from the current resident set (a forked child inherits its
/// parent's peak); false when the system does not allow it.
bool reset_peak_memory();
/// Peak resident memory of this process since the last reset_peak_memory, in MB (VmHWM).
double peak_memory_mb();

/// Runs a measurement in a fresh child process and returns its two numbers (false when it failed).
using ChildRunner = std::function<bool(const std::function<bool(double& a, double& b)>& measure, double& a, double& b)>;

/// Prints the rows. The files are generated in a temporary folder and removed; `quick` shrinks them
/// (a few MB). The deformation uses Green coordinates of `character` in `cage` on `threads` threads,
/// each mode through `in_child`.
void bench_streaming(const Mesh& character, const Mesh& cage, int threads, bool quick, const ChildRunner& in_child);

}  // namespace cagelab::app
