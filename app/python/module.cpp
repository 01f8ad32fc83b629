// The Python module `cagelab`: its docstring, its exceptions and the conversions every file uses.
#include <cmath>

#include "app/python/py_common.h"

namespace cagelab::python {

void warn(const Status& s) {
  if (s.warnings.empty()) return;
  py::object warnings = py::module_::import("warnings");
  for (const std::string& w : s.warnings) warnings.attr("warn")(w, py::handle(PyExc_UserWarning), 2);
}

void check(const Status& s) {
  if (!s) throw Error(s.message);
  warn(s);
}

namespace {

std::string shape_text(const py::array& a) {
  std::string t;
  for (py::ssize_t d = 0; d < a.ndim(); ++d) t += (d ? "×" : "") + std::to_string(a.shape(d));
  return a.ndim() == 0 ? "a scalar" : t;
}

/// `obj` as a 2-D array of `cols` columns (and `rows` rows unless -1) whose dtype kind is one of
/// `kinds`; ValueError otherwise.
py::array checked_array(const py::handle& obj, const char* name, long rows, long cols, const char* shape,
                        const char* kinds, const char* what) {
  py::array a;
  try {
    a = py::module_::import("numpy").attr("asarray")(obj);
  } catch (py::error_already_set&) {
    throw py::value_error(std::string(name) + " must be a " + shape + " array of " + what);
  }
  const char kind = a.dtype().kind();
  if (a.ndim() != 2 || a.shape(1) != cols || (rows >= 0 && a.shape(0) != rows) ||
      std::string(kinds).find(kind) == std::string::npos)
    throw py::value_error(std::string(name) + " must be a " + shape + " array of " + what + ", got " + shape_text(a) +
                          " of dtype " + py::str(a.dtype()).cast<std::string>());
  return a;
}

}  // namespace

Eigen::MatrixXd points_from_array(const py::handle& obj, const char* name, long rows, const char* shape) {
  const py::array a = checked_array(obj, name, rows, 3, shape, "fiu", "real numbers");
  const auto d = py::array_t<double, py::array::f_style | py::array::forcecast>::ensure(a);
  Eigen::MatrixXd M = Eigen::Map<const Eigen::MatrixXd>(d.data(), d.shape(0), 3);
  for (Eigen::Index i = 0; i < M.rows(); ++i)
    if (!M.row(i).allFinite())
      throw py::value_error(std::string(name) + " row " + std::to_string(i) + " holds a NaN or infinite value");
  return M;
}

Eigen::MatrixXi triangles_from_array(const py::handle& obj, const char* name, long vertex_count) {
  const py::array a = checked_array(obj, name, -1, 3, "m×3", "iu", "integer vertex indices");
  const auto d = py::array_t<long long, py::array::f_style | py::array::forcecast>::ensure(a);
  const Eigen::Map<const Eigen::Matrix<long long, Eigen::Dynamic, 3>> I(d.data(), d.shape(0), 3);
  for (Eigen::Index f = 0; f < I.rows(); ++f)
    for (int k = 0; k < 3; ++k)
      if (I(f, k) < 0 || I(f, k) >= vertex_count)
        throw py::value_error(std::string(name) + " row " + std::to_string(f) + " uses vertex " +
                              std::to_string(I(f, k)) + " (there are " + std::to_string(vertex_count) + " vertices)");
  return I.cast<int>();
}

const Mesh& mesh_argument(const py::handle& obj, const char* name) {
  if (!py::isinstance<Mesh>(obj))
    throw py::type_error(std::string(name) + " must be a cagelab.Mesh, got " +
                         py::str(py::type::handle_of(obj).attr("__name__")).cast<std::string>());
  return obj.cast<const Mesh&>();
}

Progress PythonProgress::progress(double begin, double end) {
  return [this, begin, end](double fraction) {
    if (stopped()) return false;
    py::gil_scoped_acquire gil;
    try {
      if (PyErr_CheckSignals() != 0) throw py::error_already_set();
      if (callback_ && !callback_.is_none()) {
        const py::object r = callback_(begin + (end - begin) * fraction);
        if (!r.is_none() && !r.cast<bool>()) {
          cancelled_ = true;
          return false;
        }
      }
    } catch (py::error_already_set& e) {
      error_ = std::make_shared<py::error_already_set>(std::move(e));
      return false;
    } catch (py::cast_error&) {
      PyErr_SetString(PyExc_TypeError, "progress: the callback must return True, False or None");
      error_ = std::make_shared<py::error_already_set>();
      return false;
    }
    return true;
  };
}

void PythonProgress::finish(const Status& s) {
  if (error_) throw *error_;
  if (cancelled_) throw Cancelled(s.ok ? "cancelled" : s.message);
  check(s);
}

}  // namespace cagelab::python

namespace cp = cagelab::python;
namespace py = pybind11;

namespace cagelab::python {
void add_cage_gen_functions(py::module_& m);  // py_cage_gen.cpp (its own file: the generator is a big header)
}  // namespace cagelab::python

PYBIND11_MODULE(cagelab, m) {
  m.doc() = R"(CageLab's core from Python: cage-based deformation with numpy arrays.

Meshes are cagelab.Mesh objects (V: n×3 float64, F: m×3 int32); weights, poses and deformed
vertices are numpy arrays. The coordinate types are those of `cagelab coords` (the table of
coordinate types): cagelab.coord_types() lists them with their parameters.

    import cagelab
    character = cagelab.read_mesh("character.obj")
    cage = cagelab.read_mesh("cage.obj")
    b = cagelab.bind(character, cage, coords="mvc")   # b.W: #V×#C, no copy
    P = cage.V.copy(); P[0] += (0, 0.1, 0)            # a posed cage, #C×3
    V = b.deform(P)                                   # #V×3
    cagelab.write_mesh("posed.obj", cagelab.Mesh(V, character.F))

Errors in files or data raise cagelab.Error (a RuntimeError) with the message of `cagelab`'s command
line (file and line); arrays of the wrong shape or dtype raise ValueError naming the expected shape.
A call that fails changes nothing. Long calls release the GIL, take a `progress` callback
(fraction in [0, 1]; return False to cancel, which raises cagelab.Cancelled) and stop on Ctrl+C.
generate_cage() makes a cage around a character.)";
  m.attr("__version__") = CAGELAB_VERSION;
  static py::exception<cp::Error> error(m, "Error", PyExc_RuntimeError);
  error.attr("__doc__") = "A failed CageLab operation: the message names the file (and line) or what is wrong.";
  static py::exception<cp::Cancelled> cancelled(m, "Cancelled", error.ptr());
  cancelled.attr("__doc__") = "A long operation stopped because its progress callback returned False.";
  // Translators run newest first: the subclass before its base.
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const cp::Cancelled& e) {
      cancelled(e.what());
    } catch (const cp::Error& e) {
      error(e.what());
    }
  });
  cp::add_mesh_functions(m);
  cp::add_binding_functions(m);
  cp::add_animation_functions(m);
  cp::add_compare_functions(m);
  cp::add_cage_gen_functions(m);
}
