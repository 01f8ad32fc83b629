// `cagelab coords`: the table of coordinate types, one line each (token, what it guarantees, the
// parameters it takes, its label and paper), so that scripts can list what every --coords accepts.
#include <iostream>
#include <memory>

#include "app/cli/cli.h"
#include "cagelab/coord_types.h"

namespace cagelab::app {
namespace {

int run_coords(bool tokens_only) {
  for (const CoordType& t : coord_types()) {
    if (tokens_only) {
      std::cout << t.token << "\n";
      continue;
    }
    std::string params;
    for (const CoordParam& p : coord_params())
      if (t.takes(p.id)) params += std::string(params.empty() ? "" : ",") + "--" + p.key;
    std::cout << t.token << "\t" << t.label << "\tface_terms=" << (t.face_terms ? "yes" : "no")
              << "\tgrid=" << (t.on_grid ? "yes" : "no") << "\tnon_negative=" << holds_word(t.non_negative)
              << "\tlinear_precision=" << holds_word(t.linear_precision)
              << "\tinterpolating=" << holds_word(t.interpolating) << "\tparams=" << (params.empty() ? "-" : params)
              << "\t" << t.reference << "\n";
  }
  return 0;
}

}  // namespace

void add_coords_command(CLI::App& cli, CommandRunner& run) {
  auto tokens_only = std::make_shared<bool>(false);
  CLI::App* c = cli.add_subcommand("coords", "List the coordinate types --coords accepts, with their guarantees");
  c->add_flag("--tokens", *tokens_only, "Print only the tokens, one per line");
  c->callback([tokens_only, &run] { run = [tokens_only] { return run_coords(*tokens_only); }; });
}

}  // namespace cagelab::app
