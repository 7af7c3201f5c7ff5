// The spatial index against brute force, and the step it serves: grid and all-pairs searches give
// byte-identical runs, thread count changes nothing, the generated field has constant density.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <random>

#include "cohort/io/scenario_loader.hpp"
#include "cohort/simulation.hpp"
#include "cohort/spatial/obstacle_grid.hpp"
#include "cohort/spatial/point_grid.hpp"

namespace cohort {
namespace {

std::vector<Vec3> random_points(std::mt19937_64& rng, int n, double extent, bool clustered) {
  std::uniform_real_distribution<double> u(-extent, extent);
  std::normal_distribution<double> g(0.0, extent * 0.05);
  std::vector<Vec3> p;
  for (int i = 0; i < n; ++i) {
    if (clustered && i % 2 == 0) {
      p.push_back({g(rng), g(rng), g(rng)});
    } else {
      p.push_back({u(rng), u(rng), 0.1 * u(rng)});
    }
  }
  if (n > 3) p[3] = {1e6, -1e6, 0};  // an outlier far away
  return p;
}

TEST(PointGrid, RadiusQueriesEqualBruteForce) {
  std::mt19937_64 rng(1);
  for (int trial = 0; trial < 60; ++trial) {
    const int n = 1 + trial * 17;
    const auto points = random_points(rng, n, 20.0, trial % 2 == 1);
    PointGrid grid;
    grid.build(points, 0.5 + trial % 5);
    for (int k = 0; k < 50; ++k) {
      const Vec3 p = points[static_cast<std::size_t>(k % n)] + Vec3{0.3, -0.2, 0.05};
      const double r = 0.1 + (k % 7) * 0.9;
      std::vector<int> got;
      grid.for_each_within(p, r, [&](int j) { got.push_back(j); });
      std::sort(got.begin(), got.end());
      std::vector<int> want;
      for (int j = 0; j < n; ++j) {
        if (norm_squared(points[static_cast<std::size_t>(j)] - p) <= r * r) want.push_back(j);
      }
      ASSERT_EQ(got, want) << "trial " << trial << " query " << k;
    }
  }
}

// Points exactly r away along an axis, on cell boundaries, are found: the query's box of cells
// is padded, so rounding in (x - x0) / cell cannot drop the column or row that holds them. The
// runs cover every point within r (the brute-force answer) and lie inside the grid's slots.
TEST(PointGrid, QueriesOnCellBoundariesFindPointsExactlyAtTheRadius) {
  std::vector<Vec3> points;
  for (int y = 0; y < 40; ++y) {
    for (int x = 0; x < 40; ++x) points.push_back({0.1 * x - 1.3, 0.1 * y + 7.7, 0.0});
  }
  PointGrid grid;
  grid.build(points, 0.1);
  for (std::size_t q = 0; q < points.size(); q += 7) {
    for (const double r : {0.1, 0.2, 0.3, 0.25}) {
      std::vector<int> got;
      grid.for_each_within(points[q], r, [&](int j) { got.push_back(j); });
      std::sort(got.begin(), got.end());
      std::vector<int> want;
      for (std::size_t j = 0; j < points.size(); ++j) {
        if (norm_squared(points[j] - points[q]) <= r * r) want.push_back(static_cast<int>(j));
      }
      ASSERT_EQ(got, want) << "query " << q << " r " << r;
      std::size_t covered = 0;
      grid.for_each_run(points[q], r, [&](std::uint32_t begin, std::uint32_t end) {
        ASSERT_LE(begin, end);
        ASSERT_LE(end, points.size());
        covered += end - begin;
      });
      EXPECT_GE(covered, want.size());
    }
  }
}

// Above the size where the passes run on several threads, the grid is the one a single thread
// builds: the same cells, and every query the same answer in the same order (the two-thread
// counting sort keeps each cell ascending). (The bounds' reduction once wrote the
// shared variables from every thread, which could leave them infinite and the grid unbuildable.)
TEST(PointGrid, SeveralThreadsBuildTheSameGridAsOne) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> x(-300.0, 500.0), y(-200.0, 100.0);
  std::vector<Vec3> points(150000);
  for (Vec3& p : points) p = Vec3{x(rng), y(rng), 0.0};
  for (int repeat = 0; repeat < 20; ++repeat) {
    PointGrid one, two, three;
    one.build(points, 1.5, 1);
    two.build(points, 1.5, 2);
    three.build(points, 1.5, 3);  // the sort still uses two; the bounds three
    ASSERT_EQ(one.cell_size(), two.cell_size());
    ASSERT_EQ(one.columns(), two.columns());
    ASSERT_EQ(one.rows(), two.rows());
    for (std::size_t q = 0; q < points.size(); q += 997) {
      std::vector<int> a, b;
      one.for_each_within(points[q], 3.0, [&](int j) { a.push_back(j); });
      two.for_each_within(points[q], 3.0, [&](int j) { b.push_back(j); });
      ASSERT_EQ(a, b) << "query " << q;
      b.clear();
      three.for_each_within(points[q], 3.0, [&](int j) { b.push_back(j); });
      ASSERT_EQ(a, b) << "query " << q;
    }
  }
}

TEST(PointGrid, RingsCoverEveryPointOnce) {
  std::mt19937_64 rng(2);
  const auto points = random_points(rng, 500, 30.0, false);
  PointGrid grid;
  grid.build(points, 2.0);
  std::vector<int> seen(points.size(), 0);
  for (int ring = 0; grid.for_each_in_ring({0, 0, 0}, ring, [&](int j) { ++seen[j]; }); ++ring) {
  }
  for (int c : seen) EXPECT_EQ(c, 1);
}

TEST(ObstacleGrid, CandidatesIncludeEveryObstacleWithinRange) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-30, 30), size(0.1, 3.0), yaw(0, 3);
  std::vector<ObstacleGeometry> geometry;
  std::vector<Vec3> centers;
  for (int q = 0; q < 300; ++q) {
    ObstacleSpec o;
    o.shape = static_cast<ObstacleShape>(q % 3);
    o.radius = size(rng);
    o.half_extents = {size(rng), q % 50 == 0 ? 40.0 : size(rng), size(rng)};  // some long walls
    o.yaw = yaw(rng);
    o.center = {u(rng), u(rng), 0};
    geometry.push_back(make_geometry(o));
    centers.push_back(o.center);
  }
  for (const double reach : {0.5, 2.0, 4.5}) {
    ObstacleGrid grid;
    grid.build(geometry, centers, 2.0, reach);
    for (int k = 0; k < 2000; ++k) {
      const Vec3 p{u(rng) * 1.2, u(rng) * 1.2, 0};
      const double r = reach * (k % 5) / 4.0;
      std::vector<int> got;
      grid.for_each_candidate(p, [&](int q) { got.push_back(q); });
      std::vector<int> unique = got;
      std::sort(unique.begin(), unique.end());
      EXPECT_EQ(std::unique(unique.begin(), unique.end()), unique.end());  // no obstacle twice
      if (grid.sorted()) {
        EXPECT_EQ(got, unique);
      }
      for (int q = 0; q < 300; ++q) {
        if (surface_distance(geometry[q], centers[q], p).distance <= r) {
          EXPECT_NE(std::find(got.begin(), got.end(), q), got.end()) << q;
        }
      }
    }
  }
}

