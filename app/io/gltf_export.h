#pragma once
// glTF 2 export of a cage animation, for Blender, three.js and any glTF viewer.
//
//   GltfExportOptions o;            // one sample per keyframe, LINEAR playback
//   o.fps = 30;                     // or frames at 30 fps from 0 s to the last keyframe
//   Status s = export_animation_gltf(character, binding, track, o, "walk.glb", progress);
//
// The file holds the character at rest (node "Character") with one morph target per sample time:
// target k is the deformed character at time t_k (binding.deform(track.sample(t_k))) minus the rest
// pose, positions (and, with `normals`, area-weighted vertex normals) as float deltas. One animation
// drives the node's morph `weights`, one-hot per sample: at t_k target k has weight 1 and every other
// 0, so a viewer shows exactly the deformed character at each sample. With LINEAR interpolation the
// weights, and so the positions, blend linearly between neighbouring samples; with STEP each pose
// holds until the next sample. The target names (`mesh.extras.targetNames`, which Blender uses for
// its shape keys) are the sample times ("t=0.500").
//
// With `with_cage` the rest cage is a second node ("Cage", a translucent double-sided material)
// animated the same way by its own targets (the sampled cage poses minus the rest cage).
//
// .glb gives binary glTF; .gltf gives JSON with the buffer embedded (base64). The file is written
// atomically: on failure or cancel an existing file is left as it was.
#include <string>
#include <vector>

#include "cagelab/binding.h"
#include "cagelab/keyframe_track.h"
#include "cagelab/mesh.h"
#include "cagelab/progress.h"
#include "cagelab/status.h"

namespace cagelab::app {

enum class GltfInterpolation { Linear, Step };

struct GltfExportOptions {
  double fps = 0;          ///< 0: one sample per keyframe; > 0: frames at this rate from 0 s to the last keyframe
  bool with_cage = false;  ///< also write the cage, animated
  bool normals = true;     ///< write vertex normals and their per-target deltas (character only)
  GltfInterpolation interpolation = GltfInterpolation::Linear;
  /// Refuse exports whose buffer would exceed this many bytes (morph targets grow as #V × samples).
  double max_bytes = 1.5e9;
};

/// The times at which export_animation_gltf samples `track` (seconds, increasing): the keyframe
/// times when options.fps is 0, else frame_time(k, fps) for k < track.frame_count(fps).
std::vector<double> gltf_sample_times(const KeyframeTrack& track, const GltfExportOptions& options);

/// Writes `character` (#V×3 rest pose, bound by `binding`) animated by `track` to `path` (see above).
/// Fails, leaving an existing file untouched, for an empty track, a track, binding or character of
/// mismatched sizes, a negative or non-finite fps, a path that is not .glb / .gltf, a buffer over
/// options.max_bytes, a write error, or when `progress` cancels ("cancelled").
Status export_animation_gltf(const Mesh& character, const Binding& binding, const KeyframeTrack& track,
                             const GltfExportOptions& options, const std::string& path, const Progress& progress = {});

}  // namespace cagelab::app
