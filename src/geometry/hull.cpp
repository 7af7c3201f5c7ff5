#include "cohort/geometry/hull.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>

namespace cohort {
namespace {

// In 3D a corral (the affinely independent support set of Wolfe's algorithm) has at most 4 points.
constexpr int kMaxCorral = 4;

// Relative tolerances, scaled by the largest |shifted vertex| (the problem's length scale).
constexpr double kOptimalityTolerance = 1e-13;  // Wolfe's optimality gap |x|^2 - min <x, p_j>
constexpr double kInsideTolerance = 1e-12;      // |x| below this * scale counts as inside (4)/(12)
constexpr double kIndependenceTolerance = 1e-12;  // corral direction below this is dependent

// The corral: shifted points and their convex weights.
struct Corral {
  Vec3 point[kMaxCorral];
  std::size_t index[kMaxCorral];
  double weight[kMaxCorral];
  int size = 0;

  Vec3 combination() const {
    Vec3 x;
    for (int k = 0; k < size; ++k) x += point[k] * weight[k];
    return x;
  }
  void remove(int k) {
    for (int l = k + 1; l < size; ++l) {
      point[l - 1] = point[l];
      index[l - 1] = index[l];
      weight[l - 1] = weight[l];
    }
    --size;
  }
};

// Affine weights alpha (sum 1) of the point of aff(corral) nearest the origin. Modified
// Gram-Schmidt on the edge vectors p_k - p_0 (with one re-orthogonalisation pass) keeps the
// conditioning of the edges rather than squaring it as normal equations would. Returns false when
// the points are (numerically) affinely dependent.
bool affine_minimizer(const Corral& c, double alpha[kMaxCorral]) {
  const int m = c.size;
  if (m == 1) {
    alpha[0] = 1.0;
    return true;
  }
  const Vec3& p0 = c.point[0];
  Vec3 q[kMaxCorral - 1];
  double r[kMaxCorral - 1][kMaxCorral - 1] = {};
  for (int k = 0; k < m - 1; ++k) {
    const Vec3 edge = c.point[k + 1] - p0;
    Vec3 v = edge;
    for (int pass = 0; pass < 2; ++pass) {
      for (int l = 0; l < k; ++l) {
        const double proj = dot(q[l], v);
        r[l][k] += proj;
        v -= q[l] * proj;
      }
    }
    const double len = norm(v);
    if (!(len > kIndependenceTolerance * norm(edge))) return false;
    r[k][k] = len;
    q[k] = v / len;
  }
  // Minimise |p0 + Q R beta|: R beta = -Q^T p0, then back-substitute.
  double beta[kMaxCorral - 1];
  for (int k = m - 2; k >= 0; --k) {
    double rhs = -dot(q[k], p0);
    for (int l = k + 1; l < m - 1; ++l) rhs -= r[k][l] * beta[l];
    beta[k] = rhs / r[k][k];
  }
  double sum = 0.0;
  for (int k = 0; k < m - 1; ++k) {
    alpha[k + 1] = beta[k];
    sum += beta[k];
  }
  alpha[0] = 1.0 - sum;
  for (int k = 0; k < m; ++k) {
    if (!std::isfinite(alpha[k])) return false;
  }
  return true;
}

// Fast path for the common case of the containment metric: a planar hull (every vertex and the
// point at one height, as for ground robots) of a few vertices with the point inside. In the
// plane a point is in the hull exactly when it is in some triangle of three vertices
// (Caratheodory), a test of a few determinants; when no triangle holds it, Wolfe's algorithm
// below gives the distance.
constexpr std::size_t kFastPathVertices = 6;

bool inside_planar_triangles(const Vec3& p, std::span<const Vec3> v) {
  const std::size_t n = v.size();
  if (n < 3 || n > kFastPathVertices) return false;
  for (const Vec3& w : v) {
    if (w.z != p.z) return false;
  }
  const auto cross = [&](const Vec3& a, const Vec3& b) {  // z of (a - p) x (b - p)
    return (a.x - p.x) * (b.y - p.y) - (a.y - p.y) * (b.x - p.x);
  };
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = i + 1; j < n; ++j) {
      const double ij = cross(v[i], v[j]);
      for (std::size_t k = j + 1; k < n; ++k) {
        const double jk = cross(v[j], v[k]);
        const double ki = cross(v[k], v[i]);
        // p is inside (or on) triangle ijk when the three signed areas share a sign; a triangle
        // of zero area holds nothing here.
        const bool positive = ij >= 0.0 && jk >= 0.0 && ki >= 0.0;
        const bool negative = ij <= 0.0 && jk <= 0.0 && ki <= 0.0;
        if ((positive || negative) && (ij != 0.0 || jk != 0.0 || ki != 0.0)) return true;
      }
    }
  }
  return false;
}

}  // namespace