bool same_bytes(const std::vector<Vec3>& a, const std::vector<Vec3>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(Vec3)) == 0;
}

void expect_same_run(const Model& m, SimulationOptions a, SimulationOptions b, int steps) {
  Simulation x(m, a);
  Simulation y(m, b);
  for (int k = 0; k < steps; ++k) {
    x.step();
    y.step();
    ASSERT_TRUE(same_bytes(x.state().position, y.state().position)) << "step " << k;
    ASSERT_TRUE(same_bytes(x.state().velocity, y.state().velocity)) << "step " << k;
    ASSERT_EQ(std::memcmp(&x.metrics().formation_error, &y.metrics().formation_error, 8), 0);
    ASSERT_EQ(x.metrics().min_agent_margin, y.metrics().min_agent_margin);
    ASSERT_EQ(x.metrics().min_obstacle_margin, y.metrics().min_obstacle_margin);
    ASSERT_EQ(x.metrics().containment_error, y.metrics().containment_error);
  }
  EXPECT_EQ(x.record().safety.agent_violations, y.record().safety.agent_violations);
  EXPECT_EQ(x.record().safety.collisions, y.record().safety.collisions);
}

TEST(Simulation, GridAndAllPairsSearchGiveTheSameBits) {
  const Model m = compile(load_scenario("scale_swarms"));
  expect_same_run(m, {1, NeighbourSearch::kGrid}, {1, NeighbourSearch::kBrute}, 200);
  // Range-based links and moving obstacles too.
  const Model r = compile(load_scenario_text(R"(name: range
duration: 10
agents:
  - {id: A, role: leader, control: goal, start: [0, 0], goal: [8, 1], comm_range: 3}
  - {id: B, role: leader, control: goal, start: [8, 0.5], goal: [0, 0], comm_range: 3}
  - {id: F, role: follower, start: [4, 4], comm_range: 4}
obstacles:
  - {shape: cylinder, center: [4, 0.2], radius: 0.5, motion: {type: velocity, velocity: [0, 0.1]}}
graph: {allow: [leader_reachable, hull]}
)",
                                             "t.yaml"));
  expect_same_run(r, {1, NeighbourSearch::kGrid}, {1, NeighbourSearch::kBrute}, 1000);
}

TEST(Simulation, RescueMissionAllPairsAndGridGiveTheSameBits) {
  // The 17-agent mission takes the small scene's paths (kAuto: the bodies as three streams in
  // sense_agents, each message built once a step, the sampled phase profile); the grid search
  // works every neighbourhood out on its own. Through the search, the rescue and the filter.
  const Model m = compile(load_scenario("rescue_mission"));
  ASSERT_EQ(m.agent_count, 17);
  expect_same_run(m, {1, NeighbourSearch::kGrid}, {1, NeighbourSearch::kAuto}, 3000);
}

