#pragma once
/// The table of coordinate types CageLab binds with: one entry per type, read by everything that lists,
/// parses or shows a type (command line, panels, comparison, benchmark, weights and session files).
/// Adding a type means adding its entry here and its kernel in coords/ (dispatched by bind(), bind.h).
///
///   for (const CoordType& t : coord_types()) std::cout << t.token << ": " << t.label << "\n";
///   CoordKind k;
///   if (parse_coord_kind("green", k)) ... coord_type(k).face_terms ...
#include <array>
#include <cmath>
#include <cstdint>
#include <string>

namespace cagelab {

enum class CoordKind {
  None,
  MeanValue,
  Green,
  Harmonic,
  QuadMeanValue,
  TriquadGreen,
  Somigliana,
  MaxEntropy,
  MaxLikelihood,
  BoundedBiharmonic,
  LocalBarycentric,
};

/// How far a type guarantees a property.
enum class Holds {
  No,             ///< not in general
  Approximately,  ///< to the accuracy of its grid
  Exactly,        ///< to rounding
};

/// A numeric parameter of one or more coordinate types (given as `--KEY` on the command line and
/// saved under KEY in session files).
enum class CoordParamId { Grid, Nu, Gamma, Prior, Weighting, Count };

struct CoordParam {
  CoordParamId id;
  const char* key;    ///< "grid"
  const char* label;  ///< panel label
  const char* help;   ///< one line for --help and tooltips
  double min, max;    ///< accepted range
  double ui_min, ui_max;
  double fallback;  ///< the default value
  bool integer;
  /// For an integer parameter that picks one of several named choices: their names, space-separated,
  /// value 0 first ("--prior NAME" or its number); nullptr otherwise.
  const char* choices;
  /// Applied when deforming, not when binding: changing it needs no new binding (binding_layout.h).
  bool at_deform;
};

inline const std::array<CoordParam, static_cast<size_t>(CoordParamId::Count)>& coord_params() {
  static const std::array<CoordParam, static_cast<size_t>(CoordParamId::Count)> params = {{
      {CoordParamId::Grid, "grid", "Grid", "cells on the longest side of the grid the weights are solved on", 8, 256,
       32, 128, 64, true, nullptr, false},
      {CoordParamId::Nu, "nu", "Poisson ratio", "Poisson ratio of the elastic material", 0, 0.49, 0, 0.49, 0.0, false,
       nullptr, true},
      {CoordParamId::Gamma, "gamma", "Bulging", "bulging: how much the volume swells where the cage stretches", 0, 10,
       0, 2, 0.0, false, nullptr, true},
      {CoordParamId::Prior, "prior", "Prior",
       "prior of maximum entropy coordinates: area (tetrahedron area excess) or solid-angle", 0, 1, 0, 1, 0, true,
       "area solid-angle", false},
      {CoordParamId::Weighting, "weighting", "Weighting",
       "weighting of local barycentric coordinates' total variation by the geodesic distance d from each cage vertex: "
       "constant, linear (d), square (d², the paper's default) or square-root",
       0, 3, 0, 3, 2, true, "constant linear square square-root", false},
  }};
  return params;
}

inline const CoordParam& coord_param(CoordParamId id) { return coord_params()[static_cast<size_t>(id)]; }

/// Values of every parameter (each type reads the ones it takes).
struct CoordParams {
  std::array<double, static_cast<size_t>(CoordParamId::Count)> value{};
  CoordParams() {
    for (const CoordParam& p : coord_params()) value[static_cast<size_t>(p.id)] = p.fallback;
  }
  double operator[](CoordParamId id) const { return value[static_cast<size_t>(id)]; }
  double& operator[](CoordParamId id) { return value[static_cast<size_t>(id)]; }
  int grid() const { return static_cast<int>((*this)[CoordParamId::Grid]); }
  bool operator==(const CoordParams& o) const { return value == o.value; }
  bool operator!=(const CoordParams& o) const { return value != o.value; }
};

/// The name of choice `i` of a parameter with choices ("" when there is none).
inline std::string coord_param_choice(const CoordParam& p, int i) {
  if (!p.choices || i < 0) return {};
  const std::string c = p.choices;
  size_t b = 0;
  for (int k = 0; k < i; ++k) {
    b = c.find(' ', b);
    if (b == std::string::npos) return {};
    ++b;
  }
  return c.substr(b, c.find(' ', b) - b);
}

/// "exact", "approx" (to the accuracy of a grid) or "no", as reports print it.
inline const char* holds_word(Holds h) {
  return h == Holds::Exactly ? "exact" : h == Holds::Approximately ? "approx" : "no";
}

/// One coordinate type.
struct CoordType {
  CoordKind kind;
  const char* token;       ///< command-line and file name: "mvc"
  const char* aliases;     ///< other accepted names, space-separated
  const char* label;       ///< panel name: "Mean value"
  const char* reference;   ///< the paper it implements
  bool face_terms;         ///< has face columns Psi beside W (binding_layout.h gives their count)
  bool on_grid;            ///< solved on a regular grid inside the cage
  bool quads;              ///< integrates a cage's quads as bilinear patches (others use its triangles)
  uint32_t params;         ///< bit i set: takes parameter CoordParamId(i)
  Holds non_negative;      ///< W ≥ 0
  Holds linear_precision;  ///< reproduces the character at rest (and follows similarities of the cage)
  Holds interpolating;     ///< on the cage, the weights are the face's barycentric (hat) functions
  bool takes(CoordParamId id) const { return (params >> static_cast<unsigned>(id)) & 1u; }
};

inline constexpr uint32_t coord_param_bit(CoordParamId id) { return 1u << static_cast<unsigned>(id); }

inline const std::array<CoordType, 10>& coord_types() {
  static const std::array<CoordType, 10> types = {{
      {CoordKind::MeanValue, "mvc", "mean-value meanvalue", "Mean value",
       "Ju, Schaefer, Warren: Mean Value Coordinates for Closed Triangular Meshes (SIGGRAPH 2005)", false, false, false,
       0, Holds::No, Holds::Exactly, Holds::Exactly},
      {CoordKind::Green, "green", "gc", "Green", "Lipman, Levin, Cohen-Or: Green Coordinates (SIGGRAPH 2008)", true,
       false, false, 0, Holds::No, Holds::Exactly, Holds::No},
      {CoordKind::Harmonic, "harmonic", "hc", "Harmonic",
       "Joshi, Meyer, DeRose, Green, Sanocki: Harmonic Coordinates for Character Articulation (SIGGRAPH 2007)", false,
       true, false, coord_param_bit(CoordParamId::Grid), Holds::Exactly, Holds::Approximately, Holds::Approximately},
      {CoordKind::QuadMeanValue, "qmvc", "quad-mean-value", "Quad mean value",
       "Thiery, Memari, Boubekeur: Mean Value Coordinates for Quad Cages in 3D (SIGGRAPH Asia 2018)", false, false,
       true, 0, Holds::No, Holds::Exactly, Holds::Exactly},
      {CoordKind::TriquadGreen, "qgc", "triquad-green", "Triquad Green",
       "Thiery, Boubekeur: Green Coordinates for Triquad Cages in 3D (SIGGRAPH Asia 2022)", true, false, true, 0,
       Holds::No, Holds::Exactly, Holds::No},
      {CoordKind::Somigliana, "somigliana", "sc", "Somigliana",
       "Chen, de Goes, Desbrun: Somigliana Coordinates: an Elasticity-Derived Approach for Cage Deformation "
       "(SIGGRAPH 2023), closed-form integrals after Thiery, Michel, Chen (SIGGRAPH 2024)",
       true, false, false, coord_param_bit(CoordParamId::Nu) | coord_param_bit(CoordParamId::Gamma), Holds::No,
       Holds::Exactly, Holds::No},
      {CoordKind::MaxEntropy, "mec", "max-entropy maxent", "Maximum entropy",
       "Hormann, Sukumar: Maximum Entropy Coordinates for Arbitrary Polytopes (SGP 2008)", false, false, false,
       coord_param_bit(CoordParamId::Prior), Holds::Exactly, Holds::Exactly, Holds::Exactly},
      {CoordKind::MaxLikelihood, "mlc", "max-likelihood", "Maximum likelihood",
       "Chang, Deng, Hormann: Maximum Likelihood Coordinates (SGP 2023)", false, false, false, 0, Holds::Exactly,
       Holds::Exactly, Holds::Exactly},
      // Bounded biharmonic weights reproduce constants only: not linearly precise.
      {CoordKind::BoundedBiharmonic, "bbw", "bounded-biharmonic", "Bounded biharmonic",
       "Jacobson, Baran, Popovic, Sorkine: Bounded Biharmonic Weights for Real-Time Deformation (SIGGRAPH 2011)", false,
       true, false, coord_param_bit(CoordParamId::Grid), Holds::Exactly, Holds::No, Holds::Approximately},
      {CoordKind::LocalBarycentric, "lbc", "local-barycentric", "Local barycentric",
       "Zhang, Deng, Liu, Patane, Bouaziz, Hormann, Liu: Local Barycentric Coordinates (SIGGRAPH Asia 2014)", false,
       true, false, coord_param_bit(CoordParamId::Grid) | coord_param_bit(CoordParamId::Weighting), Holds::Exactly,
       Holds::Approximately, Holds::Approximately},
  }};
  return types;
}

/// The entry of a kind; nullptr for CoordKind::None.
inline const CoordType* find_coord_type(CoordKind k) {
  for (const CoordType& t : coord_types())
    if (t.kind == k) return &t;
  return nullptr;
}

/// The entry of a kind that is in the table (not CoordKind::None).
inline const CoordType& coord_type(CoordKind k) {
  const CoordType* t = find_coord_type(k);
  return t ? *t : coord_types()[0];
}

/// True when the kind binds with per-face terms (Psi).
inline bool has_face_terms(CoordKind k) {
  const CoordType* t = find_coord_type(k);
  return t && t->face_terms;
}

/// Short name as used on the command line and in files: the entry's token, or "none".
inline const char* coord_kind_name(CoordKind k) {
  const CoordType* t = find_coord_type(k);
  return t ? t->token : "none";
}

/// Human-readable name for panels: the entry's label, or "No coords".
inline const char* coord_kind_label(CoordKind k) {
  const CoordType* t = find_coord_type(k);
  return t ? t->label : "No coords";
}

/// Parses a token or alias of the table, or "none"; false for anything else.
inline bool parse_coord_kind(const std::string& s, CoordKind& out) {
  if (s == "none") {
    out = CoordKind::None;
    return true;
  }
  for (const CoordType& t : coord_types()) {
    if (s == t.token) {
      out = t.kind;
      return true;
    }
    const std::string aliases = std::string(" ") + t.aliases + " ";
    if (!s.empty() && s.find(' ') == std::string::npos && aliases.find(" " + s + " ") != std::string::npos) {
      out = t.kind;
      return true;
    }
  }
  return false;
}

/// The tokens of the table for help and error texts: "mvc, green or harmonic" (`last` joins the last
/// two; "" lists them all with `sep`).
inline std::string coord_tokens(const char* last = " or ", const char* sep = ", ") {
  std::string s;
  const auto& types = coord_types();
  for (size_t i = 0; i < types.size(); ++i) {
    if (i > 0) s += (i + 1 == types.size() && *last) ? last : sep;
    s += types[i].token;
  }
  return s;
}

/// Checks a parameter value against its range; the message names the parameter ("grid 300 is out of
/// range (8-256)"), empty when the value is accepted.
inline std::string check_coord_param(CoordParamId id, double v) {
  const CoordParam& p = coord_param(id);
  auto num = [&](double x) {
    std::string t = std::to_string(x);
    if (p.integer || x == std::floor(x)) t = std::to_string(static_cast<long long>(x));
    return t;
  };
  if (!std::isfinite(v) || v < p.min || v > p.max || (p.integer && v != std::floor(v)))
    return std::string(p.key) + " " + (std::isfinite(v) ? num(v) : std::string("(not finite)")) + " is out of range (" +
           num(p.min) + "-" + num(p.max) + ")";
  return {};
}

}  // namespace cagelab
