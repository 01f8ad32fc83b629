// cagelab.bind, cagelab.Binding, load_weights and the table of coordinate types.
#include "app/python/py_common.h"
#include "cagelab/bind.h"
#include "cagelab/coord_types.h"
#include "cagelab/fit_pose.h"
#include "cagelab/read_binding.h"
#include "cagelab/weights_io.h"

namespace cagelab::python {

CoordKind coord_kind_argument(const std::string& token) {
  CoordKind k = CoordKind::None;
  if (!parse_coord_kind(token, k) || k == CoordKind::None)
    throw py::value_error("coords: unknown coordinates '" + token + "' (use " + coord_tokens() + ")");
  return k;
}

BindOptions bind_options_argument(int threads, const py::kwargs& params) {
  if (threads < 0) throw py::value_error("threads must be 0 (all cores) or more");
  BindOptions o;
  o.threads = threads;
  for (const auto& item : params) {
    const std::string key = py::str(item.first);
    const CoordParam* param = nullptr;
    std::string keys;
    for (const CoordParam& p : coord_params()) {
      if (key == p.key) param = &p;
      keys += (keys.empty() ? "" : ", ") + std::string(p.key);
    }
    if (!param) throw py::type_error("unexpected keyword argument '" + key + "' (the parameters are: " + keys + ")");
    if (py::isinstance<py::bool_>(item.second) ||
        !(py::isinstance<py::int_>(item.second) || py::isinstance<py::float_>(item.second)))
      throw py::type_error(key + " must be a number");
    const double v = item.second.cast<double>();
    const std::string bad = check_coord_param(param->id, v);
    if (!bad.empty()) throw py::value_error(bad);
    o.params[param->id] = v;
  }
  return o;
}

namespace {

using namespace pybind11::literals;

Binding bind_from_python(const py::object& character, const py::object& cage, const std::string& coords, int threads,
                         const py::object& progress, const py::kwargs& params) {
  const CoordKind kind = coord_kind_argument(coords);
  const BindOptions options = bind_options_argument(threads, params);
  // Copies: another Python thread may assign new arrays to the meshes while the GIL is released.
  const Mesh ch = mesh_argument(character, "character"), cg = mesh_argument(cage, "cage");
  PythonProgress p(progress);
  Binding out;
  Status s;
  {
    py::gil_scoped_release release;
    s = cagelab::bind(ch, cg, kind, out, p.progress(), options);
  }
  p.finish(s);
  return out;
}

/// The posed cage of a deform() call: an array or a Mesh (its V), #C×3.
Eigen::MatrixXd pose_argument(const py::object& P, long cage_vertices) {
  const std::string shape = std::to_string(cage_vertices) + "×3 (one row per cage vertex)";
  return points_from_array(py::isinstance<Mesh>(P) ? py::object(P.attr("V")) : P, "P", cage_vertices, shape.c_str());
}

/// A 1-D array-like of integer indices (vertex numbers), as int64.
std::vector<long> index_list(const py::object& obj, const char* name) {
  const py::array a = py::array::ensure(obj);
  if (!a || a.ndim() != 1 || (a.size() > 0 && a.dtype().kind() != 'i' && a.dtype().kind() != 'u'))
    throw py::value_error(std::string(name) + " must be a 1-D sequence of integer indices");
  const auto v = py::array_t<long long, py::array::c_style | py::array::forcecast>::ensure(a);
  std::vector<long> out;
  for (py::ssize_t i = 0; i < v.size(); ++i) out.push_back(static_cast<long>(v.data()[i]));
  return out;
}

/// Binding.fit_pose: the pins as fit_pose takes them, then the pose (Error for a refused input).
py::array fit_pose_from_python(const Binding& b, const py::object& indices, const py::object& targets,
                               const py::object& locks, const std::string& prior, double stiffness, int iterations) {
  const std::vector<long> vertices = index_list(indices, "indices");
  const std::string shape = std::to_string(vertices.size()) + "×3 (one row per index)";
  const Eigen::MatrixXd T = points_from_array(targets, "targets", static_cast<long>(vertices.size()), shape.c_str());
  std::vector<int> lock_list;
  if (!locks.is_none())
    for (long c : index_list(locks, "locks")) lock_list.push_back(static_cast<int>(c));
  FitPoseOptions o;
  if (prior == "arap")
    o.prior = PosePrior::Arap;
  else if (prior == "laplacian")
    o.prior = PosePrior::Laplacian;
  else
    throw py::value_error("prior must be 'arap' or 'laplacian', not '" + prior + "'");
  o.stiffness = stiffness;
  o.iterations = iterations;
  std::vector<PosePin> pins;
  for (size_t k = 0; k < vertices.size(); ++k) pins.push_back({vertices[k], T.row(static_cast<long>(k))});
  Eigen::MatrixXd P;
  Status s;
  {
    py::gil_scoped_release release;
    s = fit_pose(b, pins, lock_list, o, P);
  }
  check(s);
  return array_from(std::move(P));
}

py::dict param_dict(const CoordParam& p) {
  return py::dict("key"_a = p.key, "label"_a = p.label, "help"_a = p.help, "min"_a = p.min, "max"_a = p.max,
                  "default"_a = p.fallback, "integer"_a = p.integer);
}

py::dict type_dict(const CoordType& t) {
  py::list params;
  for (const CoordParam& p : coord_params())
    if (t.takes(p.id)) params.append(p.key);
  return py::dict("token"_a = t.token, "aliases"_a = py::str(t.aliases).attr("split")(), "label"_a = t.label,
                  "reference"_a = t.reference, "face_terms"_a = t.face_terms, "on_grid"_a = t.on_grid,
                  "params"_a = params, "non_negative"_a = holds_word(t.non_negative),
                  "linear_precision"_a = holds_word(t.linear_precision),
                  "interpolating"_a = holds_word(t.interpolating));
}

/// The entries of a table (coord_types(), coord_params()) as a list of dicts.
template <class Table, class ToDict>
py::list dict_list(const Table& table, ToDict to_dict) {
  py::list l;
  for (const auto& entry : table) l.append(to_dict(entry));
  return l;
}

}  // namespace

void add_binding_functions(py::module_& m) {
  m.def(
      "coord_types", [] { return dict_list(coord_types(), type_dict); },
      R"(coord_types() -> list of dict

The coordinate types bind() accepts, as `cagelab coords` lists them: token (the `coords` argument),
aliases, label, reference (the paper), face_terms (has Psi), on_grid, params (the keyword parameters
it takes), and what it guarantees: non_negative, linear_precision, interpolating ('exact', 'approx'
or 'no').)");
  m.def(
      "coord_params", [] { return dict_list(coord_params(), param_dict); },
      R"(coord_params() -> list of dict

The keyword parameters of bind() and compare() (key, label, help, min, max, default, integer); each
type reads those listed in its coord_types() entry.)");

  py::class_<Binding>(m, "Binding", R"(A character bound to a cage: the weights of one coordinate type.

Made by bind() or load_weights(). W (#V×#C) and Psi (#V×K face columns, for types with face terms) are read-only
numpy views of the binding's own matrices (Fortran order, no copy) that keep it alive.)")
      .def_property_readonly(
          "W", [](py::object self) { return view_of(self.cast<const Binding&>().W(), self); },
          "#V×#C float64 weights (Phi for Green): column j is cage vertex j's weight field")
      .def_property_readonly(
          "Psi",
          [](py::object self) -> py::object {
            const Binding& b = self.cast<const Binding&>();
            if (!has_face_terms(b.kind())) return py::none();
            return view_of(b.Psi(), self);
          },
          "#V×K float64 face weights for types with face terms (Green: K = #CF, one per cage triangle), None for "
          "the others")
      .def_property_readonly(
          "kind", [](const Binding& b) { return std::string(coord_kind_name(b.kind())); },
          "the coordinate type's token ('mvc', 'green', ...)")
      .def_property_readonly(
          "C", [](py::object self) { return view_of(self.cast<const Binding&>().rest_cage(), self); },
          "#C×3 float64 rest cage the weights were computed for")
      .def_property_readonly(
          "CF", [](py::object self) { return view_of(self.cast<const Binding&>().cage_faces(), self); },
          "#CF×3 int32 cage triangles")
      .def_property_readonly("vertex_count", &Binding::vertex_count, "#V, the bound character's vertices")
      .def_property_readonly("cage_vertex_count", &Binding::cage_vertex_count, "#C")
      .def_property_readonly("cage_face_count", &Binding::cage_face_count, "#CF")
      .def(
          "deform",
          [](const Binding& b, const py::object& P, int threads) {
            if (threads < 0) throw py::value_error("threads must be 0 (all cores) or more");
            const Eigen::MatrixXd C = pose_argument(P, b.cage_vertex_count());
            Eigen::MatrixXd V;
            {
              py::gil_scoped_release release;
              V = b.deform(C, threads);
            }
            return array_from(std::move(V));
          },
          py::arg("P"), py::arg("threads") = 0, R"(deform(P, threads=0) -> ndarray

The deformed character, #V×3 float64, for the posed cage P: a #C×3 array (or a Mesh, its V) with the
rest cage's faces. V' = W·P, plus Psi·(s ⊙ N') for Green (N' the posed unit face normals, s the face
stretch). Same result as `cagelab deform`. ValueError when P is not #C×3 or not finite.)")
      .def("fit_pose", &fit_pose_from_python, py::arg("indices"), py::arg("targets"), py::arg("locks") = py::none(),
           py::arg("prior") = "arap", py::arg("stiffness") = FitPoseOptions{}.stiffness,
           py::arg("iterations") = FitPoseOptions{}.iterations,
           R"(fit_pose(indices, targets, locks=None, prior='arap', stiffness=0.001, iterations=200) -> ndarray

The cage pose, #C×3 float64, that moves the character vertices `indices` (k integers, no repeats) to
`targets` (k×3) while the cage stays as rigid as it can (prior 'arap'; 'laplacian' keeps it smooth);
the cage vertices `locks` stay at rest. Same result as `cagelab fit-pose`. cagelab.Error for an index
out of range or repeated; ValueError for arrays of the wrong shape or non-finite targets.)")
      .def(
          "save",
          [](const Binding& b, const std::filesystem::path& path, int threads) {
            if (threads < 0) throw py::value_error("threads must be 0 (all cores) or more");
            Status s;
            {
              py::gil_scoped_release release;
              s = write_weights(path_string(path), b.W(), b.Psi(), threads);
            }
            check(s);
          },
          py::arg("path"), py::arg("threads") = 0, R"(save(path, threads=0)

Writes the weights in the layout of `cagelab weights -o W.txt` (one line per character vertex: W's
row, then Psi's for types with face terms) at full precision, atomically. load_weights() reads it
back bit for bit.)")
      .def("__repr__", [](const Binding& b) {
        return std::string("cagelab.Binding('") + coord_kind_name(b.kind()) + "', " + std::to_string(b.vertex_count()) +
               " vertices, " + std::to_string(b.cage_vertex_count()) + " cage vertices)";
      });

  m.def("bind", &bind_from_python, py::arg("character"), py::arg("cage"), py::arg("coords") = "mvc",
        py::arg("threads") = 0, py::arg("progress") = py::none(),
        R"(bind(character, cage, coords='mvc', threads=0, progress=None, **params) -> Binding

Computes the coordinates of every vertex of character (a Mesh, #V vertices; its faces are not used)
in the closed cage (a Mesh, #C vertices, #CF triangles), as `cagelab weights` does: W is #V×#C, and
Psi #V×K for types with face terms (Green: K = #CF).

coords: a token of coord_types() ('mvc', 'green', 'harmonic', ...).
threads: worker threads, 0 = all cores.
progress: None or a callable taking the fraction done (0 to 1), called from this thread every few
  tens of milliseconds; returning False cancels (cagelab.Cancelled). Ctrl+C stops it too.
params: the types' parameters by key (coord_params()), e.g. grid=32 for harmonic.

The GIL is released while computing. Raises cagelab.Error (the core's message) for an empty or
non-finite cage, or an inward one where the type needs outward faces; ValueError for an unknown type
or a parameter out of range; TypeError for an unknown keyword. What does not stop a bind (an open
cage, character vertices outside it) is reported by check_cage(cage, character).)");

  m.def(
      "load_weights",
      [](const std::filesystem::path& path, const py::object& character, const py::object& cage,
         const py::object& coords, int threads) {
        if (threads < 0) throw py::value_error("threads must be 0 (all cores) or more");
        const CoordKind hint = coords.is_none() ? CoordKind::None : coord_kind_argument(py::str(coords));
        const Mesh ch = mesh_argument(character, "character"), cg = mesh_argument(cage, "cage");
        Binding out;
        Status s;
        {
          py::gil_scoped_release release;
          s = read_binding(path_string(path), ch, cg, out, hint, threads);
        }
        check(s);
        return out;
      },
      py::arg("path"), py::arg("character"), py::arg("cage"), py::arg("coords") = py::none(), py::arg("threads") = 0,
      R"(load_weights(path, character, cage, coords=None, threads=0) -> Binding

Reads a weights file (Binding.save, `cagelab weights`, or the sparse `cage_vertex mesh_vertex weight`
layout) for character (#V vertices) in cage (#C×3, #CF faces): its type is coords when given,
otherwise the first type of the table with the file's shape (#C columns, or #C + #CF with face
terms). Raises cagelab.Error naming the file and line for a missing file or any wrong shape or value.)");
}

}  // namespace cagelab::python
