// cagelab.compare: the numbers of `cagelab compare`, one dict per coordinate type.
#include "app/python/py_common.h"
#include "cagelab/bind.h"
#include "cagelab/compare_coordinates.h"
#include "cagelab/coord_types.h"

namespace cagelab::python {
namespace {

std::vector<CoordKind> kinds_argument(const py::object& coords) {
  std::vector<CoordKind> kinds;
  if (py::isinstance<py::str>(coords) && coords.cast<std::string>() == "all") {
    for (const CoordType& t : coord_types()) kinds.push_back(t.kind);
    return kinds;
  }
  if (py::isinstance<py::str>(coords))
    throw py::value_error("coords must be 'all' or a list of types, e.g. ['mvc', 'green']");
  for (const py::handle& c : coords) {
    const CoordKind k = coord_kind_argument(py::str(c));
    if (std::find(kinds.begin(), kinds.end(), k) != kinds.end())
      throw py::value_error(std::string("coords: ") + coord_kind_name(k) + " is listed twice");
    kinds.push_back(k);
  }
  if (kinds.empty()) throw py::value_error("coords: give at least one of " + coord_tokens() + " (or 'all')");
  return kinds;
}

py::dict row_dict(const CoordComparison& r) {
  py::dict d;
  for (const ComparisonNumber& n : comparison_numbers(r))
    d[n.key] = !n.present  ? py::object(py::none())
               : n.integer ? py::object(py::int_(static_cast<long long>(n.value)))
                           : py::object(py::float_(n.value));
  py::list profile;
  for (double x : r.metrics.locality_falloff_profile) profile.append(x);
  d["locality_falloff_profile"] = profile;
  for (const ComparisonGuarantee& g : comparison_guarantees(r.kind)) d[g.key] = holds_word(g.holds);
  return d;
}

py::dict compare_from_python(const py::object& character, const py::object& cage, const py::object& coords,
                             const py::object& pose, int threads, const py::object& progress,
                             const py::kwargs& params) {
  const std::vector<CoordKind> kinds = kinds_argument(coords);
  const BindOptions options = bind_options_argument(threads, params);
  const Mesh ch = mesh_argument(character, "character"), cg = mesh_argument(cage, "cage");
  Eigen::MatrixXd P;
  if (!pose.is_none()) {
    const std::string shape = std::to_string(cg.vertex_count()) + "×3 (one row per cage vertex)";
    P = points_from_array(py::isinstance<Mesh>(pose) ? py::object(pose.attr("V")) : pose, "pose", cg.vertex_count(),
                          shape.c_str());
  }
  PythonProgress p(progress);
  std::vector<CoordComparison> rows;
  Status s;
  {
    py::gil_scoped_release release;
    size_t step = 0;
    const double n = static_cast<double>(kinds.size());
    s = compare_coordinates(
        ch, cg, kinds, pose.is_none() ? nullptr : &P,
        [&](CoordKind kind, Binding& b) {
          const double begin = static_cast<double>(step++) / n;
          return cagelab::bind(ch, cg, kind, b, p.progress(begin, begin + 1.0 / n), options);
        },
        rows);
  }
  p.finish(s);
  py::dict out;
  for (const CoordComparison& r : rows) out[coord_kind_name(r.kind)] = row_dict(r);
  return out;
}

}  // namespace

void add_compare_functions(py::module_& m) {
  m.def("compare", &compare_from_python, py::arg("character"), py::arg("cage"), py::arg("coords") = "all",
        py::arg("pose") = py::none(), py::arg("threads") = 0, py::arg("progress") = py::none(),
        R"(compare(character, cage, coords='all', pose=None, threads=0, progress=None, **params) -> dict

Binds character (a Mesh) to cage (a Mesh) with each type of coords ('all' or a list of tokens, e.g.
['mvc', 'green']) and measures each binding as `cagelab compare --json` does. Returns
{token: metrics}, in the order of coords, each metrics a dict of: bind_seconds, weight_bytes,
min_weight, negative_share, locality_support_share, locality_falloff_radius,
locality_falloff_mean_distance, smoothness_dirichlet (mean Dirichlet energy of the weight fields on
the character's surface), rest_error (largest distance from the character at rest / its bbox
diagonal), pose_max_diff and pose_rms_diff (with a pose: distances of the deformation from the first
type's / bbox diagonal; None without), locality_falloff_profile (mean weight per distance band of
width 0.1 bbox diagonals, NaN for an empty band), and the type's guarantees non_negative,
linear_precision, interpolating ('exact', 'approx' or 'no').

pose: a posed cage, #C×3 array or Mesh. threads, progress (over all the types) and params as for
bind(). Raises cagelab.Error with the type's token for a failed bind ('harmonic: cancelled' is
cagelab.Cancelled).)");
}

}  // namespace cagelab::python
