#include "app/io/gltf_export.h"

// Debian ships tinygltf compiled (libtinygltf.so): the header is included without
// TINYGLTF_IMPLEMENTATION.
#include <tiny_gltf.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>

#include "cagelab/io/atomic_write.h"
#include "cagelab/io/text_parse.h"
#include "cagelab/normals.h"

namespace cagelab::app {
namespace {

/// Builds one buffer of float / uint32 views and the accessors on them.
class BufferBuilder {
 public:
  explicit BufferBuilder(tinygltf::Model& model) : model_(model) { model_.buffers.emplace_back(); }

  /// A VEC3 float accessor (with min and max, as morph targets and POSITION require).
  int vec3(const Eigen::MatrixXf& P, int target) {
    std::vector<float> data(static_cast<size_t>(P.rows()) * 3);
    std::vector<double> lo(3, P.rows() ? std::numeric_limits<double>::infinity() : 0.0),
        hi(3, P.rows() ? -std::numeric_limits<double>::infinity() : 0.0);
    for (long i = 0; i < P.rows(); ++i)
      for (int a = 0; a < 3; ++a) {
        const float v = P(i, a);
        data[static_cast<size_t>(3 * i + a)] = v;
        lo[static_cast<size_t>(a)] = std::min(lo[static_cast<size_t>(a)], double(v));
        hi[static_cast<size_t>(a)] = std::max(hi[static_cast<size_t>(a)], double(v));
      }
    const int view = add_view(data.data(), data.size() * sizeof(float), target);
    return add_accessor(view, TINYGLTF_COMPONENT_TYPE_FLOAT, static_cast<size_t>(P.rows()), TINYGLTF_TYPE_VEC3, lo, hi);
  }

  int scalars(const std::vector<float>& v, bool with_range) {
    const int view = add_view(v.data(), v.size() * sizeof(float), 0);
    std::vector<double> lo, hi;
    if (with_range && !v.empty()) {
      lo.push_back(*std::min_element(v.begin(), v.end()));
      hi.push_back(*std::max_element(v.begin(), v.end()));
    }
    return add_accessor(view, TINYGLTF_COMPONENT_TYPE_FLOAT, v.size(), TINYGLTF_TYPE_SCALAR, lo, hi);
  }

  int indices(const Eigen::MatrixXi& F) {
    std::vector<uint32_t> data(static_cast<size_t>(F.rows()) * 3);
    for (long f = 0; f < F.rows(); ++f)
      for (int k = 0; k < 3; ++k) data[static_cast<size_t>(3 * f + k)] = static_cast<uint32_t>(F(f, k));
    const int view = add_view(data.data(), data.size() * sizeof(uint32_t), TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER);
    return add_accessor(view, TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT, data.size(), TINYGLTF_TYPE_SCALAR, {}, {});
  }

 private:
  int add_view(const void* bytes, size_t size, int target) {
    std::vector<unsigned char>& buf = model_.buffers[0].data;
    while (buf.size() % 4) buf.push_back(0);
    tinygltf::BufferView v;
    v.buffer = 0;
    v.byteOffset = buf.size();
    v.byteLength = size;
    v.target = target;
    const auto* p = static_cast<const unsigned char*>(bytes);
    buf.insert(buf.end(), p, p + size);
    model_.bufferViews.push_back(v);
    return static_cast<int>(model_.bufferViews.size() - 1);
  }
  int add_accessor(int view, int component, size_t count, int type, std::vector<double> lo, std::vector<double> hi) {
    tinygltf::Accessor a;
    a.bufferView = view;
    a.byteOffset = 0;
    a.componentType = component;
    a.count = count;
    a.type = type;
    a.minValues = std::move(lo);
    a.maxValues = std::move(hi);
    model_.accessors.push_back(a);
    return static_cast<int>(model_.accessors.size() - 1);
  }
  tinygltf::Model& model_;
};

std::string time_name(double t) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "t=%.3f", t);
  return buf;
}

tinygltf::Material material(const std::string& name, std::vector<double> rgba, bool translucent) {
  tinygltf::Material m;
  m.name = name;
  m.pbrMetallicRoughness.baseColorFactor = std::move(rgba);
  m.pbrMetallicRoughness.metallicFactor = 0.0;
  m.pbrMetallicRoughness.roughnessFactor = 0.7;
  if (translucent) {
    m.alphaMode = "BLEND";
    m.doubleSided = true;
  }
  return m;
}

}  // namespace

