#pragma once
// What the files of the Python module share: the exceptions, numpy arrays to and from Eigen matrices
// (checked, with messages that name the expected shape), paths, warnings and the progress callback.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl/filesystem.h>

#include <Eigen/Core>
#include <memory>
#include <stdexcept>
#include <string>

#include "cagelab/mesh.h"
#include "cagelab/progress.h"
#include "cagelab/status.h"

namespace cagelab {
// binding.h and coord_types.h, included only by the files that bind (they change often).
class Binding;
struct BindOptions;
enum class CoordKind;
}  // namespace cagelab

namespace cagelab::python {

namespace py = pybind11;

/// Raised as cagelab.Error (a RuntimeError) with a core Status message.
struct Error : std::runtime_error {
  using std::runtime_error::runtime_error;
};
/// Raised as cagelab.Cancelled (a cagelab.Error) when a progress callback cancelled.
struct Cancelled : Error {
  using Error::Error;
};

/// Throws Error(s.message) for a failed Status; on success, issues its warnings as Python warnings.
void check(const Status& s);
/// Issues each warning of `s` through Python's warnings module (UserWarning).
void warn(const Status& s);

/// A path argument (str or os.PathLike) as the core takes it.
inline std::string path_string(const std::filesystem::path& p) { return p.string(); }

/// The n×3 float64 matrix of an array-like (any real dtype; rows = -1 for any count). Raises
/// ValueError naming `name`, the expected shape `shape` ("n×3", "8×3") and what was given, or the first
/// non-finite row.
Eigen::MatrixXd points_from_array(const py::handle& obj, const char* name, long rows, const char* shape);
/// The m×3 int32 triangles of an array-like of integers, each in [0, vertex_count). ValueError otherwise.
Eigen::MatrixXi triangles_from_array(const py::handle& obj, const char* name, long vertex_count);

/// A read-only numpy view (no copy) of a column-major matrix owned by `owner`, which the array keeps alive.
template <class Matrix>
py::array view_of(const Matrix& m, const py::handle& owner) {
  using Scalar = typename Matrix::Scalar;
  const auto s = static_cast<py::ssize_t>(sizeof(Scalar));
  py::array a(py::dtype::of<Scalar>(), {static_cast<py::ssize_t>(m.rows()), static_cast<py::ssize_t>(m.cols())},
              {s, s * static_cast<py::ssize_t>(m.rows())}, m.data(), owner);
  py::detail::array_proxy(a.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
  return a;
}

/// A new numpy array that takes over `m` (no copy): column-major, writeable; 1-D for a vector type.
template <class Matrix>
py::array array_from(Matrix&& m) {
  using M = std::decay_t<Matrix>;
  auto* owned = new M(std::forward<Matrix>(m));
  py::capsule free_it(owned, [](void* p) { delete static_cast<M*>(p); });
  using Scalar = typename M::Scalar;
  const auto s = static_cast<py::ssize_t>(sizeof(Scalar));
  const auto rows = static_cast<py::ssize_t>(owned->rows());
  if (M::ColsAtCompileTime == 1) return py::array(py::dtype::of<Scalar>(), {rows}, {s}, owned->data(), free_it);
  return py::array(py::dtype::of<Scalar>(), {rows, static_cast<py::ssize_t>(owned->cols())}, {s, s * rows},
                   owned->data(), free_it);
}

/// A core Progress that calls a Python callback (fraction in [0, 1]; returning False cancels) and
/// watches for Ctrl+C. It takes the GIL only while it runs, so the work around it runs without the
/// GIL. After the work, finish() re-raises an exception of the callback or of a signal, or raises
/// Cancelled when the callback cancelled, and otherwise checks `s`.
class PythonProgress {
 public:
  explicit PythonProgress(py::object callback) : callback_(std::move(callback)) {}
  /// Maps the core's fractions into [begin, end] of the callback's (several steps under one callback).
  Progress progress(double begin = 0.0, double end = 1.0);
  /// Call with the GIL held.
  void finish(const Status& s);
  bool stopped() const { return cancelled_ || error_ != nullptr; }

 private:
  py::object callback_;
  bool cancelled_ = false;
  std::shared_ptr<py::error_already_set> error_;
};

// The entry points of each file, called by module.cpp.
void add_mesh_functions(py::module_& m);       // py_mesh.cpp
void add_binding_functions(py::module_& m);    // py_binding.cpp
void add_animation_functions(py::module_& m);  // py_animation.cpp
void add_compare_functions(py::module_& m);    // py_compare.cpp

/// The Mesh argument of a function (a cagelab.Mesh), by reference; TypeError otherwise.
const Mesh& mesh_argument(const py::handle& obj, const char* name);

/// The kind of a `coords` argument (a token or alias of the table); ValueError listing the tokens.
CoordKind coord_kind_argument(const std::string& token);
/// The options of a bind: `threads` (>= 0) and the table's parameters given as keyword arguments
/// (grid=32, ...). TypeError for an unknown keyword, ValueError for a value out of range.
BindOptions bind_options_argument(int threads, const py::kwargs& params);

}  // namespace cagelab::python
