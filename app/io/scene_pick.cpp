// The character / cage guess: which entries of a scene are the character and the cage, by index or by
// node name, with messages that list the file's meshes when the guess fails.
#include <algorithm>
#include <cctype>
#include <sstream>
#include <string>
#include <vector>

#include "app/io/scene_detail.h"
#include "app/io/scene_import.h"

namespace cagelab::app {
namespace {

std::string ascii_lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  return s;
}

std::string describe_entry(const SceneFile& s, long i) {
  const SceneMeshInfo& m = s.meshes[static_cast<size_t>(i)];
  std::ostringstream o;
  o << "[" << i << "] " << (m.node_name.empty() ? "(unnamed node)" : "'" + m.node_name + "'") << ": " << m.vertices
    << " vertices, " << m.faces << " faces";
  return o.str();
}

std::string list_entries(const SceneFile& s) {
  std::string out;
  for (size_t i = 0; i < s.meshes.size(); ++i) out += (i ? "; " : "") + describe_entry(s, static_cast<long>(i));
  return out;
}

// Entries matching `name`: exact, else any case, else (when `contains`) containing it in any case.
std::vector<long> find_by_name(const SceneFile& s, const std::string& name, bool contains, std::string& rule) {
  std::vector<long> hit;
  for (size_t i = 0; i < s.meshes.size(); ++i)
    if (s.meshes[i].node_name == name) hit.push_back(static_cast<long>(i));
  rule = "named " + name;
  if (!hit.empty()) return hit;
  const std::string ln = ascii_lower(name);
  for (size_t i = 0; i < s.meshes.size(); ++i)
    if (ascii_lower(s.meshes[i].node_name) == ln) hit.push_back(static_cast<long>(i));
  rule = "named " + ln + " (any case)";
  if (!hit.empty() || !contains) return hit;
  for (size_t i = 0; i < s.meshes.size(); ++i)
    if (ascii_lower(s.meshes[i].node_name).find(ln) != std::string::npos) hit.push_back(static_cast<long>(i));
  rule = "whose name contains \"" + ln + "\"";
  return hit;
}

Status pick_one(const SceneFile& s, long index, const std::string& what, long& out) {
  if (index < 0 || index >= static_cast<long>(s.meshes.size()))
    return Status::error(s.path + ": there is no mesh " + std::to_string(index) + " to use as the " + what +
                         " (the file holds " + std::to_string(s.meshes.size()) + ": " + list_entries(s) + ")");
  out = index;
  return Status::success();
}

}  // namespace

namespace scene_detail {

Status pick_with_reasons(const SceneFile& s, const SceneChoice& choice, long& character, long& cage,
                         std::string& character_why, std::string& cage_why) {
  long cg = -1, ch = -1;
  if (choice.cage >= 0) {
    Status st = pick_one(s, choice.cage, "cage", cg);
    if (!st) return st;
    cage_why = "chosen";
  } else {
    std::string rule;
    const std::vector<long> hit = find_by_name(s, "Cage", true, rule);
    if (hit.empty())
      return Status::error(s.path +
                           ": no node named Cage (in any case, or containing \"cage\") holds a mesh; choose "
                           "the cage among the file's " +
                           std::to_string(s.meshes.size()) + " meshes: " + list_entries(s));
    if (hit.size() > 1) {
      std::string which;
      for (long h : hit) which += (which.empty() ? "" : "; ") + describe_entry(s, h);
      return Status::error(s.path + ": " + std::to_string(hit.size()) + " nodes " + rule + " could be the cage (" +
                           which + "); choose one");
    }
    cg = hit[0];
    cage_why = "node " + rule;
  }
  if (choice.character >= 0) {
    Status st = pick_one(s, choice.character, "character", ch);
    if (!st) return st;
    character_why = "chosen";
  } else {
    std::string rule;
    std::vector<long> hit = find_by_name(s, "Character", false, rule);
    hit.erase(std::remove(hit.begin(), hit.end(), cg), hit.end());
    if (hit.size() > 1) {
      std::string which;
      for (long h : hit) which += (which.empty() ? "" : "; ") + describe_entry(s, h);
      return Status::error(s.path + ": " + std::to_string(hit.size()) + " nodes " + rule + " could be the character (" +
                           which + "); choose one");
    }
    if (hit.size() == 1) {
      ch = hit[0];
      character_why = "node " + rule;
    } else {
      for (size_t i = 0; i < s.meshes.size(); ++i)
        if (static_cast<long>(i) != cg && (ch < 0 || s.meshes[i].vertices > s.meshes[static_cast<size_t>(ch)].vertices))
          ch = static_cast<long>(i);
      if (ch < 0)
        return Status::error(s.path + ": the file holds only the cage (" + describe_entry(s, cg) +
                             "); no mesh is left for the character");
      character_why = "no node named Character: the largest mesh other than the cage";
    }
  }
  if (ch == cg)
    return Status::error(s.path + ": the character and the cage would be the same mesh (" + describe_entry(s, ch) +
                         ")");
  character = ch;
  cage = cg;
  return Status::success();
}

}  // namespace scene_detail

Status pick_scene_meshes(const SceneFile& scene, const SceneChoice& choice, long& character, long& cage) {
  std::string a, b;
  return scene_detail::pick_with_reasons(scene, choice, character, cage, a, b);
}

}  // namespace cagelab::app