std::vector<double> gltf_sample_times(const KeyframeTrack& track, const GltfExportOptions& options) {
  std::vector<double> t;
  if (options.fps > 0) {
    const long n = track.frame_count(options.fps);
    for (long k = 0; k < n; ++k) t.push_back(frame_time(k, options.fps));
  } else {
    for (const Keyframe& k : track.keyframes()) t.push_back(k.time);
  }
  return t;
}

namespace {

/// Fails (naming `path`) unless the export can run: a .glb or .gltf name, keyframes, a valid fps,
/// the character, binding and track of one size, and the morph targets within options.max_bytes.
/// `times` gets the sample times.
Status check_gltf_export(const Mesh& character, const Binding& binding, const KeyframeTrack& track,
                         const GltfExportOptions& options, const std::string& path, std::vector<double>& times) {
  const std::string ext = io_detail::lower_extension(path);
  if (ext != ".glb" && ext != ".gltf") return Status::error(path + ": glTF export needs a .glb or .gltf file name");
  if (track.empty()) return Status::error(path + ": the animation has no keyframes");
  if (!std::isfinite(options.fps) || options.fps < 0)
    return Status::error(path + ": frames per second must be a positive number (or 0 for the keyframes)");
  if (character.vertex_count() == 0 || character.vertex_count() != binding.vertex_count())
    return Status::error(path + ": the character has " + std::to_string(character.vertex_count()) +
                         " vertices, the binding " + std::to_string(binding.vertex_count()));
  if (track.cage_vertex_count() != binding.cage_vertex_count())
    return Status::error(path + ": the animation is for a cage of " + std::to_string(track.cage_vertex_count()) +
                         " vertices, the binding's cage has " + std::to_string(binding.cage_vertex_count()));
  times = gltf_sample_times(track, options);
  if (times.empty()) return Status::error(path + ": nothing to sample");
  const size_t K = times.size();
  const double per_target = 12.0 * double(character.vertex_count()) * (options.normals ? 2.0 : 1.0) +
                            (options.with_cage ? 12.0 * double(binding.cage_vertex_count()) : 0.0);
  const double bytes = per_target * double(K + 1) + 4.0 * double(K) * double(K) * (options.with_cage ? 2 : 1);
  if (bytes > options.max_bytes)
    return Status::error(path + ": " + std::to_string(K) + " samples of " + std::to_string(character.vertex_count()) +
                         " vertices would take " + std::to_string(long(bytes / 1e6)) +
                         " MB; export at the keyframes or at a lower fps");

  return Status::success();
}

/// Adds a mesh of one morphed primitive and the node that shows it (mesh and node number `index`)
/// to the scene; the K target weights start at 0.
void add_morph_node(tinygltf::Model& model, tinygltf::Scene& scene, const std::string& name,
                    tinygltf::Primitive primitive, size_t K, const tinygltf::Value::Object& extras, int index) {
  tinygltf::Mesh mesh;
  mesh.name = name;
  mesh.primitives.push_back(std::move(primitive));
  mesh.weights.assign(K, 0.0);
  mesh.extras = tinygltf::Value(extras);
  model.meshes.push_back(std::move(mesh));
  tinygltf::Node node;
  node.name = name;
  node.mesh = index;
  model.nodes.push_back(node);
  scene.nodes.push_back(index);
}

/// The animation: one-hot morph weights, sample k at times[k], on nodes 0 .. nodes - 1.
void add_weights_animation(tinygltf::Model& model, BufferBuilder& buf, const std::vector<double>& times, int nodes,
                           GltfInterpolation interpolation) {
  const size_t K = times.size();
  std::vector<float> input(times.begin(), times.end());
  std::vector<float> output(K * K, 0.0f);
  for (size_t k = 0; k < K; ++k) output[k * K + k] = 1.0f;
  const int in_acc = buf.scalars(input, true);
  const int out_acc = buf.scalars(output, false);
  tinygltf::Animation anim;
  anim.name = "CageLab animation";
  for (int node = 0; node < nodes; ++node) {
    tinygltf::AnimationSampler sampler;
    sampler.input = in_acc;
    sampler.output = out_acc;
    sampler.interpolation = interpolation == GltfInterpolation::Step ? "STEP" : "LINEAR";
    anim.samplers.push_back(sampler);
    tinygltf::AnimationChannel channel;
    channel.sampler = node;
    channel.target_node = node;
    channel.target_path = "weights";
    anim.channels.push_back(channel);
  }
  model.animations.push_back(std::move(anim));
}

}  // namespace

