// cagelab.Mesh, read_mesh, write_mesh and check_cage.
#include "app/python/py_common.h"
#include "cagelab/cage_check.h"
#include "cagelab/io/read_mesh.h"
#include "cagelab/io/write_mesh.h"

namespace cagelab::python {
namespace {

using namespace pybind11::literals;

Mesh make_mesh(const py::object& V, const py::object& F) {
  Mesh m;
  m.V = points_from_array(V, "V", -1, "n×3");
  m.F = F.is_none() ? Eigen::MatrixXi(0, 3) : triangles_from_array(F, "F", m.V.rows());
  m.polygon_count = m.F.rows();
  return m;
}

void set_vertices(Mesh& m, const py::object& V) {
  Eigen::MatrixXd P = points_from_array(V, "V", -1, "n×3");
  if (m.F.size() > 0 && m.F.maxCoeff() >= P.rows())
    throw py::value_error("V must have at least " + std::to_string(m.F.maxCoeff() + 1) + " rows (F uses them), got " +
                          std::to_string(P.rows()));
  m.V = std::move(P);
}

void set_triangles(Mesh& m, const py::object& F) {
  Eigen::MatrixXi T = triangles_from_array(F, "F", m.V.rows());
  m.F = std::move(T);
  forget_quads(m);  // the quads index rows of the old F
  m.triangulated = false;
  m.polygon_count = m.F.rows();
}

py::dict cage_report_dict(const Mesh& cage, const py::object& character, int threads) {
  const CageReport r = check_cage(cage, threads);
  const BoundingBox box = bounding_box(cage.V);
  const char* orientation = r.orientation == CageOrientation::Outward  ? "outward"
                            : r.orientation == CageOrientation::Inward ? "inward"
                                                                       : "unknown";
  py::dict d("vertices"_a = r.vertices, "faces"_a = r.faces, "triangles"_a = cage.face_count(),
             "bbox_min"_a = py::make_tuple(box.min(0), box.min(1), box.min(2)),
             "bbox_max"_a = py::make_tuple(box.max(0), box.max(1), box.max(2)), "diagonal"_a = bbox_diagonal(cage.V),
             "edges"_a = r.edges, "boundary_edges"_a = r.boundary_edges, "non_manifold_edges"_a = r.non_manifold_edges,
             "non_manifold_vertices"_a = r.non_manifold_vertices, "inconsistent_edges"_a = r.inconsistent_edges,
             "degenerate_faces"_a = r.degenerate_faces, "unreferenced_vertices"_a = r.unreferenced_vertices,
             "closed"_a = r.closed, "manifold"_a = r.manifold, "consistently_oriented"_a = r.consistently_oriented,
             "signed_volume"_a = r.signed_volume, "orientation"_a = orientation, "ok"_a = r.ok(),
             "summary"_a = cage_report_summary(r));
  if (!character.is_none()) {
    const Mesh& c = mesh_argument(character, "character");
    std::vector<int> outside;
    long n = 0;
    {
      py::gil_scoped_release release;
      n = count_outside(c.V, cage, &outside, threads);
    }
    d["outside"] = n;
    d["outside_vertices"] =
        array_from(Eigen::Map<Eigen::VectorXi>(outside.data(), static_cast<Eigen::Index>(outside.size())).eval());
  }
  return d;
}

}  // namespace

void add_mesh_functions(py::module_& m) {
  py::class_<Mesh>(m, "Mesh", R"(A triangle mesh: a character, a cage or a posed cage.

V: n×3 float64 vertex positions; F: m×3 int32 triangles (zero-based vertex indices, counter-clockwise
seen from outside). Both read as read-only numpy views of the mesh (no copy); assign new arrays to
change them (checked as the constructor checks them). A cage read from a file with quads keeps them
(Q) beside their triangles in F; assigning F drops them.)")
      .def(py::init(&make_mesh), py::arg("V"), py::arg("F") = py::none(),
           R"(Mesh(V, F=None): V an n×3 array of real numbers (copied as float64), F an m×3 array of integer
vertex indices in [0, n) (copied as int32; None: no faces, a point set to bind). ValueError for any
other shape or dtype, a NaN or infinite coordinate, or an index out of range.)")
      .def_property(
          "V", [](py::object self) { return view_of(self.cast<const Mesh&>().V, self); },
          [](Mesh& self, const py::object& V) { set_vertices(self, V); },
          "n×3 float64 vertex positions (read-only view)")
      .def_property(
          "F", [](py::object self) { return view_of(self.cast<const Mesh&>().F, self); },
          [](Mesh& self, const py::object& F) { set_triangles(self, F); }, "m×3 int32 triangles (read-only view)")
      .def_property_readonly(
          "Q", [](py::object self) { return view_of(self.cast<const Mesh&>().Q, self); },
          "q×4 int32 quads as the file wrote them (each also two rows of F); 0×4 for triangle meshes")
      .def_property_readonly("vertex_count", &Mesh::vertex_count, "n, the number of vertices")
      .def_property_readonly("face_count", &Mesh::face_count, "m, the number of triangles")
      .def("__repr__", [](const Mesh& self) {
        return "cagelab.Mesh(" + std::to_string(self.vertex_count()) + " vertices, " +
               std::to_string(self.face_count()) + " triangles)";
      });

  m.def(
      "read_mesh",
      [](const std::filesystem::path& path) {
        Mesh out;
        Status s = read_mesh(path_string(path), out);
        check(s);
        return out;
      },
      py::arg("path"), R"(read_mesh(path) -> Mesh

Reads an OBJ, OFF or PLY file (by its extension). Polygons are split into triangles; quads are kept
too (Mesh.Q). Raises cagelab.Error naming the file and line for a missing, unreadable or malformed
file.)");

  m.def(
      "write_mesh",
      [](const std::filesystem::path& path, const Mesh& mesh, bool binary) {
        WriteOptions options;
        options.binary_ply = binary;
        check(write_mesh(path_string(path), mesh, options));
      },
      py::arg("path"), py::arg("mesh"), py::arg("binary") = true, R"(write_mesh(path, mesh, binary=True)

Writes a Mesh as OBJ, OFF or PLY (by the extension of path) at full precision, so that read_mesh
gives back the same V bit for bit; PLY is binary unless binary=False. The file is replaced
atomically: on failure (cagelab.Error) an existing file is left as it was.)");

  m.def(
      "check_cage",
      [](const py::object& cage, const py::object& character, int threads) {
        if (threads < 0) throw py::value_error("threads must be 0 (all cores) or more");
        return cage_report_dict(mesh_argument(cage, "cage"), character, threads);
      },
      py::arg("cage"), py::arg("character") = py::none(), py::arg("threads") = 0,
      R"(check_cage(cage, character=None, threads=0) -> dict

What `cagelab info` reports of a mesh: counts (vertices, faces: polygons with a quad counted once,
triangles), bbox_min / bbox_max / diagonal, edges, boundary / non-manifold / inconsistent edges,
non-manifold vertices, degenerate faces, unreferenced vertices, closed, manifold,
consistently_oriented, signed_volume, orientation ('outward', 'inward' or 'unknown'), ok (good to
bind against) and summary (the line `cagelab info` prints). With a character (a Mesh), also
outside: how many of its vertices lie outside the cage, and outside_vertices: their indices (int32
array), as `cagelab info CHARACTER --cage CAGE` counts them.)");
}

}  // namespace cagelab::python
