#include "cohort/geometry/shapes.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

namespace cohort {
namespace {

constexpr double kTight = 1e-12;

ObstacleGeometry sphere(double r) {
  ObstacleSpec s;
  s.shape = ObstacleShape::kSphere;
  s.radius = r;
  return make_geometry(s);
}

ObstacleGeometry cylinder(double r, double height) {
  ObstacleSpec s;
  s.shape = ObstacleShape::kCylinder;
  s.radius = r;
  s.height = height;
  return make_geometry(s);
}

ObstacleGeometry box(const Vec3& half, double yaw) {
  ObstacleSpec s;
  s.shape = ObstacleShape::kBox;
  s.half_extents = half;
  s.yaw = yaw;
  return make_geometry(s);
}

void expect_vec_near(const Vec3& a, const Vec3& b, double tol) {
  EXPECT_NEAR(a.x, b.x, tol);
  EXPECT_NEAR(a.y, b.y, tol);
  EXPECT_NEAR(a.z, b.z, tol);
}

void expect_unit(const Vec3& n) {
  ASSERT_TRUE(is_finite(n));
  EXPECT_NEAR(norm(n), 1.0, 1e-14);
}

TEST(MakeGeometry, CopiesSizesAndDerivesHalfHeightAndYaw) {
  const ObstacleGeometry c = cylinder(0.5, 3.0);
  EXPECT_EQ(c.shape, ObstacleShape::kCylinder);
  EXPECT_DOUBLE_EQ(c.radius, 0.5);
  EXPECT_DOUBLE_EQ(c.half_height, 1.5);
  EXPECT_LE(cylinder(0.5, 0.0).half_height, 0.0);

  const ObstacleGeometry b = box({1, 2, 3}, std::numbers::pi / 6);
  EXPECT_EQ(b.shape, ObstacleShape::kBox);
  EXPECT_EQ(b.half_extents, (Vec3{1, 2, 3}));
  EXPECT_NEAR(b.cos_yaw, std::sqrt(3.0) / 2, kTight);
  EXPECT_NEAR(b.sin_yaw, 0.5, kTight);

  EXPECT_DOUBLE_EQ(sphere(2.0).radius, 2.0);
}

TEST(SurfaceDistance, SphereOutsideInside) {
  const ObstacleGeometry g = sphere(1.0);
  const Vec3 c{1, 2, 3};
  SurfacePoint s = surface_distance(g, c, c + Vec3{3, 4, 0});
  EXPECT_NEAR(s.distance, 4.0, kTight);
  expect_vec_near(s.normal, {0.6, 0.8, 0.0}, kTight);

  s = surface_distance(g, c, c + Vec3{0, 0, -0.25});
  EXPECT_NEAR(s.distance, -0.75, kTight);
  expect_vec_near(s.normal, {0, 0, -1}, kTight);
}

TEST(SurfaceDistance, InfiniteCylinderIgnoresZ) {
  const ObstacleGeometry g = cylinder(1.0, 0.0);
  const Vec3 c{0, 0, 5};
  SurfacePoint s = surface_distance(g, c, {3, 4, -100});
  EXPECT_NEAR(s.distance, 4.0, kTight);
  expect_vec_near(s.normal, {0.6, 0.8, 0}, kTight);
  s = surface_distance(g, c, {0, 0.5, 1e6});
  EXPECT_NEAR(s.distance, -0.5, kTight);
  expect_vec_near(s.normal, {0, 1, 0}, kTight);
}

TEST(SurfaceDistance, FiniteCylinderMantleCapRimInside) {
  const ObstacleGeometry g = cylinder(1.0, 2.0);  // half height 1, centred on z = 0
  const Vec3 c{0, 0, 0};
  // Beside the mantle.
  SurfacePoint s = surface_distance(g, c, {2.5, 0, 0.5});
  EXPECT_NEAR(s.distance, 1.5, kTight);
  expect_vec_near(s.normal, {1, 0, 0}, kTight);
  // Above the cap.
  s = surface_distance(g, c, {0.3, -0.2, 3.0});
  EXPECT_NEAR(s.distance, 2.0, kTight);
  expect_vec_near(s.normal, {0, 0, 1}, kTight);
  // Below the cap.
  s = surface_distance(g, c, {0.3, -0.2, -1.5});
  EXPECT_NEAR(s.distance, 0.5, kTight);
  expect_vec_near(s.normal, {0, 0, -1}, kTight);
  // Beyond the rim: 3-4-5 triangle from the edge circle.
  s = surface_distance(g, c, {0, 4.0, 5.0});
  EXPECT_NEAR(s.distance, 5.0, kTight);
  expect_vec_near(s.normal, {0, 0.6, 0.8}, kTight);
  // Exactly on the rim.
  s = surface_distance(g, c, {1.0, 0, 1.0});
  EXPECT_NEAR(s.distance, 0.0, kTight);
  expect_unit(s.normal);
  // Inside, nearer the mantle than the caps.
  s = surface_distance(g, c, {0.8, 0, 0.1});
  EXPECT_NEAR(s.distance, -0.2, kTight);
  expect_vec_near(s.normal, {1, 0, 0}, kTight);
  // Inside, nearer the bottom cap.
  s = surface_distance(g, c, {0.1, 0, -0.95});
  EXPECT_NEAR(s.distance, -0.05, kTight);
  expect_vec_near(s.normal, {0, 0, -1}, kTight);
}

TEST(SurfaceDistance, AxisAlignedBox) {
  const ObstacleGeometry g = box({1, 2, 3}, 0.0);
  const Vec3 c{10, 0, 0};
  // In front of a face.
  SurfacePoint s = surface_distance(g, c, c + Vec3{0.5, -4.0, 1.0});
  EXPECT_NEAR(s.distance, 2.0, kTight);
  expect_vec_near(s.normal, {0, -1, 0}, kTight);
  // Beyond a corner: excess (2, 2, 1) -> distance 3.
  s = surface_distance(g, c, c + Vec3{3, -4, 4});
  EXPECT_NEAR(s.distance, 3.0, kTight);
  expect_vec_near(s.normal, Vec3{2, -2, 1} / 3.0, kTight);
  // Beyond an edge: excess (3, 4, 0) -> distance 5.
  s = surface_distance(g, c, c + Vec3{-4, 6, 0.5});
  EXPECT_NEAR(s.distance, 5.0, kTight);
  expect_vec_near(s.normal, {-0.6, 0.8, 0}, kTight);
  // Inside: nearest face is +x (0.25 away) rather than y (1.5) or z (2.5).
  s = surface_distance(g, c, c + Vec3{0.75, 0.5, -0.5});
  EXPECT_NEAR(s.distance, -0.25, kTight);
  expect_vec_near(s.normal, {1, 0, 0}, kTight);
  // Inside, nearest face -z.
  s = surface_distance(g, c, c + Vec3{0, 0, -2.9});
  EXPECT_NEAR(s.distance, -0.1, kTight);
  expect_vec_near(s.normal, {0, 0, -1}, kTight);
}

TEST(SurfaceDistance, YawedBox) {
  // A wall 2 long (x) and 0.2 thick (y), rotated 90 degrees: it now runs along world y.
  const ObstacleGeometry g = box({1.0, 0.1, 1.0}, std::numbers::pi / 2);
  SurfacePoint s = surface_distance(g, {}, {0.6, 0.5, 0});
  EXPECT_NEAR(s.distance, 0.5, 1e-12);
  expect_vec_near(s.normal, {1, 0, 0}, 1e-12);
  s = surface_distance(g, {}, {0.0, 1.5, 0});
  EXPECT_NEAR(s.distance, 0.5, 1e-12);
  expect_vec_near(s.normal, {0, 1, 0}, 1e-12);

  // 45 degrees: the box's +x face normal is (1, 1)/sqrt(2); the local corner (1, 1) sits at
  // world (0, sqrt 2).
  const ObstacleGeometry d = box({1, 1, 1}, std::numbers::pi / 4);
  s = surface_distance(d, {}, {2, 2, 0});
  EXPECT_NEAR(s.distance, 2 * std::sqrt(2.0) - 1.0, 1e-12);
  expect_vec_near(s.normal, Vec3{1, 1, 0} / std::sqrt(2.0), 1e-12);
  s = surface_distance(d, {}, {0, 3, 0});
  EXPECT_NEAR(s.distance, 3.0 - std::sqrt(2.0), 1e-12);
  expect_vec_near(s.normal, {0, 1, 0}, 1e-12);
}

TEST(SurfaceDistance, DegeneratePointsGiveUnitNormals) {
  const Vec3 c{1, -2, 0.5};
  SurfacePoint s = surface_distance(sphere(1.0), c, c);
  EXPECT_DOUBLE_EQ(s.distance, -1.0);
  expect_unit(s.normal);
  // Tiny offsets must not underflow into 0/0.
  s = surface_distance(sphere(1.0), {}, {1e-200, 0, 0});
  expect_vec_near(s.normal, {1, 0, 0}, kTight);
  s = surface_distance(sphere(1.0), {}, {0, 0, -4.9e-324});
  expect_vec_near(s.normal, {0, 0, -1}, kTight);

  s = surface_distance(cylinder(0.5, 0.0), c, c + Vec3{0, 0, 7});
  EXPECT_DOUBLE_EQ(s.distance, -0.5);
  expect_unit(s.normal);
  s = surface_distance(cylinder(0.5, 4.0), c, c);
  EXPECT_DOUBLE_EQ(s.distance, -0.5);
  expect_unit(s.normal);
  // On the axis above the cap: unique normal +z even though the radial direction is undefined.
  s = surface_distance(cylinder(0.5, 4.0), c, c + Vec3{0, 0, 3});
  EXPECT_DOUBLE_EQ(s.distance, 1.0);
  expect_vec_near(s.normal, {0, 0, 1}, kTight);
  // Inside on the medial cone (equal distance to mantle and cap).
  s = surface_distance(cylinder(1.0, 2.0), {}, {0.5, 0, 0.5});
  EXPECT_NEAR(s.distance, -0.5, kTight);
  expect_unit(s.normal);

  // Box center (all faces of a cube equidistant) and a medial plane.
  s = surface_distance(box({1, 1, 1}, 0.3), c, c);
  EXPECT_NEAR(s.distance, -1.0, kTight);
  expect_unit(s.normal);
  s = surface_distance(box({1, 2, 3}, 0.0), {}, {0, 1.5, 0});
  EXPECT_NEAR(s.distance, -0.5, kTight);
  expect_vec_near(s.normal, {0, 1, 0}, kTight);
  // Same input twice, same answer (deterministic tie-breaking).
  const SurfacePoint a = surface_distance(box({1, 1, 1}, 0.0), {}, {0.5, 0.5, 0.0});
  const SurfacePoint b = surface_distance(box({1, 1, 1}, 0.0), {}, {0.5, 0.5, 0.0});
  EXPECT_EQ(a.normal, b.normal);
  expect_unit(a.normal);
}

// Distance to the set where the shape's distance function switches formula (medial surfaces,
// region boundaries, axis): central differences straddling it would not measure the gradient.
double distance_to_kinks(const ObstacleGeometry& g, const Vec3& q) {
  switch (g.shape) {
    case ObstacleShape::kSphere:
      return norm(q);
    case ObstacleShape::kCylinder: {
      const double rho = std::hypot(q.x, q.y);
      const double dr = rho - g.radius;
      if (g.half_height <= 0.0) return rho;
      const double dz = std::abs(q.z) - g.half_height;
      return std::min({rho, std::abs(dr), std::abs(dz), std::abs(q.z),
                       (dr < 0 && dz < 0) ? std::abs(dr - dz) : 1.0});
    }
    case ObstacleShape::kBox: {
      const Vec3 l{g.cos_yaw * q.x + g.sin_yaw * q.y, -g.sin_yaw * q.x + g.cos_yaw * q.y, q.z};
      const double a[3] = {std::abs(l.x) - g.half_extents.x, std::abs(l.y) - g.half_extents.y,
                           std::abs(l.z) - g.half_extents.z};
      double m = std::min({std::abs(a[0]), std::abs(a[1]), std::abs(a[2]), std::abs(l.x),
                           std::abs(l.y), std::abs(l.z)});
      if (a[0] < 0 && a[1] < 0 && a[2] < 0) {
        m = std::min({m, std::abs(a[0] - a[1]), std::abs(a[1] - a[2]), std::abs(a[0] - a[2])});
      }
      return m;
    }
  }
  return 0.0;
}

TEST(SurfaceDistance, GradientMatchesCentralDifferences) {
  std::mt19937_64 rng(12345);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const ObstacleGeometry shapes[] = {sphere(0.8),
                                     cylinder(0.7, 0.0),
                                     cylinder(0.9, 1.6),
                                     box({0.5, 1.0, 0.75}, 0.0),
                                     box({1.2, 0.3, 0.6}, 0.7),
                                     box({0.4, 0.8, 1.1}, -2.3)};
  const Vec3 center{0.3, -0.4, 0.2};
  const double h = 1e-5;
  int checked = 0;
  int inside = 0;
  for (const ObstacleGeometry& g : shapes) {
    for (int trial = 0; trial < 2000; ++trial) {
      const double reach = trial % 2 == 0 ? 2.5 : 1.2;  // half of the samples near the body
      const Vec3 q{reach * u(rng), reach * u(rng), reach * u(rng)};
      if (distance_to_kinks(g, q) < 1e-3) continue;
      const Vec3 p = center + q;
      const SurfacePoint s = surface_distance(g, center, p);
      ASSERT_TRUE(std::isfinite(s.distance));
      expect_unit(s.normal);
      const Vec3 axes[3] = {{h, 0, 0}, {0, h, 0}, {0, 0, h}};
      double numeric[3];
      for (int k = 0; k < 3; ++k) {
        numeric[k] = (surface_distance(g, center, p + axes[k]).distance -
                      surface_distance(g, center, p - axes[k]).distance) /
                     (2 * h);
      }
      ASSERT_NEAR(s.normal.x, numeric[0], 1e-6) << "shape " << static_cast<int>(g.shape);
      ASSERT_NEAR(s.normal.y, numeric[1], 1e-6) << "shape " << static_cast<int>(g.shape);
      ASSERT_NEAR(s.normal.z, numeric[2], 1e-6) << "shape " << static_cast<int>(g.shape);
      ++checked;
      if (s.distance < 0) ++inside;
    }
  }
  // Both sides of every surface must have been exercised in quantity.
  EXPECT_GT(checked, 10000);
  EXPECT_GT(inside, 500);
}

TEST(SurfaceDistance, DistanceIsOneLipschitzAndExactAlongNormal) {
  // Stepping along the outward normal by t changes the distance by t (for small t, away from
  // kinks) - a check independent of the formula used.
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  const ObstacleGeometry shapes[] = {sphere(1.0), cylinder(0.6, 1.0), box({0.7, 0.4, 0.9}, 1.1)};
  for (const ObstacleGeometry& g : shapes) {
    for (int trial = 0; trial < 500; ++trial) {
      const Vec3 p{u(rng), u(rng), u(rng)};
      const Vec3 p2{u(rng), u(rng), u(rng)};
      const double d1 = surface_distance(g, {}, p).distance;
      const double d2 = surface_distance(g, {}, p2).distance;
      ASSERT_LE(std::abs(d1 - d2), norm(p - p2) + 1e-12);
      const SurfacePoint s = surface_distance(g, {}, p);
      if (s.distance > 0) {
        // Outside, the distance grows exactly linearly along the normal (convex obstacle).
        EXPECT_NEAR(surface_distance(g, {}, p + s.normal * 0.5).distance, s.distance + 0.5, 1e-12);
      }
    }
  }
}

}  // namespace
}  // namespace cohort