Status export_animation_gltf(const Mesh& character, const Binding& binding, const KeyframeTrack& track,
                             const GltfExportOptions& options, const std::string& path, const Progress& progress) {
  std::vector<double> times;
  Status ok = check_gltf_export(character, binding, track, options, path, times);
  if (!ok) return ok;
  const std::string ext = io_detail::lower_extension(path);
  const size_t K = times.size();

  tinygltf::Model model;
  model.asset.version = "2.0";
  model.asset.generator = std::string("CageLab ") + CAGELAB_VERSION;
  BufferBuilder buf(model);

  const Eigen::MatrixXf V0 = character.V.cast<float>();
  Eigen::MatrixXd N0;
  if (options.normals) N0 = vertex_normals(character.V, character.F);
  const Eigen::MatrixXd& C0 = binding.rest_cage();

  tinygltf::Primitive body;
  body.mode = TINYGLTF_MODE_TRIANGLES;
  body.indices = buf.indices(character.F);
  body.attributes["POSITION"] = buf.vec3(V0, TINYGLTF_TARGET_ARRAY_BUFFER);
  if (options.normals) body.attributes["NORMAL"] = buf.vec3(N0.cast<float>(), TINYGLTF_TARGET_ARRAY_BUFFER);
  body.material = 0;
  model.materials.push_back(material("Character", {0.8, 0.78, 0.74, 1.0}, false));

  tinygltf::Primitive cage;
  if (options.with_cage) {
    cage.mode = TINYGLTF_MODE_TRIANGLES;
    cage.indices = buf.indices(binding.cage_faces());
    cage.attributes["POSITION"] = buf.vec3(C0.cast<float>(), TINYGLTF_TARGET_ARRAY_BUFFER);
    cage.material = 1;
    model.materials.push_back(material("Cage", {1.0, 0.55, 0.1, 0.3}, true));
  }

  std::vector<tinygltf::Value> names;
  Eigen::MatrixXd C;
  for (size_t k = 0; k < K; ++k) {
    if (!cagelab::report(progress, double(k) / double(K))) return Status::error("cancelled");
    track.sample(times[k], C);
    const Eigen::MatrixXd Vk = binding.deform(C);
    if (!Vk.allFinite())
      return Status::error(path + ": the deformed character is not finite at " + std::to_string(times[k]) + " s");
    std::map<std::string, int> target;
    // Deltas in float of the difference taken in double: rest + delta is then the deformed position
    // to float precision.
    target["POSITION"] = buf.vec3((Vk - character.V).cast<float>(), TINYGLTF_TARGET_ARRAY_BUFFER);
    if (options.normals)
      target["NORMAL"] = buf.vec3((vertex_normals(Vk, character.F) - N0).cast<float>(), TINYGLTF_TARGET_ARRAY_BUFFER);
    body.targets.push_back(std::move(target));
    if (options.with_cage) {
      std::map<std::string, int> ct;
      ct["POSITION"] = buf.vec3((C - C0).cast<float>(), TINYGLTF_TARGET_ARRAY_BUFFER);
      cage.targets.push_back(std::move(ct));
    }
    names.emplace_back(time_name(times[k]));
  }

  tinygltf::Value::Object extras;
  extras["targetNames"] = tinygltf::Value(names);
  tinygltf::Scene scene;
  scene.name = "CageLab";
  add_morph_node(model, scene, "Character", std::move(body), K, extras, 0);
  if (options.with_cage) add_morph_node(model, scene, "Cage", std::move(cage), K, extras, 1);
  model.scenes.push_back(scene);
  model.defaultScene = 0;

  add_weights_animation(model, buf, times, options.with_cage ? 2 : 1, options.interpolation);
  model.buffers[0].name = "CageLab data";
  if (!cagelab::report(progress, 1.0)) return Status::error("cancelled");

  const bool binary = ext == ".glb";
  tinygltf::TinyGLTF writer;
  return write_file_atomically(
      path, [&](std::ostream& os) { return writer.WriteGltfSceneToStream(&model, os, false, binary); });
}

}  // namespace cagelab::app
