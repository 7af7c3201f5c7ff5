#include "cohort/geometry/hull.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <vector>

namespace cohort {
namespace {

constexpr double kTight = 1e-12;

double hull(const Vec3& p, const std::vector<Vec3>& v) { return distance_to_hull(p, v); }

TEST(DistanceToHull, Triangle) {
  const std::vector<Vec3> t = {{0, 0, 0}, {2, 0, 0}, {0, 2, 0}};
  EXPECT_EQ(hull({0.5, 0.5, 0}, t), 0.0);
  EXPECT_EQ(hull({1, 0, 0}, t), 0.0);  // on an edge
  EXPECT_EQ(hull({0, 2, 0}, t), 0.0);  // on a vertex
  // Beyond the hypotenuse x + y = 2: perpendicular distance.
  EXPECT_NEAR(hull({2, 2, 0}, t), std::sqrt(2.0), kTight);
  // Beyond the vertex (2, 0, 0).
  EXPECT_NEAR(hull({4, -1, 0}, t), std::sqrt(5.0), kTight);
  // Above the interior: the height.
  EXPECT_NEAR(hull({0.5, 0.5, -3}, t), 3.0, kTight);
  // Above and beyond an edge: the edge y = 0 at (1, 0, 0) -> (0, -3, 4) away.
  EXPECT_NEAR(hull({1, -3, 4}, t), 5.0, kTight);
}

TEST(DistanceToHull, SegmentAndPoint) {
  const std::vector<Vec3> s = {{0, 0, 0}, {2, 0, 0}};
  EXPECT_NEAR(hull({1, 3, 4}, s), 5.0, kTight);
  EXPECT_NEAR(hull({-3, 4, 0}, s), 5.0, kTight);
  EXPECT_NEAR(hull({5, 0, 4}, s), 5.0, kTight);
  EXPECT_EQ(hull({1.5, 0, 0}, s), 0.0);

  const std::vector<Vec3> one = {{1, 1, 1}};
  EXPECT_EQ(hull({1, 1, 1}, one), 0.0);
  EXPECT_NEAR(hull({4, 5, 1}, one), 5.0, kTight);
}

TEST(DistanceToHull, CoplanarSquare) {
  const std::vector<Vec3> sq = {{-1, -1, 0}, {1, -1, 0}, {1, 1, 0}, {-1, 1, 0}};
  EXPECT_NEAR(hull({0.3, -0.2, 2.5}, sq), 2.5, kTight);
  EXPECT_NEAR(hull({0.0, 0.0, -0.001}, sq), 0.001, kTight);
  EXPECT_EQ(hull({0.3, -0.2, 0}, sq), 0.0);
  EXPECT_NEAR(hull({2, 0, 0}, sq), 1.0, kTight);
  EXPECT_NEAR(hull({3, 3, 0}, sq), 2 * std::sqrt(2.0), kTight);
  EXPECT_NEAR(hull({3, 0, 4}, sq), std::sqrt(4.0 + 16.0), kTight);
}

TEST(DistanceToHull, Tetrahedron) {
  const std::vector<Vec3> t = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  EXPECT_EQ(hull({0.1, 0.1, 0.1}, t), 0.0);
  EXPECT_EQ(hull({0.25, 0.25, 0.25}, t), 0.0);
  EXPECT_EQ(hull({0.5, 0.5, 0.0}, t), 0.0);  // on a face's edge
  EXPECT_NEAR(hull({1, 1, 1}, t), 2.0 / std::sqrt(3.0), kTight);
  EXPECT_NEAR(hull({-1, -1, -1}, t), std::sqrt(3.0), kTight);
  EXPECT_NEAR(hull({0.2, 0.3, -2}, t), 2.0, kTight);
}

TEST(DistanceToHull, CubeAndManyVertices) {
  std::vector<Vec3> cube;
  for (int i = 0; i < 8; ++i)
    cube.push_back({i & 1 ? 1.0 : -1.0, i & 2 ? 1.0 : -1.0, i & 4 ? 1.0 : -1.0});
  EXPECT_EQ(hull({0.9, -0.9, 0.3}, cube), 0.0);
  EXPECT_NEAR(hull({3, 0, 0}, cube), 2.0, kTight);
  EXPECT_NEAR(hull({2, 2, 2}, cube), std::sqrt(3.0), kTight);

  // A regular 100-gon of radius 1 in the xy-plane: above the center, and beyond the vertex at 0.
  std::vector<Vec3> polygon;
  for (int k = 0; k < 100; ++k) {
    const double a = 2 * std::numbers::pi * k / 100;
    polygon.push_back({std::cos(a), std::sin(a), 0});
  }
  EXPECT_NEAR(hull({0.1, 0.2, 1.5}, polygon), 1.5, kTight);
  EXPECT_NEAR(hull({3, 0, 0}, polygon), 2.0, kTight);
  EXPECT_EQ(hull({0.5, -0.5, 0}, polygon), 0.0);
}

TEST(DistanceToHull, DuplicateVertices) {
  const std::vector<Vec3> t = {{0, 0, 0}, {2, 0, 0}, {0, 2, 0}, {2, 0, 0},
                               {0, 0, 0}, {0, 2, 0}, {2, 0, 0}, {0, 0, 0}};
  EXPECT_NEAR(hull({2, 2, 0}, t), std::sqrt(2.0), kTight);
  EXPECT_EQ(hull({0.5, 0.5, 0}, t), 0.0);
  const std::vector<Vec3> same(6, Vec3{1, 2, 3});
  EXPECT_NEAR(hull({1, 2, 7}, same), 4.0, kTight);
  EXPECT_EQ(hull({1, 2, 3}, same), 0.0);
}

TEST(DistanceToHull, FarFromOriginAndLargeScale) {
  const Vec3 o{1e6, -2e6, 3e5};
  const std::vector<Vec3> t = {o, o + Vec3{2, 0, 0}, o + Vec3{0, 2, 0}};
  EXPECT_NEAR(hull(o + Vec3{2, 2, 0}, t), std::sqrt(2.0), 1e-8);
  EXPECT_EQ(hull(o + Vec3{0.5, 0.5, 0}, t), 0.0);
  const std::vector<Vec3> big = {{-1e4, -1e4, 0}, {1e4, -1e4, 0}, {0, 1e4, 0}};
  EXPECT_NEAR(hull({0, 0, 5e3}, big), 5e3, 1e-8);
}

// ---- Brute force: min over simplices of <= 3 vertices, 0 inside any tetrahedron (Caratheodory).

double point_segment(const Vec3& p, const Vec3& a, const Vec3& b) {
  const Vec3 ab = b - a;
  const double len2 = norm_squared(ab);
  double t = len2 > 0 ? dot(p - a, ab) / len2 : 0.0;
  t = std::clamp(t, 0.0, 1.0);
  return norm(p - (a + ab * t));
}

double point_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  double best = std::min({point_segment(p, a, b), point_segment(p, b, c), point_segment(p, c, a)});
  const Vec3 n = cross(b - a, c - a);
  const double n_len = norm(n);
  // Slivers are covered by their edges to within their width; their normal is unreliable.
  if (n_len <= 1e-10 * norm(b - a) * norm(c - a)) return best;
  // The projection is inside when it is on the inner side of all three edges.
  const bool inside = dot(cross(b - a, p - a), n) >= 0 && dot(cross(c - b, p - b), n) >= 0 &&
                      dot(cross(a - c, p - c), n) >= 0;
  if (inside) best = std::min(best, std::abs(dot(p - a, n)) / n_len);
  return best;
}

bool in_tetrahedron(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  const double vol = dot(b - a, cross(c - a, d - a));
  const double size = norm(b - a) * norm(c - a) * norm(d - a);
  if (std::abs(vol) <= 1e-10 * size) return false;  // flat: its faces cover it
  const double v1 = dot(p - a, cross(c - a, d - a));
  const double v2 = dot(b - a, cross(p - a, d - a));
  const double v3 = dot(b - a, cross(c - a, p - a));
  const double v0 = vol - v1 - v2 - v3;  // all measured from a, so a far p cannot cancel
  const double s = vol > 0 ? 1.0 : -1.0;
  return s * v0 >= 0 && s * v1 >= 0 && s * v2 >= 0 && s * v3 >= 0;
}

double brute_force(const Vec3& p, const std::vector<Vec3>& v) {
  const std::size_t n = v.size();
  double best = INFINITY;
  for (std::size_t i = 0; i < n; ++i) {
    best = std::min(best, norm(p - v[i]));
    for (std::size_t j = i + 1; j < n; ++j) {
      best = std::min(best, point_segment(p, v[i], v[j]));
      for (std::size_t k = j + 1; k < n; ++k) {
        best = std::min(best, point_triangle(p, v[i], v[j], v[k]));
        for (std::size_t l = k + 1; l < n; ++l) {
          if (in_tetrahedron(p, v[i], v[j], v[k], v[l])) return 0.0;
        }
      }
    }
  }
  return best;
}

TEST(DistanceToHull, AgreesWithBruteForceOnRandomInstances) {
  std::mt19937_64 rng(20240601);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::uniform_int_distribution<int> count(1, 8);
  const auto random_unit = [&] {
    Vec3 d;
    do d = {u(rng), u(rng), u(rng)};
    while (norm(d) < 0.1);
    return d / norm(d);
  };
  int zero = 0;
  int positive = 0;
  for (int trial = 0; trial < 6000; ++trial) {
    const int kind = trial % 4;  // 0,1 general, 2 coplanar, 3 collinear
    const int n = count(rng);
    const double scale = std::pow(10.0, std::uniform_int_distribution<int>(-2, 3)(rng));
    const Vec3 offset = Vec3{u(rng), u(rng), u(rng)} * (10 * scale);
    const Vec3 e1 = random_unit();
    Vec3 e2 = cross(e1, random_unit());
    e2 = e2 / norm(e2);
    std::vector<Vec3> v;
    for (int k = 0; k < n; ++k) {
      Vec3 q;
      if (kind <= 1) q = {u(rng), u(rng), u(rng)};
      if (kind == 2) q = e1 * u(rng) + e2 * u(rng);
      if (kind == 3) q = e1 * u(rng);
      v.push_back(offset + q * scale);
    }
    if (n > 2 && trial % 7 == 0) v.push_back(v[1]);  // a duplicate
    Vec3 p;
    if (kind == 2 && trial % 8 < 4) {
      p = offset + (e1 * (1.5 * u(rng)) + e2 * (1.5 * u(rng))) * scale;  // in the plane
    } else if (kind == 3 && trial % 8 < 4) {
      p = offset + e1 * (1.5 * u(rng)) * scale;  // on the line
    } else if (trial % 11 == 0) {
      p = v.back();  // exactly a vertex
    } else if (trial % 11 == 1 && n > 1) {
      p = (v[0] + v[1]) * 0.5;  // an edge midpoint (a segment of the hull or inside it)
    } else {
      const double reach = kind == 1 ? 0.7 : 1.5;  // kind 1 lands inside often
      p = offset + Vec3{reach * u(rng), reach * u(rng), reach * u(rng)} * scale;
    }
    const double got = distance_to_hull(p, v);
    const double want = brute_force(p, v);
    ASSERT_TRUE(std::isfinite(got));
    double extent = 0;
    for (const Vec3& w : v) extent = std::max(extent, norm(w - p));
    // Inputs carry rounding of their absolute coordinates; nothing can be exact below that.
    const double tol = 1e-9 * std::max(want, extent) + 1e-14 * norm(offset);
    ASSERT_NEAR(got, want, tol) << "trial " << trial << " kind " << kind << " n " << n;
    (want == 0.0 ? zero : positive) += 1;
  }
  EXPECT_GT(zero, 300);
  EXPECT_GT(positive, 3000);
}

}  // namespace
}  // namespace cohort