double distance_to_hull(const Vec3& point, std::span<const Vec3> vertices) {
  if (vertices.empty()) return 0.0;  // precondition violated; a defined answer beats UB
  if (inside_planar_triangles(point, vertices)) return 0.0;

  // Shift so the question becomes the min-norm point of conv(p_j), p_j = v_j - point; start from
  // the nearest vertex.
  double scale = 0.0;
  std::size_t start = 0;
  double start_norm2 = 0.0;
  for (std::size_t j = 0; j < vertices.size(); ++j) {
    const double n2 = norm_squared(vertices[j] - point);
    scale = std::max(scale, n2);
    if (j == 0 || n2 < start_norm2) {
      start = j;
      start_norm2 = n2;
    }
  }
  scale = std::sqrt(scale);
  if (!(scale > 0.0)) return 0.0;  // every vertex is the query point (or input is not finite)

  Corral corral;
  corral.point[0] = vertices[start] - point;
  corral.index[0] = start;
  corral.weight[0] = 1.0;
  corral.size = 1;
  Vec3 x = corral.point[0];
  double x_norm2 = norm_squared(x);

  // Wolfe's algorithm terminates finitely in exact arithmetic; the cap only stops rounding-induced
  // cycling. Each major step strictly decreases |x|, and we stop the moment it does not.
  const std::size_t max_major = 64 + 8 * std::min<std::size_t>(vertices.size(), 1u << 20);
  for (std::size_t major = 0; major < max_major; ++major) {
    if (std::sqrt(x_norm2) <= kInsideTolerance * scale) return 0.0;

    // Major step: the vertex that most violates the supporting hyperplane <x, y> = |x|^2.
    std::size_t best = 0;
    double best_dot = 0.0;
    for (std::size_t j = 0; j < vertices.size(); ++j) {
      const double d = dot(x, vertices[j] - point);
      if (j == 0 || d < best_dot) {
        best = j;
        best_dot = d;
      }
    }
    // x is optimal when no vertex lies (noticeably) beyond the hyperplane through x normal to x.
    if (x_norm2 - best_dot <= kOptimalityTolerance * scale * std::sqrt(x_norm2)) break;
    bool already_in = false;
    for (int k = 0; k < corral.size; ++k) already_in = already_in || corral.index[k] == best;
    if (already_in || corral.size == kMaxCorral) break;  // only rounding can bring us here

    Corral trial = corral;
    trial.point[trial.size] = vertices[best] - point;
    trial.index[trial.size] = best;
    trial.weight[trial.size] = 0.0;
    ++trial.size;

    // Minor steps: move towards the affine minimiser until it lies inside the corral's simplex,
    // dropping the points whose weights reach zero on the way.
    bool ok = true;
    for (int minor = 0; minor < kMaxCorral + 1; ++minor) {
      double alpha[kMaxCorral];
      if (!affine_minimizer(trial, alpha)) {
        ok = false;
        break;
      }
      bool interior = true;
      for (int k = 0; k < trial.size; ++k) interior = interior && alpha[k] > 0.0;
      if (interior) {
        for (int k = 0; k < trial.size; ++k) trial.weight[k] = alpha[k];
        // All barycentric weights of a full-dimensional corral positive: the origin is strictly
        // inside that tetrahedron, hence inside the hull.
        if (trial.size == kMaxCorral) return 0.0;
        break;
      }
      // Largest step theta in [0, 1] along weight -> alpha that keeps every weight >= 0.
      double theta = 1.0;
      int leaving = -1;
      for (int k = 0; k < trial.size; ++k) {
        if (alpha[k] > 0.0) continue;
        const double denom = trial.weight[k] - alpha[k];
        const double t = denom > 0.0 ? trial.weight[k] / denom : 0.0;
        if (leaving < 0 || t < theta) {
          theta = t;
          leaving = k;
        }
      }
      for (int k = 0; k < trial.size; ++k) {
        trial.weight[k] = (1.0 - theta) * trial.weight[k] + theta * alpha[k];
      }
      trial.weight[leaving] = 0.0;
      for (int k = trial.size - 1; k >= 0; --k) {
        if (!(trial.weight[k] > 0.0)) trial.remove(k);
      }
      if (trial.size == 0) {
        ok = false;
        break;
      }
    }
    if (!ok) break;

    // Renormalise against rounding drift so x stays a convex combination.
    double total = 0.0;
    for (int k = 0; k < trial.size; ++k) total += trial.weight[k];
    for (int k = 0; k < trial.size; ++k) trial.weight[k] /= total;
    const Vec3 next = trial.combination();
    const double next_norm2 = norm_squared(next);
    if (!(next_norm2 < x_norm2)) break;  // no progress: rounding level reached
    corral = trial;
    x = next;
    x_norm2 = next_norm2;
  }

  const double distance = std::sqrt(x_norm2);
  return distance <= kInsideTolerance * scale ? 0.0 : distance;
}

}  // namespace cohort