TEST(Simulation, ThreadCountChangesNothing) {
  // Enough agents for the step to run in parallel.
  const Override more{"generate.swarms", "500"};
  const Model m = compile(load_scenario("scale_swarms", std::span(&more, 1)));
  ASSERT_GE(m.agent_count, 5000);
  expect_same_run(m, {1, NeighbourSearch::kGrid}, {2, NeighbourSearch::kGrid}, 30);
  expect_same_run(m, {1, NeighbourSearch::kGrid}, {3, NeighbourSearch::kGrid}, 5);
}

TEST(Simulation, SparseScenesStillGetExactMargins) {
  // Nothing within one cell of anything: the wider search must find the true minima.
  const Model m = compile(load_scenario_text(R"(name: sparse
duration: 1
agents:
  - {id: A, role: leader, control: none, start: [0, 0], sensor_range: 1}
  - {id: B, role: leader, control: none, start: [40, 30], sensor_range: 1}
  - {id: C, role: leader, control: none, start: [-100, 7], sensor_range: 1}
obstacles:
  - {shape: sphere, center: [0, -25], radius: 1}
)",
                                             "t.yaml"));
  Simulation grid(m, {1, NeighbourSearch::kGrid});
  Simulation brute(m, {1, NeighbourSearch::kBrute});
  ASSERT_TRUE(grid.metrics().min_agent_margin && grid.metrics().min_obstacle_margin);
  EXPECT_DOUBLE_EQ(*grid.metrics().min_agent_margin, *brute.metrics().min_agent_margin);
  EXPECT_DOUBLE_EQ(*grid.metrics().min_agent_margin, 50.0 - 0.4 - 0.2);
  EXPECT_DOUBLE_EQ(*grid.metrics().min_obstacle_margin, *brute.metrics().min_obstacle_margin);
  EXPECT_DOUBLE_EQ(*grid.metrics().min_obstacle_margin, 24.0 - 0.2 - 0.1);
}

// Mean distance from each body to its nearest other body, and from each to the nearest obstacle
// centre: both measure density locally, independent of how the field was laid out.
std::pair<double, double> mean_nearest(const Model& m) {
  PointGrid bodies, obstacles;
  std::vector<Vec3> body_pos;
  for (int i : m.physical) body_pos.push_back(m.start(i));
  bodies.build(body_pos, 2.0);
  obstacles.build(m.obstacle_start, 2.0);
  double agent_sum = 0, obstacle_sum = 0;
  for (std::size_t i = 0; i < body_pos.size(); ++i) {
    double best = 1e300;
    for (int ring = 0; ring < 4; ++ring) {
      bodies.for_each_in_ring(body_pos[i], ring, [&](int j) {
        if (static_cast<std::size_t>(j) != i)
          best = std::min(best, norm(body_pos[j] - body_pos[i]));
      });
    }
    agent_sum += best;
    double nearest_obstacle = 1e300;
    for (int ring = 0; ring < 12; ++ring) {
      obstacles.for_each_in_ring(body_pos[i], ring, [&](int q) {
        nearest_obstacle = std::min(nearest_obstacle, norm(m.obstacle_start[q] - body_pos[i]));
      });
    }
    obstacle_sum += nearest_obstacle;
  }
  return {agent_sum / body_pos.size(), obstacle_sum / body_pos.size()};
}

TEST(Generate, DensityIsConstantInTheNumberOfSwarms) {
  std::pair<double, double> first{0, 0};
  for (int swarms : {16, 64, 256, 1024}) {
    const Override o{"generate.swarms", std::to_string(swarms)};
    const Model m = compile(load_scenario("scale_swarms", std::span(&o, 1)));
    EXPECT_EQ(m.agent_count, swarms * 10);
    EXPECT_EQ(m.obstacle_geometry.size(), static_cast<std::size_t>(swarms));
    // Bodies per square metre of the lattice cells they occupy (one swarm per cell).
    double x_lo = 1e300, x_hi = -1e300, y_lo = 1e300, y_hi = -1e300;
    for (int i : m.physical) {
      const Vec3& p = m.start(i);
      x_lo = std::min(x_lo, p.x);
      x_hi = std::max(x_hi, p.x);
      y_lo = std::min(y_lo, p.y);
      y_hi = std::max(y_hi, p.y);
    }
    const double spacing = m.spec.generate.spacing;
    // The bodies of an edge swarm reach formation_radius past its centre: take the lattice cells.
    const double edge = spacing - 2.0 * m.spec.generate.formation_radius;
    const double area = (x_hi - x_lo + edge) * (y_hi - y_lo + edge);
    const double density = m.physical.size() / area;
    const auto nearest = mean_nearest(m);
    if (first.first == 0) first = nearest;
    EXPECT_NEAR(density, 9.0 / (spacing * spacing), 0.08 * 9.0 / (spacing * spacing)) << swarms;
    EXPECT_NEAR(nearest.first, first.first, 0.05 * first.first) << swarms;
    EXPECT_NEAR(nearest.second, first.second, 0.1 * first.second) << swarms;
  }
}

}  // namespace
}  // namespace cohort
