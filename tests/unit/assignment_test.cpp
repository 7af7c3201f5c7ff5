#include "cohort/resilience/assignment.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <stdexcept>
#include <vector>

#include "cohort/vec3.hpp"

namespace cohort {
namespace {

double total(const std::vector<double>& cost, int cols, const std::vector<int>& assigned) {
  double sum = 0.0;
  for (std::size_t i = 0; i < assigned.size(); ++i) {
    sum += cost[i * static_cast<std::size_t>(cols) + static_cast<std::size_t>(assigned[i])];
  }
  return sum;
}

// Every row has a column in range and no column is used twice.
void expect_injective(const std::vector<int>& assigned, int rows, int cols) {
  ASSERT_EQ(assigned.size(), static_cast<std::size_t>(rows));
  std::vector<char> taken(static_cast<std::size_t>(cols), 0);
  for (const int j : assigned) {
    ASSERT_GE(j, 0);
    ASSERT_LT(j, cols);
    EXPECT_FALSE(taken[static_cast<std::size_t>(j)]) << "column " << j << " assigned twice";
    taken[static_cast<std::size_t>(j)] = 1;
  }
}

// Least total over all injective maps rows -> cols, by depth-first enumeration.
double brute_force(const std::vector<double>& cost, int rows, int cols) {
  double best = std::numeric_limits<double>::infinity();
  std::vector<char> taken(static_cast<std::size_t>(cols), 0);
  auto rec = [&](auto&& self, int i, double sum) -> void {
    if (i == rows) {
      best = std::min(best, sum);
      return;
    }
    for (int j = 0; j < cols; ++j) {
      if (taken[static_cast<std::size_t>(j)]) continue;
      taken[static_cast<std::size_t>(j)] = 1;
      self(self, i + 1,
           sum + cost[(static_cast<std::size_t>(i) * static_cast<std::size_t>(cols)) +
                      static_cast<std::size_t>(j)]);
      taken[static_cast<std::size_t>(j)] = 0;
    }
  };
  rec(rec, 0, 0.0);
  return best;
}

TEST(Assignment, HandComputedSquare) {
  // Optimum 1 + 2 + 2 = 5 (row 0 -> 1, row 1 -> 0, row 2 -> 2); the next best totals are 6.
  const std::vector<double> cost{4, 1, 3,  //
                                 2, 0, 5,  //
                                 3, 2, 2};
  EXPECT_EQ(min_cost_assignment(cost, 3, 3), (std::vector<int>{1, 0, 2}));
}

TEST(Assignment, HandComputedRectangular) {
  // Two agents, four slots: 1 + 3 = 4; the greedy pick of row 1 (2 at column 2) would cost 7.
  const std::vector<double> cost{5,  9, 1, 7,  //
                                 10, 3, 2, 8};
  EXPECT_EQ(min_cost_assignment(cost, 2, 4), (std::vector<int>{2, 1}));
}

TEST(Assignment, NegativeCostsAndSingleEntry) {
  EXPECT_EQ(min_cost_assignment(std::vector<double>{-3.5}, 1, 1), (std::vector<int>{0}));
  const std::vector<double> cost{-1, -5, -2};
  EXPECT_EQ(min_cost_assignment(cost, 1, 3), (std::vector<int>{1}));
}

TEST(Assignment, EmptyProblem) {
  EXPECT_TRUE(min_cost_assignment({}, 0, 0).empty());
  EXPECT_TRUE(min_cost_assignment({}, 0, 4).empty());
}

TEST(Assignment, TiesResolveToLowestColumns) {
  // All costs equal: every assignment is optimal; the lowest columns win, in row order.
  const std::vector<double> flat(12, 2.5);
  EXPECT_EQ(min_cost_assignment(flat, 3, 4), (std::vector<int>{0, 1, 2}));
  const std::vector<double> zeros(9, 0.0);
  EXPECT_EQ(min_cost_assignment(zeros, 3, 3), (std::vector<int>{0, 1, 2}));
}

TEST(Assignment, DeterministicOnRepeat) {
  std::mt19937_64 rng(7);
  std::uniform_int_distribution<int> digit(0, 2);
  std::vector<double> cost(42);  // 6 x 7
  for (double& c : cost) c = digit(rng);
  const std::vector<int> first = min_cost_assignment(cost, 6, 7);
  for (int k = 0; k < 10; ++k) EXPECT_EQ(min_cost_assignment(cost, 6, 7), first);
}

TEST(Assignment, MatchesBruteForceOnRandomRealCosts) {
  std::mt19937_64 rng(20240611);
  std::uniform_real_distribution<double> value(-10.0, 10.0);
  int instances = 0;
  for (int rows = 1; rows <= 6; ++rows) {
    for (int cols = rows; cols <= 7; ++cols) {
      for (int k = 0; k < 100; ++k, ++instances) {
        std::vector<double> cost(static_cast<std::size_t>(rows * cols));
        for (double& c : cost) c = value(rng);
        const std::vector<int> got = min_cost_assignment(cost, rows, cols);
        expect_injective(got, rows, cols);
        ASSERT_NEAR(total(cost, cols, got), brute_force(cost, rows, cols), 1e-9)
            << rows << "x" << cols << " instance " << k;
      }
    }
  }
  EXPECT_GE(instances, 2000);
}

TEST(Assignment, MatchesBruteForceExactlyOnIntegerCostsWithTies) {
  // Costs in {0..3}: many optimal assignments tie; integer sums are exact in double.
  std::mt19937_64 rng(99);
  std::uniform_int_distribution<int> value(0, 3);
  int instances = 0;
  for (int rows = 1; rows <= 6; ++rows) {
    for (int cols = rows; cols <= 7; ++cols) {
      for (int k = 0; k < 100; ++k, ++instances) {
        std::vector<double> cost(static_cast<std::size_t>(rows * cols));
        for (double& c : cost) c = value(rng);
        const std::vector<int> got = min_cost_assignment(cost, rows, cols);
        expect_injective(got, rows, cols);
        ASSERT_EQ(total(cost, cols, got), brute_force(cost, rows, cols))
            << rows << "x" << cols << " instance " << k;
      }
    }
  }
  EXPECT_GE(instances, 2000);
}

TEST(Assignment, HugeMagnitudesDoNotOverflow) {
  // Finite but near DBL_MAX: reduced costs would overflow without the internal rescaling.
  const double big = 1e308;
  const std::vector<double> cost{big,  -big, 0.0,  //
                                 -big, big,  0.0,  //
                                 0.0,  0.0,  -big};
  const std::vector<int> got = min_cost_assignment(cost, 3, 3);
  EXPECT_EQ(got, (std::vector<int>{1, 0, 2}));
}

// --- The report's reconfiguration example (Algorithm 1, Fig 19) -------------------------------

Vec3 on_circle(double radius, double degrees) {
  const double a = degrees * std::numbers::pi / 180.0;
  return {radius * std::cos(a), radius * std::sin(a), 0.0};
}

double orient(const Vec3& a, const Vec3& b, const Vec3& c) {
  return (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
}

// Proper crossing of segments pq and rs (general position: no touching or collinear overlap).
bool segments_cross(const Vec3& p, const Vec3& q, const Vec3& r, const Vec3& s) {
  const double d1 = orient(p, q, r);
  const double d2 = orient(p, q, s);
  const double d3 = orient(r, s, p);
  const double d4 = orient(r, s, q);
  return ((d1 > 0) != (d2 > 0)) && ((d3 > 0) != (d4 > 0)) && d1 != 0 && d2 != 0 && d3 != 0 &&
         d4 != 0;
}

bool any_crossing(const std::vector<Vec3>& from, const std::vector<Vec3>& to,
                  const std::vector<int>& assigned) {
  for (std::size_t a = 0; a < from.size(); ++a) {
    for (std::size_t b = a + 1; b < from.size(); ++b) {
      if (segments_cross(from[a], to[static_cast<std::size_t>(assigned[a])], from[b],
                         to[static_cast<std::size_t>(assigned[b])])) {
        return true;
      }
    }
  }
  return false;
}

std::vector<double> distance_costs(const std::vector<Vec3>& from, const std::vector<Vec3>& to) {
  std::vector<double> cost;
  for (const Vec3& f : from) {
    for (const Vec3& t : to) cost.push_back(norm(t - f));
  }
  return cost;
}

TEST(Assignment, ReportExampleTwoOfFiveFollowersFail) {
  // Five followers on a pentagon of radius 2 around the leader (the hexagon of Fig 19); followers
  // 1 and 3 fail and the three left take the triangle h_sub3.
  std::vector<Vec3> pentagon;
  pentagon.reserve(5);
  for (int k = 0; k < 5; ++k) pentagon.push_back(on_circle(2.0, 72.0 * k));
  const std::vector<Vec3> survivors{pentagon[0], pentagon[2], pentagon[4]};  // 0, 144, 288 deg
  const std::vector<Vec3> h_sub3{on_circle(1.5, 270.0), on_circle(1.5, 30.0),
                                 on_circle(1.5, 150.0)};

  // The report's index order (survivor k -> slot k) crosses paths here.
  const std::vector<int> by_index{0, 1, 2};
  ASSERT_TRUE(any_crossing(survivors, h_sub3, by_index));

  const std::vector<double> cost = distance_costs(survivors, h_sub3);
  const std::vector<int> got = min_cost_assignment(cost, 3, 3);
  // Each survivor takes the slot nearest round the circle: 0 -> 30, 144 -> 150, 288 -> 270 deg.
  EXPECT_EQ(got, (std::vector<int>{1, 2, 0}));
  EXPECT_FALSE(any_crossing(survivors, h_sub3, got));
  EXPECT_LT(total(cost, 3, got), total(cost, 3, by_index));
}

TEST(Assignment, DistanceOptimalPathsNeverCross) {
  // Two crossing straight paths can always be uncrossed for less total length (triangle
  // inequality), so a minimum-distance assignment of points in general position has none.
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> coord(-5.0, 5.0);
  std::uniform_int_distribution<int> size(2, 7);
  for (int k = 0; k < 500; ++k) {
    const int rows = size(rng);
    std::uniform_int_distribution<int> extra(0, 7 - rows);
    const int cols = rows + extra(rng);
    std::vector<Vec3> from(static_cast<std::size_t>(rows));
    std::vector<Vec3> to(static_cast<std::size_t>(cols));
    for (Vec3& p : from) p = {coord(rng), coord(rng), 0.0};
    for (Vec3& p : to) p = {coord(rng), coord(rng), 0.0};
    const std::vector<int> got = min_cost_assignment(distance_costs(from, to), rows, cols);
    EXPECT_FALSE(any_crossing(from, to, got)) << "instance " << k;
  }
}

TEST(Assignment, InvalidInputThrows) {
  const std::vector<double> six(6, 1.0);
  EXPECT_THROW(min_cost_assignment(six, 3, 2), std::invalid_argument);  // rows > cols
  EXPECT_THROW(min_cost_assignment(six, 2, 2), std::invalid_argument);  // size mismatch
  EXPECT_THROW(min_cost_assignment(six, -1, 6), std::invalid_argument);
  const double bad[] = {std::numeric_limits<double>::quiet_NaN(),
                        std::numeric_limits<double>::infinity(),
                        -std::numeric_limits<double>::infinity()};
  for (const double b : bad) {
    std::vector<double> cost(six);
    cost[4] = b;
    EXPECT_THROW(min_cost_assignment(cost, 2, 3), std::invalid_argument);
  }
}

}  // namespace
}  // namespace cohort

namespace cohort {
namespace {

TEST(Assignment, HeapFreeFormGivesTheSameColumnsUpToSixtyFour) {
  // The step's form (stack scratch) against the vector form: the same columns, ties included,
  // from 1 x 1 up to the 64-column limit; beyond it, a clear refusal.
  std::mt19937_64 rng(5);
  std::uniform_int_distribution<int> tie(0, 3);
  std::uniform_real_distribution<double> value(0.0, 10.0);
  AssignmentScratch scratch;
  for (int cols : {1, 2, 5, 17, 63, 64}) {
    for (int rows : {1, cols / 2, cols}) {
      if (rows < 1) continue;
      for (int k = 0; k < 4; ++k) {
        std::vector<double> cost(static_cast<std::size_t>(rows * cols));
        for (double& c : cost) c = k % 2 == 0 ? tie(rng) : value(rng);
        std::vector<int> got(static_cast<std::size_t>(rows), -2);
        min_cost_assignment(cost, rows, cols, scratch, got);
        EXPECT_EQ(got, min_cost_assignment(cost, rows, cols)) << rows << "x" << cols;
        expect_injective(got, rows, cols);
      }
    }
  }
  std::vector<double> wide(65, 1.0);
  std::vector<int> out(1);
  EXPECT_THROW(min_cost_assignment(wide, 1, 65, scratch, out), std::invalid_argument);
  std::vector<int> none;
  EXPECT_THROW(min_cost_assignment(std::vector<double>(4, 1.0), 2, 2, scratch, none),
               std::invalid_argument);
}

}  // namespace
}  // namespace cohort
