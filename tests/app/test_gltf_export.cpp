// glTF export of an animation: the file is read back with tinygltf and every sampled frame checked
// against the core deformation.
#include <tiny_gltf.h>

#include <cstring>
#include <filesystem>
#include <fstream>

#include "app/io/gltf_export.h"
#include "cagelab/bind.h"
#include "cagelab/binding.h"
#include "cagelab/keyframe_track.h"
#include "test_util.h"

using namespace cagelab;
using namespace cagelab::app;
namespace fs = std::filesystem;
using cagelab_test::TempDir;

namespace {

/// A closed cube cage [-1, 1]^3, 8 vertices, 12 outward triangles.
Mesh cube_cage() {
  Mesh m;
  m.V.resize(8, 3);
  for (int c = 0; c < 8; ++c) m.V.row(c) << 2.0 * (c & 1) - 1, 2.0 * ((c >> 1) & 1) - 1, 2.0 * ((c >> 2) & 1) - 1;
  const int quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  m.F.resize(12, 3);
  for (int q = 0; q < 6; ++q) {
    m.F.row(2 * q) << quads[q][0], quads[q][1], quads[q][2];
    m.F.row(2 * q + 1) << quads[q][0], quads[q][2], quads[q][3];
  }
  return m;
}

/// An octahedron of radius 0.5 inside the cube.
Mesh octahedron() {
  Mesh m;
  m.V.resize(6, 3);
  m.V << 0.5, 0, 0, -0.5, 0, 0, 0, 0.5, 0, 0, -0.5, 0, 0, 0, 0.5, 0, 0, -0.5;
  m.F.resize(8, 3);
  m.F << 0, 2, 4, 2, 1, 4, 1, 3, 4, 3, 0, 4, 2, 0, 5, 1, 2, 5, 3, 1, 5, 0, 3, 5;
  return m;
}

KeyframeTrack make_track(const Mesh& cage) {
  KeyframeTrack t(cage.vertex_count());
  REQUIRE(t.add(0.0, cage.V).ok);
  Eigen::MatrixXd stretched = cage.V;
  stretched.col(1) *= 1.5;
  REQUIRE(t.add(0.5, stretched).ok);
  Eigen::MatrixXd bent = cage.V;
  for (long i = 0; i < bent.rows(); ++i)
    if (bent(i, 0) > 0) bent.row(i) += Eigen::RowVector3d(0.2, 0.4, -0.1);
  REQUIRE(t.add(1.25, bent).ok);
  return t;
}

tinygltf::Model load(const std::string& path) {
  tinygltf::Model model;
  tinygltf::TinyGLTF loader;
  std::string err, warn;
  const bool binary = path.size() > 4 && path.substr(path.size() - 4) == ".glb";
  const bool ok = binary ? loader.LoadBinaryFromFile(&model, &err, &warn, path)
                         : loader.LoadASCIIFromFile(&model, &err, &warn, path);
  INFO(err << warn);
  REQUIRE(ok);
  return model;
}

/// Float data of an accessor (tightly packed, as the exporter writes it).
std::vector<float> floats(const tinygltf::Model& m, int accessor) {
  const tinygltf::Accessor& a = m.accessors.at(size_t(accessor));
  REQUIRE(a.componentType == TINYGLTF_COMPONENT_TYPE_FLOAT);
  const int comps = a.type == TINYGLTF_TYPE_VEC3 ? 3 : 1;
  const tinygltf::BufferView& v = m.bufferViews.at(size_t(a.bufferView));
  const tinygltf::Buffer& b = m.buffers.at(size_t(v.buffer));
  std::vector<float> out(a.count * size_t(comps));
  REQUIRE(v.byteOffset + a.byteOffset + out.size() * 4 <= b.data.size());
  std::memcpy(out.data(), b.data.data() + v.byteOffset + a.byteOffset, out.size() * 4);
  return out;
}

/// Rest + delta of target k, as a viewer computes it with weight 1 on k.
Eigen::MatrixXd frame_positions(const tinygltf::Model& m, int mesh, size_t k) {
  const tinygltf::Primitive& p = m.meshes.at(size_t(mesh)).primitives.at(0);
  const std::vector<float> rest = floats(m, p.attributes.at("POSITION"));
  const std::vector<float> delta = floats(m, p.targets.at(k).at("POSITION"));
  REQUIRE(rest.size() == delta.size());
  Eigen::MatrixXd V(long(rest.size() / 3), 3);
  for (size_t i = 0; i < rest.size(); ++i) V(long(i / 3), long(i % 3)) = double(rest[i]) + double(delta[i]);
  return V;
}

void check_animation(const tinygltf::Model& m, const std::vector<double>& times, const char* interpolation) {
  REQUIRE(m.animations.size() == 1);
  const tinygltf::Animation& a = m.animations[0];
  REQUIRE(!a.channels.empty());
  for (const tinygltf::AnimationChannel& c : a.channels) {
    CHECK(c.target_path == "weights");
    const tinygltf::AnimationSampler& s = a.samplers.at(size_t(c.sampler));
    CHECK(s.interpolation == interpolation);
    const std::vector<float> in = floats(m, s.input), out = floats(m, s.output);
    REQUIRE(in.size() == times.size());
    for (size_t k = 0; k < times.size(); ++k) CHECK(in[k] == float(times[k]));
    REQUIRE(out.size() == times.size() * times.size());
    for (size_t k = 0; k < times.size(); ++k)
      for (size_t j = 0; j < times.size(); ++j) CHECK(out[k * times.size() + j] == (j == k ? 1.0f : 0.0f));
    const tinygltf::Mesh& mesh = m.meshes.at(size_t(m.nodes.at(size_t(c.target_node)).mesh));
    CHECK(mesh.weights.size() == times.size());
    CHECK(mesh.primitives.at(0).targets.size() == times.size());
  }
}

}  // namespace

