#include "render/geometry.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <utility>

#include "cagelab/normals.h"

namespace cagelab::render {

void flatten_positions(const Eigen::MatrixXd& V, std::vector<float>& out) {
  const long n = V.rows();
  out.resize(static_cast<size_t>(n) * 3);
  const double* x = V.data();
  const double* y = x + n;
  const double* z = y + n;
  if (V.cols() < 3) {
    std::fill(out.begin(), out.end(), 0.0f);
    return;
  }
  for (long i = 0; i < n; ++i) {
    out[3 * i + 0] = static_cast<float>(x[i]);
    out[3 * i + 1] = static_cast<float>(y[i]);
    out[3 * i + 2] = static_cast<float>(z[i]);
  }
}

std::vector<std::uint32_t> flatten_triangles(const Eigen::MatrixXi& F) {
  std::vector<std::uint32_t> t(static_cast<size_t>(F.rows()) * 3);
  for (long f = 0; f < F.rows(); ++f)
    for (int c = 0; c < 3; ++c) t[3 * f + c] = static_cast<std::uint32_t>(F(f, c));
  return t;
}

void vertex_normals(const std::vector<float>& P, const std::vector<std::uint32_t>& T, std::vector<float>& N) {
  using Rows = Eigen::Matrix<float, Eigen::Dynamic, 3, Eigen::RowMajor>;
  using Triangles = Eigen::Matrix<std::uint32_t, Eigen::Dynamic, 3, Eigen::RowMajor>;
  const Eigen::Index nv = static_cast<Eigen::Index>(P.size() / 3), nt = static_cast<Eigen::Index>(T.size() / 3);
  N.resize(P.size());
  Eigen::Map<Rows>(N.data(), nv, 3) =
      cagelab::vertex_normals(Eigen::Map<const Rows>(P.data(), nv, 3), Eigen::Map<const Triangles>(T.data(), nt, 3));
}

namespace {
std::uint64_t edge_key(std::uint32_t a, std::uint32_t b) {
  if (a > b) std::swap(a, b);
  return (static_cast<std::uint64_t>(a) << 32) | b;
}
}  // namespace

std::vector<std::uint32_t> unique_edges(const std::vector<std::uint32_t>& T) {
  return unique_edges(T, Eigen::MatrixXi(0, 4));
}

std::vector<std::uint32_t> unique_edges(const std::vector<std::uint32_t>& T, const Eigen::MatrixXi& quads) {
  std::vector<std::uint64_t> hidden;
  if (quads.cols() == 4)
    for (Eigen::Index q = 0; q < quads.rows(); ++q)
      hidden.push_back(edge_key(static_cast<std::uint32_t>(quads(q, 0)), static_cast<std::uint32_t>(quads(q, 2))));
  std::sort(hidden.begin(), hidden.end());
  std::vector<std::uint64_t> keys;
  keys.reserve(T.size());
  for (size_t f = 0; f + 2 < T.size(); f += 3)
    for (int c = 0; c < 3; ++c) {
      std::uint32_t a = T[f + c], b = T[f + (c + 1) % 3];
      if (a == b) continue;
      const std::uint64_t k = edge_key(a, b);
      if (!std::binary_search(hidden.begin(), hidden.end(), k)) keys.push_back(k);
    }
  std::sort(keys.begin(), keys.end());
  keys.erase(std::unique(keys.begin(), keys.end()), keys.end());
  std::vector<std::uint32_t> e(keys.size() * 2);
  for (size_t i = 0; i < keys.size(); ++i) {
    e[2 * i] = static_cast<std::uint32_t>(keys[i] >> 32);
    e[2 * i + 1] = static_cast<std::uint32_t>(keys[i] & 0xffffffffu);
  }
  return e;
}

void icosphere(int level, std::vector<float>& P, std::vector<std::uint32_t>& T) {
  const float t = (1.0f + std::sqrt(5.0f)) / 2.0f;
  P = {-1, t,  0,  1, t, 0,  -1, -t, 0,  1, -t, 0, 0,  -1, t,  0,  1, t,
       0,  -1, -t, 0, 1, -t, t,  0,  -1, t, 0,  1, -t, 0,  -1, -t, 0, 1};
  T = {0, 11, 5, 0, 5, 1, 0, 1, 7, 0, 7, 10, 0, 10, 11, 1, 5, 9, 5, 11, 4,  11, 10, 2,  10, 7, 6, 7, 1, 8,
       3, 9,  4, 3, 4, 2, 3, 2, 6, 3, 6, 8,  3, 8,  9,  4, 9, 5, 2, 4,  11, 6,  2,  10, 8,  6, 7, 9, 8, 1};
  auto normalise = [&](size_t i) {
    float* p = &P[3 * i];
    const float l = std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
    p[0] /= l;
    p[1] /= l;
    p[2] /= l;
  };
  for (size_t i = 0; i < P.size() / 3; ++i) normalise(i);
  for (int l = 0; l < level; ++l) {
    std::map<std::pair<std::uint32_t, std::uint32_t>, std::uint32_t> mid;
    auto midpoint = [&](std::uint32_t a, std::uint32_t b) {
      const auto key = std::minmax(a, b);
      auto it = mid.find(key);
      if (it != mid.end()) return it->second;
      const std::uint32_t id = static_cast<std::uint32_t>(P.size() / 3);
      for (int c = 0; c < 3; ++c) P.push_back(0.5f * (P[3 * a + c] + P[3 * b + c]));
      normalise(id);
      mid.emplace(key, id);
      return id;
    };
    std::vector<std::uint32_t> next;
    next.reserve(T.size() * 4);
    for (size_t f = 0; f < T.size(); f += 3) {
      const std::uint32_t a = T[f], b = T[f + 1], c = T[f + 2];
      const std::uint32_t ab = midpoint(a, b), bc = midpoint(b, c), ca = midpoint(c, a);
      next.insert(next.end(), {a, ab, ca, b, bc, ab, c, ca, bc, ab, bc, ca});
    }
    T.swap(next);
  }
}

}  // namespace cagelab::render
