// cagelab.generate_cage: a closed cage around a character (cage_gen/generate_cage.h).
#include "app/python/py_common.h"
#include "cagelab/cage_gen/generate_cage.h"

namespace cagelab::python {

void add_cage_gen_functions(py::module_& m) {
  m.def(
      "generate_cage",
      [](const py::object& character, long vertices, double offset, int resolution, int threads,
         const py::object& progress) {
        if (threads < 0) throw py::value_error("threads must be 0 (all cores) or more");
        CageGenOptions opt;
        opt.vertices = vertices;
        opt.offset = offset;
        opt.resolution = resolution;
        opt.threads = threads;
        const Mesh ch = mesh_argument(character, "character");
        PythonProgress p(progress);
        Mesh cage;
        Status s;
        {
          py::gil_scoped_release release;
          s = cagelab::generate_cage(ch, opt, cage, nullptr, p.progress());
        }
        p.finish(s);
        return cage;
      },
      py::arg("character"), py::arg("vertices") = 150, py::arg("offset") = -1.0, py::arg("resolution") = 0,
      py::arg("threads") = 0, py::arg("progress") = py::none(),
      R"(generate_cage(character, vertices=150, offset=-1, resolution=0, threads=0, progress=None) -> Mesh

A closed, 2-manifold, outward cage of about `vertices` vertices around character (a triangle Mesh,
V #V×3, F #F×3) that holds every character vertex strictly inside: the character voxelised (by
generalized winding numbers), closed, its boundary simplified and fitted. offset: the smallest
distance from the cage to the character as a fraction of its bounding box diagonal (negative: the
default, 0.5%); resolution: voxels along the longest side (0: chosen from vertices). progress as for
bind(). Raises cagelab.Error saying which requirement failed and what to change.)");
}

}  // namespace cagelab::python
