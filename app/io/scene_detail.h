#pragma once
// What the scene files of app/io share and nobody else needs: the FBX node tree that both FBX parsers
// fill, and the character / cage pick with the reasons the `info` report prints.
#include <string>
#include <string_view>
#include <vector>

#include "app/io/scene_import.h"

namespace cagelab::app::scene_detail {

/// An FBX file as stored: a tree of named nodes. Only the numbers of `Vertices` and
/// `PolygonVertexIndex` (and, in ASCII 7.x, of their `a:` child) are kept.
struct FbxNode {
  std::string name;
  std::vector<double> numbers;
  std::vector<FbxNode> children;
};

/// True for the nodes whose numbers the parsers keep.
inline bool keeps_numbers(const std::string& name) { return name == "Vertices" || name == "PolygonVertexIndex"; }

/// Deeper nesting is refused, so that neither parser recurses without bound.
constexpr int kMaxFbxDepth = 64;

/// Parses an ASCII FBX file (`name` is used in messages, with the line).
Status read_fbx_ascii(std::string_view data, const std::string& name, FbxNode& root);

/// True when `data` starts with the binary FBX magic and holds a whole header.
bool is_fbx_binary(std::string_view data);

/// Parses a binary FBX file, zlib-compressed arrays included (`name` is used in messages, with the byte).
Status read_fbx_binary(std::string_view data, const std::string& name, FbxNode& root);

/// pick_scene_meshes, also saying how each entry was found ("chosen", "node named Cage", ...).
Status pick_with_reasons(const SceneFile& scene, const SceneChoice& choice, long& character, long& cage,
                         std::string& character_why, std::string& cage_why);

}  // namespace cagelab::app::scene_detail
