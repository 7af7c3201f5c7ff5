// replay.html: the JSON embedded in the page equals the run's trajectory.csv and metrics.csv,
// decimated as docs/replay.md says (every stride-th row group and the last, positions as
// float32); the escaping that keeps the data inside its <script>; base64; the template.
#include "cohort/io/replay.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "cohort/io/run_writer.hpp"
#include "cohort/io/scenario_loader.hpp"

namespace cohort {
namespace {
namespace fs = std::filesystem;

// Targets, leaders, followers, a moving obstacle; 401 steps so the last row group of
// trajectory.csv (every 3rd step) falls between strides.
constexpr const char* kScenario = R"(name: replay_unit
description: "data </script><!-- in a description"
seed: 2
dt: 0.02
duration: 8.02
controller: {k_f: 3.0, gamma: 0.6, k_c: 3.0, mu: 0.3}
apf: {k_rep: 0.05, d_safe: 0.1, d_max: 0.6}
agents:
  - {id: T, role: target, start: [0, 0], motion: {type: sinusoid, speed: 0.5, amplitude: 1.0, frequency: 0.1}}
  - {id: L1, role: leader, start: [2, 2], offset: [2, 2], hears: [T, L3]}
  - {id: L2, role: leader, start: [-2, 2], offset: [-2, 2], hears: [L1]}
  - {id: L3, role: leader, start: [0, -2], offset: [0, -2], hears: [T, L2]}
  - {id: F1, role: follower, start: [0.5, 0.5], hears: [L1, L2, L3]}
obstacles:
  - {id: ball, shape: sphere, center: [-6, 6, 0], radius: 0.5, motion: {type: velocity, velocity: [0.4, 0, 0]}}
  - {id: wall, shape: box, center: [8, 0, 0.5], half_extents: [2, 0.2, 0.5], yaw: 0.3}
output: {trajectory_every: 3}
)";

fs::path scratch(const std::string& name) {
  const fs::path dir =
      fs::temp_directory_path() / ("cohort_replay_test_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  return dir;
}

std::string read(const fs::path& path) {
  std::ifstream f(path, std::ios::binary);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

std::vector<std::vector<std::string>> csv_rows(const fs::path& path) {
  std::vector<std::vector<std::string>> rows;
  std::istringstream in(read(path));
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::size_t begin = 0;
    for (;;) {
      const std::size_t comma = line.find(',', begin);
      cells.push_back(line.substr(begin, comma == std::string::npos ? comma : comma - begin));
      if (comma == std::string::npos) break;
      begin = comma + 1;
    }
    rows.push_back(std::move(cells));
  }
  return rows;
}

std::string unbase64(const std::string& text) {
  std::string out;
  std::uint32_t acc = 0;
  int bits = 0;
  for (const char c : text) {
    int v = -1;
    if (c >= 'A' && c <= 'Z') v = c - 'A';
    if (c >= 'a' && c <= 'z') v = c - 'a' + 26;
    if (c >= '0' && c <= '9') v = c - '0' + 52;
    if (c == '+') v = 62;
    if (c == '/') v = 63;
    if (v < 0) continue;  // padding
    acc = (acc << 6) | static_cast<std::uint32_t>(v);
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      out.push_back(static_cast<char>((acc >> bits) & 0xFFU));
    }
  }
  return out;
}

std::vector<std::uint32_t> words(const std::string& base64_text) {
  const std::string bytes = unbase64(base64_text);
  std::vector<std::uint32_t> out(bytes.size() / 4);
  for (std::size_t i = 0; i < out.size(); ++i) {
    std::uint32_t w = 0;
    for (int k = 0; k < 4; ++k) {
      w |= static_cast<std::uint32_t>(static_cast<unsigned char>(bytes[i * 4 + k])) << (8 * k);
    }
    out[i] = w;
  }
  return out;
}

std::vector<float> floats(const std::string& base64_text) {
  std::vector<float> out;
  for (const std::uint32_t w : words(base64_text)) out.push_back(std::bit_cast<float>(w));
  return out;
}

// The JSON text between the data <script>'s tags.
std::string embedded_json(const std::string& html) {
  const std::size_t open = html.find("<script id=\"cohort-replay-data\"");
  EXPECT_NE(open, std::string::npos);
  const std::size_t begin = html.find('>', open) + 1;
  const std::size_t end = html.find("</script>", begin);
  EXPECT_NE(end, std::string::npos);
  return html.substr(begin, end - begin);
}

// Runs the scenario as `cohort run` does and returns the run folder.
fs::path run(const std::string& name, const std::vector<Override>& overrides) {
  const Model model = compile(load_scenario_text(kScenario, "replay_unit.yaml", overrides));
  const fs::path out = scratch(name);
  RunWriter writer(out, model);
  Simulation sim(model);
  writer.record(sim);
  while (!sim.finished()) {
    sim.step();
    writer.record(sim);
  }
  writer.commit(summarize(sim, 0.0), to_resolved_yaml(model.spec));
  return out;
}

TEST(Replay, Base64MatchesRfc4648) {
  EXPECT_EQ(base64(""), "");
  EXPECT_EQ(base64("f"), "Zg==");
  EXPECT_EQ(base64("fo"), "Zm8=");
  EXPECT_EQ(base64("foo"), "Zm9v");
  EXPECT_EQ(base64("foob"), "Zm9vYg==");
  EXPECT_EQ(base64("fooba"), "Zm9vYmE=");
  EXPECT_EQ(base64("foobar"), "Zm9vYmFy");
  EXPECT_EQ(base64(std::string("\xff\x00\x80", 3)), "/wCA");
}

TEST(Replay, TemplateHoldsOnePlaceholderAndIsOnePage) {
  const std::string_view page = replay_template();
  const std::size_t at = page.find(kReplayPlaceholder);
  ASSERT_NE(at, std::string_view::npos);
  EXPECT_EQ(page.find(kReplayPlaceholder, at + 1), std::string_view::npos);
  EXPECT_EQ(page.substr(0, 15), "<!doctype html>");
  EXPECT_NE(page.find("Content-Security-Policy"), std::string_view::npos);
  // Self-contained: no external script or style sheet.
  EXPECT_EQ(page.find("<script src"), std::string_view::npos);
  EXPECT_EQ(page.find("<link"), std::string_view::npos);
}

TEST(Replay, DataCannotCloseItsScript) {
  Json data = {{"text", "a </script><script>alert(1)</script> <!-- b"}, {"n", 1}};
  const std::string html =
      replay_html("<p><script type=\"application/json\">__COHORT_REPLAY_DATA__</script>", data);
  EXPECT_EQ(html.find("</script>"), html.size() - 9);  // only the template's own
  const std::string inner =
      html.substr(html.find('>', 3) + 1, html.size() - 9 - html.find('>', 3) - 1);
  EXPECT_EQ(inner.find('<'), std::string::npos);
  EXPECT_EQ(Json::parse(inner), data);
}

TEST(Replay, EmbeddedDataEqualsTrajectoryAndMetrics) {
  // 5 agents x 135 row groups = 675 positions; a budget of 100 keeps every 7th and the last.
  const fs::path out = run("equals", {{"output.replay_samples", "100"}});
  const Json d = Json::parse(embedded_json(read(out / "replay.html")));
  EXPECT_EQ(d["format"], kReplayFormat);
  EXPECT_EQ(d["scenario"]["description"], "data </script><!-- in a description");

  // trajectory.csv by row group (one per time, agents in order).
  const auto rows = csv_rows(out / "trajectory.csv");
  const int n = d["agents"]["count"].get<int>();
  ASSERT_EQ(n, 5);
  ASSERT_EQ(rows.size() % 5, 0u);
  const std::size_t groups = rows.size() / 5;
  ASSERT_EQ(groups, 135u);  // steps 0, 3, ..., 399 and the last, 401
  const int stride = d["frames"]["stride"].get<int>();
  EXPECT_EQ(stride, 7);  // ceil(135 * 5 / 100)
  EXPECT_EQ(d["frames"]["trajectory_frames"], groups);
  std::vector<std::size_t> kept;
  for (std::size_t g = 0; g < groups; ++g) {
    if (g % 7 == 0 || g + 1 == groups) kept.push_back(g);
  }
  const auto& t = d["frames"]["t"];
  ASSERT_EQ(t.size(), kept.size());
  const std::vector<float> position = floats(d["frames"]["position"].get<std::string>());
  ASSERT_EQ(position.size(), kept.size() * 5 * 3);
  for (std::size_t f = 0; f < kept.size(); ++f) {
    for (int i = 0; i < n; ++i) {
      const auto& row = rows[kept[f] * 5 + static_cast<std::size_t>(i)];
      EXPECT_EQ(t[f].get<double>(), std::stod(row[0])) << "frame " << f;
      EXPECT_EQ(d["agents"]["id"][static_cast<std::size_t>(i)], row[1]);
      EXPECT_EQ(d["roles"][d["agents"]["role"][static_cast<std::size_t>(i)].get<std::size_t>()],
                row[2]);
      for (int c = 0; c < 3; ++c) {
        EXPECT_EQ(position[(f * 5 + static_cast<std::size_t>(i)) * 3 + static_cast<std::size_t>(c)],
                  static_cast<float>(std::stod(row[4 + static_cast<std::size_t>(c)])))
            << row[1] << " at t = " << row[0];
      }
    }
  }

  // metrics.csv: every row (402 < 20000), every column, empty cells as null.
  const auto metrics = csv_rows(out / "metrics.csv");
  ASSERT_EQ(metrics.size(), 402u);
  EXPECT_EQ(d["metrics"]["stride"], 1);
  EXPECT_EQ(d["metrics"]["rows"], metrics.size());
  for (std::size_t c = 0; c < kMetricsColumns.size(); ++c) {
    const Json& column = d["metrics"]["columns"][kMetricsColumns[c]];
    ASSERT_EQ(column.size(), metrics.size()) << kMetricsColumns[c];
    for (std::size_t r = 0; r < metrics.size(); ++r) {
      const std::string& cell = metrics[r][c];
      if (cell.empty()) {
        EXPECT_TRUE(column[r].is_null()) << kMetricsColumns[c] << " row " << r;
      } else {
        EXPECT_EQ(column[r].get<double>(), std::stod(cell)) << kMetricsColumns[c] << " row " << r;
      }
    }
  }

  // The fixed graph, once: (sender, receiver) pairs.
  ASSERT_EQ(d["links"]["frame"], Json::array({0}));
  const std::vector<std::uint32_t> edges = words(d["links"]["edges"][0].get<std::string>());
  const std::vector<std::uint32_t> expected = {0, 1, 3, 1, 1, 2, 0, 3, 2, 3, 1, 4, 2, 4, 3, 4};
  EXPECT_EQ(edges, expected);

  // Obstacles: shape and size, and the moving one's centre in every frame.
  ASSERT_EQ(d["obstacles"].size(), 2u);
  EXPECT_EQ(d["obstacles"][1]["shape"], "box");
  EXPECT_DOUBLE_EQ(d["obstacles"][1]["yaw"].get<double>(), 0.3);
  const std::vector<float> centers = floats(d["frames"]["obstacle_center"].get<std::string>());
  ASSERT_EQ(centers.size(), kept.size() * 2 * 3);
  for (std::size_t f = 0; f < kept.size(); ++f) {
    EXPECT_NEAR(centers[f * 6], -6.0 + 0.4 * t[f].get<double>(), 1e-5);
    EXPECT_EQ(centers[f * 6 + 3], 8.0F);
  }
  fs::remove_all(out);
}

TEST(Replay, EveryFrameWithoutDecimationAndNoneWhenOff) {
  const fs::path out = run("full", {});
  const Json d = Json::parse(embedded_json(read(out / "replay.html")));
  EXPECT_EQ(d["frames"]["stride"], 1);
  EXPECT_EQ(d["frames"]["t"].size(), 135u);
  fs::remove_all(out);

  const fs::path off = run("off", {{"output.replay", "false"}});
  EXPECT_TRUE(fs::exists(off / "trajectory.csv"));
  EXPECT_FALSE(fs::exists(off / "replay.html"));
  fs::remove_all(off);
}

TEST(Replay, MetricsAreDecimatedToTheirBudget) {
  const Model model = compile(load_scenario_text(kScenario, "replay_unit.yaml"));
  ReplayLimits limits;
  limits.metric_rows = 50;  // 402 rows: every 9th and the last
  ReplayRecorder recorder(model, limits);
  EXPECT_EQ(recorder.metric_stride(), 9);
  Simulation sim(model);
  std::vector<double> expected;
  const auto keep = [&] {
    recorder.record_metrics(sim);
    if (sim.state().step % 9 == 0 || sim.finished())
      expected.push_back(sim.metrics().formation_error);
  };
  keep();
  while (!sim.finished()) {
    sim.step();
    keep();
  }
  const Json d = recorder.data(summarize(sim, 0.0));
  EXPECT_EQ(d["metrics"]["stride"], 9);
  const Json& column = d["metrics"]["columns"]["formation_error"];
  ASSERT_EQ(column.size(), expected.size());
  for (std::size_t r = 0; r < expected.size(); ++r) EXPECT_EQ(column[r].get<double>(), expected[r]);
}

// html() writes the big arrays by hand: it must give replay_html(data())'s bytes exactly, with
// frames decimated, metrics decimated, moving obstacles and a '<' in the text.
TEST(Replay, HandWrittenPageEqualsTheDumpedOne) {
  const Model model = compile(load_scenario_text(kScenario, "replay_unit.yaml"));
  for (const std::int64_t budget : {std::int64_t{600000}, std::int64_t{300}}) {
    ReplayLimits limits;
    limits.samples = budget;
    limits.metric_rows = budget == 300 ? 40 : 20000;
    ReplayRecorder recorder(model, limits);
    Simulation sim(model);
    const auto record = [&] {
      if (sim.state().step % 3 == 0 || sim.finished()) recorder.record_frame(sim);
      recorder.record_metrics(sim);
    };
    record();
    while (!sim.finished()) {
      sim.step();
      record();
    }
    const Json summary = summarize(sim, 0.0);
    // Appended, not concatenated: GCC 12 at -O3 warns falsely (-Warray-bounds) on the latter.
    std::string page = "<html>";
    page.append(kReplayPlaceholder).append("</html>");
    EXPECT_EQ(recorder.html(page, summary), replay_html(page, recorder.data(summary)))
        << "budget " << budget;
  }
}

}  // namespace
}  // namespace cohort
