// The statistics of a parameter study (io/sweep_stats.hpp) against values worked out by hand or
// taken from published tables, and the grid, rows and totals of io/sweep.hpp.
#include "cohort/io/sweep.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "cohort/io/sweep_stats.hpp"

namespace cohort {
namespace {

TEST(SweepStats, WilsonIntervalMatchesTheTable) {
  // 95 % Wilson score intervals as tabulated (e.g. Newcombe 1998, Table I): 8/10, 5/10, 0/10,
  // 10/10 and 81/263.
  struct Case {
    long s, n;
    double low, high;
  };
  for (const Case& c :
       {Case{8, 10, 0.4902, 0.9433}, Case{5, 10, 0.2366, 0.7634}, Case{0, 10, 0.0, 0.2775},
        Case{10, 10, 0.7225, 1.0}, Case{81, 263, 0.2553, 0.3662}}) {
    const Interval ci = wilson_interval(c.s, c.n);
    EXPECT_NEAR(ci.low, c.low, 5e-5) << c.s << "/" << c.n;
    EXPECT_NEAR(ci.high, c.high, 5e-5) << c.s << "/" << c.n;
  }
}

TEST(SweepStats, WilsonIntervalEdges) {
  const Interval none = wilson_interval(0, 0);
  EXPECT_EQ(none.low, 0.0);
  EXPECT_EQ(none.high, 1.0);
  // One success in one trial: p = 1, half = z²/2(1+z²), so [1/(1+z²), 1] = [0.2065, 1].
  const Interval one = wilson_interval(1, 1);
  EXPECT_NEAR(one.low, 1.0 / (1.0 + kZ95 * kZ95), 1e-12);
  EXPECT_EQ(one.high, 1.0);
  // A symmetric count gives a symmetric interval around 1/2.
  const Interval half = wilson_interval(50, 100);
  EXPECT_NEAR(half.low + half.high, 1.0, 1e-12);
  EXPECT_THROW(wilson_interval(3, 2), std::invalid_argument);
  EXPECT_THROW(wilson_interval(-1, 2), std::invalid_argument);
}

TEST(SweepStats, PercentileInterpolatesBetweenClosestRanks) {
  const std::vector<double> v{1.0, 2.0, 3.0, 4.0};
  EXPECT_DOUBLE_EQ(percentile(v, 0.0), 1.0);
  EXPECT_DOUBLE_EQ(percentile(v, 100.0), 4.0);
  EXPECT_DOUBLE_EQ(percentile(v, 50.0), 2.5);   // h = 1.5
  EXPECT_DOUBLE_EQ(percentile(v, 5.0), 1.15);   // h = 0.15
  EXPECT_DOUBLE_EQ(percentile(v, 95.0), 3.85);  // h = 2.85
  const std::vector<double> one{7.0};
  EXPECT_DOUBLE_EQ(percentile(one, 5.0), 7.0);
  EXPECT_THROW(percentile(std::vector<double>{}, 50.0), std::invalid_argument);
  EXPECT_THROW(percentile(v, 101.0), std::invalid_argument);
}

TEST(SweepStats, DescribeNamesTheFirstSeedAtEachExtreme) {
  const std::vector<double> v{3.0, 1.0, 4.0, 1.0, 5.0};
  const std::vector<std::uint64_t> seeds{10, 11, 12, 13, 14};
  const Distribution d = describe(v, seeds);
  EXPECT_EQ(d.count, 5);
  EXPECT_DOUBLE_EQ(d.mean, 2.8);
  EXPECT_DOUBLE_EQ(d.median, 3.0);
  EXPECT_DOUBLE_EQ(d.p5, 1.0);   // sorted 1 1 3 4 5, h = 0.2
  EXPECT_DOUBLE_EQ(d.p95, 4.8);  // h = 3.8
  EXPECT_EQ(d.min, 1.0);
  EXPECT_EQ(d.min_seed, 11u);  // not 13: the first at the minimum
  EXPECT_EQ(d.max, 5.0);
  EXPECT_EQ(d.max_seed, 14u);
  EXPECT_THROW(describe(v, std::vector<std::uint64_t>{1}), std::invalid_argument);
}

TEST(SweepGrid, ListsAndRanges) {
  const GridAxis list = parse_grid_axis("controller.k_f=1,2,4");
  EXPECT_EQ(list.key, "controller.k_f");
  EXPECT_EQ(list.values, (std::vector<std::string>{"1", "2", "4"}));
  // 0.1 * 3 is 0.30000000000000004 in binary; the range keeps the decimals it was written with.
  EXPECT_EQ(parse_grid_axis("network.drop=0:0.5:0.1").values,
            (std::vector<std::string>{"0", "0.1", "0.2", "0.3", "0.4", "0.5"}));
  EXPECT_EQ(parse_grid_axis("x=0:1:0.3").values,
            (std::vector<std::string>{"0", "0.3", "0.6", "0.9"}));
  EXPECT_EQ(parse_grid_axis("x=1:3:1").values, (std::vector<std::string>{"1", "2", "3"}));
  EXPECT_EQ(parse_grid_axis("x=-0.2:0.2:0.2").values,
            (std::vector<std::string>{"-0.2", "0", "0.2"}));
  EXPECT_EQ(parse_grid_axis("agents.L1.start=[1, 2, 0],[0, 0, 1]").values,
            (std::vector<std::string>{"[1, 2, 0]", "[0, 0, 1]"}));
  EXPECT_EQ(parse_grid_axis("controller.switching=sign").values,
            (std::vector<std::string>{"sign"}));
}

TEST(SweepGrid, BadAxesSayWhatIsWrong) {
  const auto message = [](const std::string& text) {
    try {
      parse_grid_axis(text);
    } catch (const ScenarioError& e) {
      EXPECT_EQ(e.where().file, "--grid " + text);
      return e.message();
    }
    return std::string("no error");
  };
  EXPECT_NE(message("controller.k_f").find("KEY="), std::string::npos);
  EXPECT_NE(message("=1,2").find("non-empty KEY"), std::string::npos);
  EXPECT_NE(message("seed=1,2").find("--seeds"), std::string::npos);
  EXPECT_NE(message("x=1:0:0.1").find("STOP must be >= START"), std::string::npos);
  EXPECT_NE(message("x=0:1:0").find("STEP must be > 0"), std::string::npos);
  EXPECT_NE(message("x=0:1:a").find("three finite numbers"), std::string::npos);
  EXPECT_NE(message("x=1,,2").find("empty value"), std::string::npos);
  EXPECT_NE(message("x=0:1e6:1").find("more than"), std::string::npos);
}

TEST(SweepGrid, PointsAreTheCartesianProductLastAxisFastest) {
  const std::vector<GridAxis> axes{{"a", {"1", "2"}}, {"b", {"x", "y", "z"}}};
  const auto points = grid_points(axes);
  ASSERT_EQ(points.size(), 6u);
  EXPECT_EQ(points[0][0].value, "1");
  EXPECT_EQ(points[0][1].value, "x");
  EXPECT_EQ(points[1][1].value, "y");
  EXPECT_EQ(points[3][0].value, "2");
  EXPECT_EQ(points[3][1].value, "x");
  EXPECT_EQ(points[5][1].path, "b");
  EXPECT_EQ(grid_points({}).size(), 1u);
}

TEST(SweepGrid, ABadValueNamesTheGrid) {
  const std::vector<GridAxis> axes{{"controller.k_f", {"1", "fast"}}};
  try {
    const std::vector<Override> sets{{"controller.k_f", "fast"}};
    load_scenario("formation_hexagon", sets);
    FAIL() << "fast is not a gain";
  } catch (const ScenarioError& e) {
    try {
      rethrow_as_grid_error(e, axes);
    } catch (const ScenarioError& g) {
      EXPECT_EQ(g.where().file, "--grid controller.k_f=fast");
      EXPECT_EQ(g.message(), e.message());
    }
  }
}

Json run_summary(bool passed, double final_error, double margin, Json settling) {
  return {{"scenario", "s"},
          {"seed", 0},
          {"wall_time_s", 0.5},
          {"status", "completed"},
          {"formation", {{"final_error", final_error}, {"settling_time", settling}}},
          {"safety", {{"min_agent_margin", margin}, {"collisions", 0}, {"agent_violations", 0}}},
          {"containment", {{"per_follower", Json::array()}}},
          {"expect", {{"passed", passed}, {"failed", Json::array()}}}};
}

TEST(SweepTotals, PerPointStatisticsAndWorstSeeds) {
  const std::vector<GridAxis> axes{{"controller.k_f", {"1", "2"}}};
  std::vector<SweepRun> runs;
  // k_f = 1: seeds 1..4, three successes; k_f = 2: seeds 1..4, one run errors.
  runs.push_back({{"1"}, 1, run_summary(true, 0.10, 0.30, 2.0), ""});
  runs.push_back({{"1"}, 2, run_summary(true, 0.40, 0.05, nullptr), ""});
  runs.push_back({{"1"}, 3, run_summary(false, 0.20, 0.20, 3.0), ""});
  runs.push_back({{"1"}, 4, run_summary(true, 0.30, 0.10, 4.0), ""});
  for (std::uint64_t s = 1; s <= 3; ++s)
    runs.push_back({{"2"}, s, run_summary(true, 0.0, 1, 1), ""});
  runs.push_back({{"2"}, 4, nullptr, "--set x: bad"});

  const Json t = sweep_totals("s", axes, 1, 4, runs);
  EXPECT_EQ(t["runs"], 8);
  EXPECT_EQ(t["errors"], 1);
  EXPECT_EQ(t["expectation_failures"], 1);
  EXPECT_EQ(t["grid"]["controller.k_f"], Json::array({1, 2}));
  ASSERT_EQ(t["points"].size(), 2u);
  const Json& p = t["points"][0];
  EXPECT_EQ(p["grid"]["controller.k_f"], 1);
  EXPECT_EQ(p["runs"], 4);
  EXPECT_EQ(p["successes"], 3);
  EXPECT_DOUBLE_EQ(p["success_rate"].get<double>(), 0.75);
  const Interval ci = wilson_interval(3, 4);
  EXPECT_DOUBLE_EQ(p["success_interval"][0].get<double>(), ci.low);
  EXPECT_DOUBLE_EQ(p["success_interval"][1].get<double>(), ci.high);
  const Json& e = p["metrics"]["formation.final_error"];
  EXPECT_EQ(e["count"], 4);
  EXPECT_NEAR(e["mean"].get<double>(), 0.25, 1e-15);
  EXPECT_NEAR(e["median"].get<double>(), 0.25, 1e-15);
  EXPECT_EQ(e["worst"]["seed"], 2);  // the largest error
  EXPECT_EQ(e["worst"]["is"], "largest");
  const Json& m = p["metrics"]["safety.min_agent_margin"];
  EXPECT_EQ(m["worst"]["seed"], 2);  // the smallest margin
  EXPECT_EQ(m["worst"]["is"], "smallest");
  EXPECT_DOUBLE_EQ(m["worst"]["value"].get<double>(), 0.05);
  // Never settled: not a value, counted as null.
  const Json& st = p["metrics"]["formation.settling_time"];
  EXPECT_EQ(st["count"], 3);
  EXPECT_EQ(st["null"], 1);
  EXPECT_DOUBLE_EQ(st["max"].get<double>(), 4.0);
  // Neither the seed nor the wall time is a metric; equal values name no worst seed.
  EXPECT_FALSE(p["metrics"].contains("seed"));
  EXPECT_FALSE(p["metrics"].contains("wall_time_s"));
  EXPECT_FALSE(p["metrics"]["safety.collisions"].contains("worst"));
  const Json& q = t["points"][1];
  EXPECT_EQ(q["errors"], 1);
  EXPECT_EQ(q["successes"], 3);
  EXPECT_EQ(q["metrics"]["formation.final_error"]["count"], 3);
}

TEST(SweepTable, GridColumnsAfterTheSeedAndCellsAsWritten) {
  const std::vector<GridAxis> axes{{"network.drop", {"0.1"}}, {"controller.switching", {"tanh"}}};
  std::vector<SweepRun> runs;
  runs.push_back({{"0.1", "tanh"}, 7, run_summary(true, 0.5, 0.25, nullptr), ""});
  runs.push_back({{"0.1", "tanh"}, 8, nullptr, "bad, very"});
  const SweepTable t = sweep_table(axes, runs);
  ASSERT_GE(t.columns.size(), 4u);
  EXPECT_EQ(t.columns[0], "seed");
  EXPECT_EQ(t.columns[1], "network.drop");
  EXPECT_EQ(t.columns[2], "controller.switching");
  EXPECT_EQ(t.columns[3], "scenario");
  EXPECT_EQ(t.columns.back(), "sweep_error");
  const std::string csv = sweep_csv(t);
  const std::string second = csv.substr(csv.find('\n') + 1);
  EXPECT_EQ(second.rfind("7,0.1,tanh,s,", 0), 0u) << second;
  EXPECT_NE(csv.find("\n8,0.1,tanh,,"), std::string::npos);
  EXPECT_NE(csv.find(",\"bad, very\"\n"), std::string::npos);
}

}  // namespace
}  // namespace cohort
