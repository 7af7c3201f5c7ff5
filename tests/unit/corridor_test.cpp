#include "cohort/resilience/corridor.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <vector>

namespace cohort {
namespace {

constexpr double kTol = 1e-6;

ObstacleGeometry box(const Vec3& half, double yaw = 0.0) {
  ObstacleSpec s;
  s.shape = ObstacleShape::kBox;
  s.half_extents = half;
  s.yaw = yaw;
  return make_geometry(s);
}

ObstacleGeometry cylinder(double r, double height = 0.0) {
  ObstacleSpec s;
  s.shape = ObstacleShape::kCylinder;
  s.radius = r;
  s.height = height;
  return make_geometry(s);
}

ObstacleGeometry sphere(double r) {
  ObstacleSpec s;
  s.shape = ObstacleShape::kSphere;
  s.radius = r;
  return make_geometry(s);
}

// A corridor along +x, 3 m wide: the left wall's face at y = +1, the right wall's at y = -2.
const ObstacleGeometry kWall = box({50.0, 0.5, 5.0});
const std::vector<ObstacleView> kCorridor{{&kWall, {0.0, 1.5, 0.0}}, {&kWall, {0.0, -2.5, 0.0}}};

TEST(Corridor, ParallelWalls) {
  const CorridorReading r = measure_corridor({0, 0, 0}, {1, 0, 0}, 10.0, 8.0, 5, kCorridor);
  EXPECT_NEAR(r.left, 1.0, kTol);
  EXPECT_NEAR(r.right, 2.0, kTol);
  EXPECT_TRUE(r.constrained);
}

TEST(Corridor, HeadingReversedSwapsSides) {
  const CorridorReading r = measure_corridor({0, 0, 0}, {-1, 0, 0}, 10.0, 8.0, 5, kCorridor);
  EXPECT_NEAR(r.left, 2.0, kTol);
  EXPECT_NEAR(r.right, 1.0, kTol);
}

TEST(Corridor, RotatedCorridor) {
  // The same corridor yawed by 0.7 rad about an offset origin; the heading along its axis is not
  // unit length and has a z part, which the sensor ignores.
  const double yaw = 0.7;
  const double c = std::cos(yaw);
  const double s = std::sin(yaw);
  const Vec3 origin{3.0, -2.0, 1.0};
  auto world = [&](double x, double y) { return origin + Vec3{c * x - s * y, s * x + c * y, 0}; };
  const ObstacleGeometry wall = box({50.0, 0.5, 5.0}, yaw);
  const std::vector<ObstacleView> obstacles{{&wall, world(0.0, 1.5)}, {&wall, world(0.0, -2.5)}};
  const CorridorReading r =
      measure_corridor(world(-2.0, 0.0), Vec3{3 * c, 3 * s, 1.2}, 10.0, 8.0, 6, obstacles);
  EXPECT_NEAR(r.left, 1.0, kTol);
  EXPECT_NEAR(r.right, 2.0, kTol);
  EXPECT_TRUE(r.constrained);
}

TEST(Corridor, NarrowingAheadSeenOnlyWithinReach) {
  // A block from x = 4 on narrows the left side to 0.4 m.
  const ObstacleGeometry block = box({5.0, 0.5, 5.0});
  std::vector<ObstacleView> obstacles = kCorridor;
  obstacles.push_back({&block, {9.0, 0.9, 0.0}});

  const CorridorReading short_look = measure_corridor({0, 0, 0}, {1, 0, 0}, 3.0, 8.0, 4, obstacles);
  EXPECT_NEAR(short_look.left, 1.0, kTol);
  EXPECT_NEAR(short_look.right, 2.0, kTol);

  const CorridorReading long_look = measure_corridor({0, 0, 0}, {1, 0, 0}, 6.0, 8.0, 7, obstacles);
  EXPECT_NEAR(long_look.left, 0.4, kTol);
  EXPECT_NEAR(long_look.right, 2.0, kTol);

  // One station sees only where the leader is.
  const CorridorReading here = measure_corridor({0, 0, 0}, {1, 0, 0}, 6.0, 8.0, 1, obstacles);
  EXPECT_NEAR(here.left, 1.0, kTol);
}

TEST(Corridor, GapBetweenCylinders) {
  // Cylinders at x = 3: surfaces at y = +1.0 and y = -1.5; the station at x = 3 is nearest.
  const ObstacleGeometry post = cylinder(0.5);
  const std::vector<ObstacleView> obstacles{{&post, {3.0, 1.5, 0.0}}, {&post, {3.0, -2.0, 0.0}}};
  const CorridorReading r = measure_corridor({0, 0, 0}, {1, 0, 0}, 6.0, 5.0, 7, obstacles);
  EXPECT_NEAR(r.left, 1.0, kTol);
  EXPECT_NEAR(r.right, 1.5, kTol);
  EXPECT_TRUE(r.constrained);

  // Stations that pass beside the posts without reaching x = 3 see open space.
  const CorridorReading before = measure_corridor({0, 0, 0}, {1, 0, 0}, 2.0, 5.0, 3, obstacles);
  EXPECT_EQ(before.left, 5.0);
  EXPECT_EQ(before.right, 5.0);
  EXPECT_FALSE(before.constrained);
}

TEST(Corridor, RaysPassAboveShortCylinders) {
  const ObstacleGeometry stub = cylinder(0.5, 1.0);  // z in [-0.5, 0.5]
  const std::vector<ObstacleView> obstacles{{&stub, {0.0, 1.5, 0.0}}};
  EXPECT_NEAR(measure_corridor({0, 0, 0}, {1, 0, 0}, 0.0, 5.0, 1, obstacles).left, 1.0, kTol);
  const CorridorReading above = measure_corridor({0, 0, 2}, {1, 0, 0}, 0.0, 5.0, 1, obstacles);
  EXPECT_EQ(above.left, 5.0);
  EXPECT_FALSE(above.constrained);
}

TEST(Corridor, ObliqueSphereIsUnderEstimatedWithinTolerance) {
  // The left ray from (0.5, 0) meets the unit sphere at (0, 3) at y = 3 - sqrt(0.75), not head-on.
  const ObstacleGeometry ball = sphere(1.0);
  const std::vector<ObstacleView> obstacles{{&ball, {0.0, 3.0, 0.0}}};
  const double exact = 3.0 - std::sqrt(0.75);
  const CorridorReading r = measure_corridor({0.5, 0, 0}, {1, 0, 0}, 0.0, 6.0, 1, obstacles);
  EXPECT_NEAR(r.left, exact, 1e-5);
  EXPECT_LE(r.left, exact + 1e-12);
  EXPECT_EQ(r.right, 6.0);
}

TEST(Corridor, OpenSpace) {
  const CorridorReading none = measure_corridor({1, 2, 0}, {0, 1, 0}, 5.0, 4.0, 3, {});
  EXPECT_EQ(none.left, 4.0);
  EXPECT_EQ(none.right, 4.0);
  EXPECT_FALSE(none.constrained);

  // Walls farther than `range` are not seen.
  const CorridorReading far = measure_corridor({0, 0, 0}, {1, 0, 0}, 5.0, 0.9, 3, kCorridor);
  EXPECT_EQ(far.left, 0.9);
  EXPECT_EQ(far.right, 0.9);
  EXPECT_FALSE(far.constrained);
}

TEST(Corridor, StartInsideObstacleReadsZero) {
  // Inside the left wall (y in [1, 2]): both rays start inside, so neither side has free space.
  const CorridorReading in_wall = measure_corridor({0, 1.2, 0}, {1, 0, 0}, 0.0, 8.0, 1, kCorridor);
  EXPECT_EQ(in_wall.left, 0.0);
  EXPECT_EQ(in_wall.right, 0.0);
  EXPECT_TRUE(in_wall.constrained);

  // A later station inside a post drives that reading to zero too.
  const ObstacleGeometry post = cylinder(0.5);
  const std::vector<ObstacleView> obstacles{{&post, {4.0, 0.0, 0.0}}};
  const CorridorReading through = measure_corridor({0, 0, 0}, {1, 0, 0}, 4.0, 8.0, 5, obstacles);
  EXPECT_EQ(through.left, 0.0);
  EXPECT_EQ(through.right, 0.0);
  EXPECT_TRUE(through.constrained);
}

TEST(Corridor, GrazingRayStopsSafelyWithinRange) {
  // The left ray passes 2e-6 m from a sphere's surface: sphere tracing crawls there and runs out
  // of steps before the tangent point; it must report a finite, conservative distance.
  const ObstacleGeometry ball = sphere(1.0);
  const std::vector<ObstacleView> obstacles{{&ball, {1.0 + 2e-6, 3.0, 0.0}}};
  const CorridorReading r = measure_corridor({0, 0, 0}, {1, 0, 0}, 0.0, 10.0, 1, obstacles);
  EXPECT_TRUE(std::isfinite(r.left));
  EXPECT_GE(r.left, 0.0);
  EXPECT_LE(r.left, 3.0 + 1e-3);
  EXPECT_TRUE(r.constrained);
}

double nearest(const Vec3& p, const std::vector<ObstacleView>& obstacles) {
  double d = std::numeric_limits<double>::infinity();
  for (const ObstacleView& o : obstacles) {
    d = std::min(d, surface_distance(*o.geometry, o.center, p).distance);
  }
  return d;
}

TEST(Corridor, RandomFieldsStayWithinRangeAndFree) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> coord(-6.0, 6.0);
  std::uniform_real_distribution<double> size(0.2, 1.5);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::uniform_real_distribution<double> reach(0.0, 8.0);
  std::uniform_int_distribution<int> count(0, 8);
  std::uniform_int_distribution<int> kind(0, 2);
  std::uniform_int_distribution<int> station_count(1, 6);
  for (int k = 0; k < 400; ++k) {
    std::vector<ObstacleGeometry> shapes;
    const int n = count(rng);
    for (int i = 0; i < n; ++i) {
      switch (kind(rng)) {
        case 0:
          shapes.push_back(sphere(size(rng)));
          break;
        case 1:
          shapes.push_back(cylinder(size(rng), 2.0 * size(rng)));
          break;
        default:
          shapes.push_back(box({size(rng), size(rng), size(rng)}, 3.0 * unit(rng)));
      }
    }
    std::vector<ObstacleView> obstacles;
    obstacles.reserve(shapes.size());
    for (const ObstacleGeometry& g : shapes) {
      obstacles.push_back({&g, {coord(rng), coord(rng), 0.5 * unit(rng)}});
    }
    const Vec3 from{coord(rng), coord(rng), 0.0};
    Vec3 heading{unit(rng), unit(rng), unit(rng)};
    if (std::hypot(heading.x, heading.y) < 1e-3) heading = {1, 0, 0};
    const double range = reach(rng);
    const int stations = station_count(rng);
    const CorridorReading r =
        measure_corridor(from, heading, reach(rng), range, stations, obstacles);
    ASSERT_TRUE(std::isfinite(r.left) && std::isfinite(r.right)) << "instance " << k;
    EXPECT_GE(r.left, 0.0);
    EXPECT_GE(r.right, 0.0);
    EXPECT_LE(r.left, range);
    EXPECT_LE(r.right, range);
    if (r.left < range || r.right < range) {
      EXPECT_TRUE(r.constrained) << "instance " << k;
    }

    // The space claimed free at `from` really is: sample the left ray short of the reading.
    const double planar = std::hypot(heading.x, heading.y);
    const Vec3 left{-heading.y / planar, heading.x / planar, 0.0};
    const double free_here = measure_corridor(from, heading, 0.0, range, 1, obstacles).left;
    if (free_here == 0.0) {
      EXPECT_LE(nearest(from, obstacles), 1e-6) << "instance " << k;  // started (nearly) inside
      continue;
    }
    for (int s = 0; s < 50; ++s) {
      const Vec3 p = from + left * (free_here * s / 50.0);
      EXPECT_GT(nearest(p, obstacles), 0.0) << "instance " << k << " sample " << s;
    }
  }
}

TEST(Corridor, InvalidInputThrows) {
  EXPECT_THROW(measure_corridor({0, 0, 0}, {1, 0, 0}, 1.0, 5.0, 0, kCorridor),
               std::invalid_argument);
  EXPECT_THROW(measure_corridor({0, 0, 0}, {0, 0, 1}, 1.0, 5.0, 2, kCorridor),
               std::invalid_argument);
  EXPECT_THROW(measure_corridor({0, 0, 0}, {1, 0, 0}, -1.0, 5.0, 2, kCorridor),
               std::invalid_argument);
  EXPECT_THROW(measure_corridor({0, 0, 0}, {1, 0, 0}, 1.0, std::nan(""), 2, kCorridor),
               std::invalid_argument);
  const std::vector<ObstacleView> null_view{{nullptr, {}}};
  EXPECT_THROW(measure_corridor({0, 0, 0}, {1, 0, 0}, 1.0, 5.0, 2, null_view),
               std::invalid_argument);
}

}  // namespace
}  // namespace cohort