TEST_CASE("glTF export at the keyframes: counts, one-hot weights, positions = core deform", "[anim][app]") {
  const Mesh cage = cube_cage(), character = octahedron();
  Binding b;
  REQUIRE(cagelab::bind(character, cage, CoordKind::MeanValue, b).ok);
  const KeyframeTrack track = make_track(cage);
  TempDir dir;
  const std::string path = dir.file("anim.glb");
  GltfExportOptions o;
  Status s = export_animation_gltf(character, b, track, o, path);
  INFO(s.message);
  REQUIRE(s.ok);

  const tinygltf::Model m = load(path);
  REQUIRE(m.meshes.size() == 1);
  REQUIRE(m.nodes.size() == 1);
  const tinygltf::Primitive& p = m.meshes[0].primitives.at(0);
  CHECK(m.accessors.at(size_t(p.attributes.at("POSITION"))).count == size_t(character.vertex_count()));
  CHECK(m.accessors.at(size_t(p.indices)).count == size_t(3 * character.face_count()));
  CHECK(p.attributes.count("NORMAL") == 1);
  REQUIRE(p.targets.size() == 3);
  check_animation(m, {0.0, 0.5, 1.25}, "LINEAR");
  const double tol = 1e-6 * bbox_diagonal(cage.V);  // float storage
  for (size_t k = 0; k < 3; ++k) {
    const Eigen::MatrixXd want = b.deform(track.keyframe(k).pose);
    const double err = (frame_positions(m, 0, k) - want).cwiseAbs().maxCoeff();
    INFO("keyframe " << k << ": error " << err);
    CHECK(err <= tol);
  }
  // The stretched keyframe really moved the character (the check above is not vacuous).
  CHECK((b.deform(track.keyframe(1).pose) - character.V).cwiseAbs().maxCoeff() > 0.1);
}

TEST_CASE("glTF export at a chosen fps, with the cage, as .gltf text, Green coordinates", "[anim][app]") {
  const Mesh cage = cube_cage(), character = octahedron();
  Binding b;
  REQUIRE(cagelab::bind(character, cage, CoordKind::Green, b).ok);
  KeyframeTrack track = make_track(cage);
  track.set_interpolation(Interpolation::Smooth);
  TempDir dir;
  const std::string path = dir.file("anim.gltf");
  GltfExportOptions o;
  o.fps = 4;
  o.with_cage = true;
  o.interpolation = GltfInterpolation::Step;
  o.normals = false;
  REQUIRE(export_animation_gltf(character, b, track, o, path).ok);
  const std::vector<double> times = gltf_sample_times(track, o);
  REQUIRE(times.size() == 6);  // 0, 0.25, ..., 1.25
  CHECK(times[3] == 0.75);

  const tinygltf::Model m = load(path);
  REQUIRE(m.meshes.size() == 2);
  CHECK(m.meshes[0].primitives.at(0).attributes.count("NORMAL") == 0);
  check_animation(m, times, "STEP");
  CHECK(m.animations[0].channels.size() == 2);
  const double tol = 1e-6 * bbox_diagonal(cage.V);
  const Eigen::MatrixXd C = track.sample(0.75);  // between keyframes: a smooth-interpolated pose
  CHECK((frame_positions(m, 0, 3) - b.deform(C)).cwiseAbs().maxCoeff() <= tol);
  CHECK((frame_positions(m, 1, 3) - C).cwiseAbs().maxCoeff() <= tol);
  CHECK(m.accessors.at(size_t(m.meshes[1].primitives.at(0).attributes.at("POSITION"))).count == 8);
}

TEST_CASE("glTF export refuses bad input and keeps an existing file on failure or cancel", "[anim][app]") {
  const Mesh cage = cube_cage(), character = octahedron();
  Binding b;
  REQUIRE(cagelab::bind(character, cage, CoordKind::MeanValue, b).ok);
  const KeyframeTrack track = make_track(cage);
  TempDir dir;
  const std::string path = dir.file("keep.glb");
  {
    std::ofstream out(path);
    out << "old";
  }
  GltfExportOptions o;
  Status s = export_animation_gltf(character, b, track, o, path, [](double f) { return f < 0.5; });
  CHECK_FALSE(s.ok);
  CHECK(s.message == "cancelled");
  CHECK_FALSE(export_animation_gltf(character, b, KeyframeTrack(8), o, path).ok);
  CHECK_FALSE(export_animation_gltf(character, b, track, o, dir.file("x.obj")).ok);
  CHECK_FALSE(export_animation_gltf(cage, b, track, o, path).ok);  // wrong vertex count
  o.max_bytes = 100;
  s = export_animation_gltf(character, b, track, o, path);
  CHECK_FALSE(s.ok);
  CHECK(s.message.find("MB") != std::string::npos);
  std::ifstream in(path);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  CHECK(text == "old");
  CHECK_FALSE(fs::exists(dir.file("x.obj")));
}
