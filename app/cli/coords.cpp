// `cagelab coords`: the table of coordinate types, one line each (token, what it guarantees, the
// parameters it takes, its label and paper), so that scripts can list what every --coords accepts; with
// --cage, also the columns a weights file of each type holds for that cage.
#include <iostream>
#include <memory>

#include "app/cli/cli.h"
#include "app/cli/output.h"
#include "cagelab/binding_layout.h"
#include "cagelab/io/read_mesh.h"

namespace cagelab::app {
namespace {

struct CoordsArgs {
  bool tokens_only = false;
  std::string cage;
};

int run_coords(const CoordsArgs& a) {
  Mesh cage;
  if (!a.cage.empty()) {
    const Status s = read_mesh(a.cage, cage);
    if (!s) return fail(s);
  }
  const bool tokens_only = a.tokens_only;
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
              << "\t" << t.reference << "\tquads=" << (t.quads ? "yes" : "no");
    if (!a.cage.empty()) std::cout << "\tcolumns=" << vertex_columns(t.kind, cage) + face_columns(t.kind, cage);
    std::cout << "\n";
  }
  return 0;
}

}  // namespace

void add_coords_command(CLI::App& cli, CommandRunner& run) {
  auto args = std::make_shared<CoordsArgs>();
  CLI::App* c = cli.add_subcommand("coords", "List the coordinate types --coords accepts, with their guarantees");
  c->add_flag("--tokens", args->tokens_only, "Print only the tokens, one per line");
  c->add_option("--cage", args->cage, "Also print the columns per line of each type's weights file for this cage");
  c->callback([args, &run] { run = [args] { return run_coords(*args); }; });
}

}  // namespace cagelab::app
