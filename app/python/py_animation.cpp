// cagelab.Animation and read_animation / write_animation: keyframed cage poses (animation_io.h).
#include <cmath>

#include "app/python/py_common.h"
#include "cagelab/animation_io.h"
#include "cagelab/keyframe_track.h"

namespace cagelab::python {
namespace {

/// The rest cage of an animation argument: a Mesh (its V) or an n×3 array.
Eigen::MatrixXd rest_cage_argument(const py::object& cage) {
  return points_from_array(py::isinstance<Mesh>(cage) ? py::object(cage.attr("V")) : cage, "cage", -1, "#C×3");
}

Interpolation interpolation_argument(const std::string& name) {
  Interpolation i;
  if (!parse_interpolation(name, i))
    throw py::value_error("interpolation must be 'linear' or 'smooth', not '" + name + "'");
  return i;
}

double time_argument(double t) {
  if (!std::isfinite(t)) throw py::value_error("t must be a finite time in seconds");
  return t;
}

}  // namespace

void add_animation_functions(py::module_& m) {
  py::class_<KeyframeTrack>(m, "Animation", R"(An animation of a cage: keyframes (a time in seconds and a
#C×3 cage pose), sorted by time, and the pose at any time between them (linear or smooth
interpolation; before the first and after the last keyframe the pose holds). Made by read_animation().)")
      .def("__len__", &KeyframeTrack::size, "the number of keyframes")
      .def_property_readonly("cage_vertex_count", &KeyframeTrack::cage_vertex_count, "#C")
      .def_property_readonly("duration", &KeyframeTrack::duration, "the last keyframe's time, in seconds")
      .def_property(
          "interpolation", [](const KeyframeTrack& t) { return std::string(interpolation_name(t.interpolation())); },
          [](KeyframeTrack& t, const std::string& name) { t.set_interpolation(interpolation_argument(name)); },
          "'linear' (blend of the two neighbouring keyframes) or 'smooth' (C1 cubic through every keyframe)")
      .def_property_readonly(
          "times",
          [](const KeyframeTrack& t) {
            Eigen::VectorXd times(static_cast<Eigen::Index>(t.size()));
            for (size_t i = 0; i < t.size(); ++i) times(static_cast<Eigen::Index>(i)) = t.keyframe(i).time;
            return array_from(std::move(times));
          },
          "K float64 keyframe times in seconds, increasing (a copy)")
      .def(
          "keyframe",
          [](const KeyframeTrack& t, long i) {
            if (i < 0) i += static_cast<long>(t.size());
            if (i < 0 || i >= static_cast<long>(t.size()))
              throw py::index_error("keyframe index out of range (" + std::to_string(t.size()) + " keyframes)");
            const Keyframe& k = t.keyframe(static_cast<size_t>(i));
            return py::make_tuple(k.time, array_from(Eigen::MatrixXd(k.pose)));
          },
          py::arg("i"), "keyframe(i) -> (time, pose): keyframe i's time in seconds and its #C×3 pose (a copy)")
      .def(
          "pose_at", [](const KeyframeTrack& t, double time) { return array_from(t.sample(time_argument(time))); },
          py::arg("t"), R"(pose_at(t) -> ndarray

The cage pose at time t (seconds): #C×3 float64, exactly the keyframe's pose at a keyframe time, and
clamped to the first / last keyframe outside them. As `cagelab export-frames` samples it.
ValueError for a non-finite t.)")
      .def("frame_count", &KeyframeTrack::frame_count, py::arg("fps"),
           "frame_count(fps) -> int: frames from 0 s to the last keyframe inclusive at fps (frame k at k / fps)")
      .def("__repr__", [](const KeyframeTrack& t) {
        return "cagelab.Animation(" + std::to_string(t.size()) + " keyframes, " +
               std::to_string(t.cage_vertex_count()) + " cage vertices, " + interpolation_name(t.interpolation()) + ")";
      });

  m.def(
      "read_animation",
      [](const std::filesystem::path& path, const py::object& cage, const std::string& interpolation) {
        const Eigen::MatrixXd rest = rest_cage_argument(cage);
        KeyframeTrack track(rest.rows());
        track.set_interpolation(interpolation_argument(interpolation));
        check(read_animation(path_string(path), rest, track));
        return track;
      },
      py::arg("path"), py::arg("cage"), py::arg("interpolation") = "linear",
      R"(read_animation(path, cage, interpolation='linear') -> Animation

Reads an animation file (`k <time>` lines, then `c <keyframe> dx dy dz` displacements of every cage
vertex from the rest cage). cage: the rest cage the file was made for, a Mesh or a #C×3 array (the
file stores displacements from it). Raises cagelab.Error naming the file and line for a malformed
file or one made for a cage of another vertex count.)");
}

}  // namespace cagelab::python
