#pragma once
// `cagelab compare`: binds one character to one cage with several coordinate types and prints, per
// type, bind time, weight memory and the metrics of cagelab/metrics.h (table, CSV or JSON).
#include <CLI/CLI.hpp>

#include "app/cli/cli.h"

namespace cagelab::app {

void add_compare_command(CLI::App& cli, CommandRunner& run);  // compare              (cli_compare.cpp)

}  // namespace cagelab::app
