// The safety filter: its QP against hand-solved cases, an exhaustive second solver and random
// sampling; the barrier conditions against (5)-(6) by hand; and runs that try to break it.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "cohort/avoidance/apf.hpp"
#include "cohort/io/builtin_scenarios.hpp"
#include "cohort/io/scenario_loader.hpp"
#include "cohort/safety/barrier.hpp"
#include "cohort/safety/qp.hpp"
#include "cohort/simulation.hpp"

namespace cohort {
namespace {

Model compile_text(const std::string& text) { return compile(load_scenario_text(text, "t.yaml")); }

bool satisfied(const Vec3& u, const std::vector<HalfSpace>& h, double u_max, double tol) {
  if (norm(u) > u_max + tol) return false;
  for (const HalfSpace& c : h) {
    if (dot(c.a, u) < c.b - tol) return false;
  }
  return true;
}

TEST(SafetyQp, FeasibleCommandIsReturnedUntouched) {
  const std::vector<HalfSpace> h{{{1, 0, 0}, -0.5}, {{0, 1, 0}, -2.0}};
  const Vec3 u{0.3, -0.4, 0.1};
  const Projection p = project_command(u, h, 1.0);
  EXPECT_TRUE(p.feasible);
  EXPECT_FALSE(p.changed);
  EXPECT_EQ(std::memcmp(&p.u, &u, sizeof(Vec3)), 0);  // the same bits
}

TEST(SafetyQp, HandSolvedCases) {
  // One half-space x >= 1 from the origin: the foot of the perpendicular.
  Projection p = project_command({0, 0, 0}, std::vector<HalfSpace>{{{1, 0, 0}, 1.0}}, 2.0);
  ASSERT_TRUE(p.feasible);
  EXPECT_NEAR(p.u.x, 1.0, 1e-12);
  EXPECT_NEAR(p.u.y, 0.0, 1e-12);
  // (3, 0) onto {y >= 1} within |u| <= 2: the line y = 1 meets the circle at x = sqrt(3).
  p = project_command({3, 0, 0}, std::vector<HalfSpace>{{{0, 1, 0}, 1.0}}, 2.0);
  ASSERT_TRUE(p.feasible);
  EXPECT_NEAR(p.u.x, std::sqrt(3.0), 1e-12);
  EXPECT_NEAR(p.u.y, 1.0, 1e-12);
  EXPECT_NEAR(p.u.z, 0.0, 1e-12);
  // Two planes x >= 1, y >= 1 from the origin in 3D: their corner line's nearest point.
  p = project_command({0, 0, 0}, std::vector<HalfSpace>{{{1, 0, 0}, 1.0}, {{0, 1, 0}, 1.0}}, 5.0);
  ASSERT_TRUE(p.feasible);
  EXPECT_NEAR(p.u.x, 1.0, 1e-12);
  EXPECT_NEAR(p.u.y, 1.0, 1e-12);
  EXPECT_NEAR(p.u.z, 0.0, 1e-12);
  // A half-space the optimum leaves inactive: x + y >= 1 from (2, 2) with the ball |u| <= 1.
  p = project_command({2, 2, 0}, std::vector<HalfSpace>{{{1, 1, 0}, 1.0}}, 1.0);
  ASSERT_TRUE(p.feasible);
  EXPECT_NEAR(p.u.x, std::sqrt(0.5), 1e-12);
  EXPECT_NEAR(p.u.y, std::sqrt(0.5), 1e-12);
}

TEST(SafetyQp, EmptySetsAreReportedInfeasible) {
  // Beyond the speed bound, and two opposite half-spaces that do not meet.
  EXPECT_FALSE(project_command({0, 0, 0}, std::vector<HalfSpace>{{{1, 0, 0}, 3.0}}, 2.0).feasible);
  EXPECT_FALSE(
      project_command({0, 0, 0}, std::vector<HalfSpace>{{{1, 0, 0}, 1.0}, {{-1, 0, 0}, 0.0}}, 2.0)
          .feasible);
  // A zero normal with b > 0 (0 >= b) can never hold.
  EXPECT_FALSE(project_command({0, 0, 0}, std::vector<HalfSpace>{{{0, 0, 0}, 0.5}}, 2.0).feasible);
}

// Random problems in the plane and in space, the kind the filter meets: half-spaces around the
// origin, some of them binding, some empty intersections.
struct RandomProblem {
  Vec3 u_nom;
  std::vector<HalfSpace> h;
  double u_max = 1.0;
};

RandomProblem random_problem(std::mt19937_64& rng, bool planar) {
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::uniform_int_distribution<int> count(1, 7);
  RandomProblem p;
  p.u_max = 0.5 + 1.5 * (unit(rng) + 1.0) / 2.0;
  p.u_nom = {2.0 * unit(rng), 2.0 * unit(rng), planar ? 0.0 : 2.0 * unit(rng)};
  const int m = count(rng);
  for (int k = 0; k < m; ++k) {
    Vec3 a{unit(rng), unit(rng), planar ? 0.0 : unit(rng)};
    const double len = norm(a);
    if (len < 1e-3) continue;
    p.h.push_back({a / len, 0.9 * unit(rng)});
  }
  return p;
}

TEST(SafetyQp, AgreesWithTheExhaustiveSolverOnRandomProblems) {
  std::mt19937_64 rng(7);
  int feasible = 0, infeasible = 0, changed = 0;
  for (int trial = 0; trial < 4000; ++trial) {
    const RandomProblem p = random_problem(rng, trial % 2 == 0);
    const Projection fast = project_command(p.u_nom, p.h, p.u_max);
    const Projection slow = project_command_exhaustive(p.u_nom, p.h, p.u_max);
    ASSERT_EQ(fast.feasible, slow.feasible) << "trial " << trial;
    if (!fast.feasible) {
      ++infeasible;
      continue;
    }
    ++feasible;
    changed += fast.changed ? 1 : 0;
    EXPECT_NEAR(fast.u.x, slow.u.x, 1e-9) << "trial " << trial;
    EXPECT_NEAR(fast.u.y, slow.u.y, 1e-9) << "trial " << trial;
    EXPECT_NEAR(fast.u.z, slow.u.z, 1e-9) << "trial " << trial;
    EXPECT_TRUE(satisfied(fast.u, p.h, p.u_max, 1e-9)) << "trial " << trial;
  }
  // The sample must exercise every branch.
  EXPECT_GT(infeasible, 100);
  EXPECT_GT(changed, 1000);
  EXPECT_GT(feasible - changed, 100);
}

TEST(SafetyQp, RelaxedOppositeConditionsMeetHalfway) {
  // "move away from x = 0 at 0.2" and "do not move towards x = 0 from the other side": no u
  // meets both; the least shortfall is 0.1, at u.x = 0.1, and the free y keeps the nominal 0.5.
  const std::vector<HalfSpace> h{{{1, 0, 0}, 0.2}, {{-1, 0, 0}, 0.0}};
  ASSERT_FALSE(project_command({0, 0.5, 0}, h, 1.0).feasible);
  const Projection r = relax_command({0, 0.5, 0}, h, 1.0);
  EXPECT_FALSE(r.feasible);
  EXPECT_TRUE(r.changed);
  EXPECT_NEAR(r.shortfall, 0.1, 1e-9);
  EXPECT_NEAR(r.u.x, 0.1, 1e-9);
  EXPECT_NEAR(r.u.y, 0.5, 1e-6);
  EXPECT_NEAR(r.u.z, 0.0, 1e-9);
}

TEST(SafetyQp, RelaxedShortfallIsTheLeastAnyCommandAchieves) {
  // On random infeasible problems: the relaxed command meets every condition less its
  // shortfall, within the speed bound, and no sampled command falls short by less.
  std::mt19937_64 rng(23);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  const auto worst_shortfall = [](const Vec3& u, const std::vector<HalfSpace>& h) {
    double w = 0.0;
    for (const HalfSpace& c : h) w = std::max(w, c.b - dot(c.a, u));
    return w;
  };
  int tried = 0;
  for (int trial = 0; trial < 2000 && tried < 150; ++trial) {
    const bool planar = trial % 2 == 0;
    const RandomProblem p = random_problem(rng, planar);
    if (project_command(p.u_nom, p.h, p.u_max).feasible) continue;
    ++tried;
    const Projection r = relax_command(p.u_nom, p.h, p.u_max);
    EXPECT_LE(norm(r.u), p.u_max * (1 + 1e-9)) << "trial " << trial;
    EXPECT_LE(worst_shortfall(r.u, p.h), r.shortfall + 1e-8) << "trial " << trial;
    EXPECT_GT(r.shortfall, 0.0) << "trial " << trial;
    for (int s = 0; s < 2000; ++s) {
      Vec3 u = Vec3{unit(rng), unit(rng), planar ? 0.0 : unit(rng)} * p.u_max;
      if (norm(u) > p.u_max) u = u * (p.u_max / norm(u));
      EXPECT_GE(worst_shortfall(u, p.h), r.shortfall - 1e-8) << "trial " << trial;
    }
  }
  EXPECT_GE(tried, 100);
}

TEST(SafetyQp, NoSampledFeasibleCommandIsCloser) {
  // The optimum is the closest feasible point: no random feasible command may beat it, and
  // where the solver says infeasible no random command may be feasible.
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (int trial = 0; trial < 300; ++trial) {
    const bool planar = trial % 2 == 0;
    const RandomProblem p = random_problem(rng, planar);
    const Projection fast = project_command(p.u_nom, p.h, p.u_max);
    const double best = fast.feasible ? norm(fast.u - p.u_nom) : 0.0;
    for (int s = 0; s < 3000; ++s) {
      const Vec3 u = Vec3{unit(rng), unit(rng), planar ? 0.0 : unit(rng)} * p.u_max;
      if (!satisfied(u, p.h, p.u_max, 0.0)) continue;
      ASSERT_TRUE(fast.feasible) << "trial " << trial << ": a feasible command exists";
      EXPECT_GE(norm(u - p.u_nom), best - 1e-9) << "trial " << trial;
    }
  }
}

// A barrier test's profile: its control period, d_safe, gamma and body radius.
ControlProfile barrier_profile(double dt, double d_safe, double gamma, double radius) {
  ControlProfile profile;
  profile.dt = dt;
  profile.apf.d_safe = d_safe;
  profile.safety.gamma = gamma;
  profile.radius = radius;
  return profile;
}

TEST(SafetyBarrier, ConditionsMatchTheMarginsByHand) {
  ControlProfile profile = barrier_profile(0.1, 0.1, 0.5, 0.2);
  profile.u_max = 1.0;
  AgentParams self;
  self.index = 1;
  self.planar = true;
  self.profile = &profile;
  Observation obs;
  obs.position = {0, 0, 0};
  // An obstacle surface 0.35 m away along -x, static: h = 0.35 - 0.3 - margin.
  const std::vector<SensedObstacle> obstacles{{0, 0.35, {1, 0, 0}, 0.0}};
  // A sharing agent 0.7 m away along +y (h = 0.7 - 0.6), a non-sharing one at 2 m along +x
  // moving up to 0.5 m/s (h = 2 - 0.6: cannot bind, 0.5 gamma h / dt > u_max).
  const std::vector<SensedAgent> agents{{0, {0, 0.7, 0}, 0.2, 1.0, true},
                                        {2, {2, 0, 0}, 0.2, 0.5, false}};
  obs.obstacles = obstacles;
  obs.agents = agents;
  std::array<HalfSpace, 8> out;
  const BarrierConditions bc = barrier_conditions(self, obs, out);
  ASSERT_EQ(bc.count, 2u);
  EXPECT_FALSE(bc.overflow);
  const double h_o = 0.35 - 0.3 - kBarrierMargin;
  EXPECT_DOUBLE_EQ(out[0].a.x, 1.0);
  EXPECT_NEAR(out[0].b, -0.5 * h_o / 0.1, 1e-12);
  const double h_a = 0.7 - 0.6 - kBarrierMargin;
  EXPECT_DOUBLE_EQ(out[1].a.y, -1.0);
  EXPECT_NEAR(out[1].b, -0.5 * 0.5 * h_a / 0.1, 1e-12);
  // Without sharing, the agent takes the whole condition against the other's speed.
  const std::vector<SensedAgent> lone{{0, {0, 0.7, 0}, 0.2, 0.3, false}};
  obs.agents = lone;
  obs.obstacles = {};
  const BarrierConditions bc2 = barrier_conditions(self, obs, out);
  ASSERT_EQ(bc2.count, 1u);
  EXPECT_NEAR(out[0].b, -0.5 * h_a / 0.1 + 0.3, 1e-12);
}

// The conditions of the agents as barrier_conditions worked them out before it skipped pairs
// whose b is at or below -u_max (1 + 1e-9) without their normal: the second method.
std::vector<HalfSpace> agent_conditions_by_hand(const AgentParams& self, const Observation& obs) {
  const ControlProfile& profile = *self.profile;
  const double rate = profile.safety.gamma / profile.dt;
  const double tau = std::max(profile.delay, obs.delay);
  const auto held = [tau](double h) { return tau > 0.0 ? std::max(h, 0.0) : h; };
  std::vector<HalfSpace> out;
  for (const SensedAgent& a : obs.agents) {
    const Vec3 diff = obs.position - a.position;
    const double dist = norm(diff);
    Vec3 n = dist > 0.0 ? diff / dist : Vec3{a.index < self.index ? 1.0 : -1.0, 0, 0};
    const double h = agent_effective_distance(dist, self.radius(), a.radius, profile.apf.d_safe) -
                     kBarrierMargin - delay_margin(self.u_max(), a.speed, tau);
    const double b = a.shares_barrier ? -0.5 * rate * held(h) : -rate * held(h) + a.speed;
    if (self.planar) n.z = 0.0;
    if (b <= -self.u_max() * norm(n)) continue;
    out.push_back({n, b});
  }
  return out;
}

TEST(SafetyBarrier, PairsSkippedEarlyAreThoseAnyUnitNormalDrops) {
  // Pairs placed where b crosses -u_max (the edge of the early skip), in 3D and planar, sharing
  // or not, with and without a delay: the same conditions, bit for bit, as working out every n.
  ControlProfile profile = barrier_profile(0.05, 0.1, 0.3, 0.25);
  AgentParams self;
  self.index = 5;
  self.profile = &profile;
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  int kept = 0, dropped = 0;
  for (int trial = 0; trial < 4000; ++trial) {
    profile.u_max = 0.5 + 2.0 * (unit(rng) + 1.0);
    self.planar = trial % 2 == 0;
    profile.delay = trial % 3 == 0 ? 0.1 : 0.0;
    const double tau = profile.delay;
    const double rate = profile.safety.gamma / profile.dt;
    Observation obs;
    obs.position = {10 * unit(rng), 10 * unit(rng), self.planar ? 0.0 : unit(rng)};
    std::vector<SensedAgent> agents;
    for (int k = 0; k < 6; ++k) {
      SensedAgent a;
      a.index = k < 5 ? k : 6 + k;
      a.radius = 0.2 + 0.1 * (unit(rng) + 1.0);
      a.speed = 0.8 * (unit(rng) + 1.0);
      a.shares_barrier = k % 2 == 0;
      // The h at which b = -u_max, then a distance a few ulps to a millimetre either side.
      const double h =
          a.shares_barrier ? 2.0 * self.u_max() / rate : (self.u_max() + a.speed) / rate;
      const double spread = k < 3 ? 1e-13 : 1e-3;
      const double dist = h + spread * unit(rng) + self.radius() + a.radius + 2.0 * 0.1 +
                          kBarrierMargin + delay_margin(self.u_max(), a.speed, tau);
      Vec3 dir{unit(rng), unit(rng), self.planar ? 0.0 : unit(rng)};
      dir = dir / norm(dir);
      a.position = obs.position + dir * dist;
      agents.push_back(a);
    }
    obs.agents = agents;
    const std::vector<HalfSpace> expected = agent_conditions_by_hand(self, obs);
    kept += static_cast<int>(expected.size());
    dropped += static_cast<int>(agents.size() - expected.size());
    std::array<HalfSpace, 8> out;
    const BarrierConditions bc = barrier_conditions(self, obs, out);
    ASSERT_EQ(bc.count, expected.size()) << "trial " << trial;
    EXPECT_FALSE(bc.overflow);
    // (memcmp of no bytes from an empty vector's null data() is undefined: compare only a count.)
    if (!expected.empty()) {
      EXPECT_EQ(std::memcmp(out.data(), expected.data(), expected.size() * sizeof(HalfSpace)), 0)
          << "trial " << trial;
    }
    // The count-only pass (no room) says whether any condition is left.
    EXPECT_EQ(barrier_conditions(self, obs, {}).overflow, !expected.empty()) << "trial " << trial;
  }
  // Both sides of the edge were visited, many times.
  EXPECT_GT(kept, 2000);
  EXPECT_GT(dropped, 2000);
}

// A goal straight through an obstacle and no potential field: only the filter stands between
// the agent and the sphere. It must keep (5) and still get close to the buffer.
constexpr const char* kIntoTheWall = R"(name: into_the_wall
dt: 0.05
duration: 8
apf: {enabled: false, d_safe: 0.1}
safety: {filter: cbf, gamma: 0.3}
controller: {k_att: 4}
agents:
  - {id: A, role: follower, control: goal, u_max: 2, sensor_range: 3, start: [0, 0], goal: [6, 0.05]}
obstacles:
  - {id: wall, shape: sphere, center: [3, 0, 0], radius: 1}
)";

TEST(SafetyFilter, KeepsTheBufferWhereTheControllerDrivesIntoIt) {
  const Model m = compile_text(kIntoTheWall);
  Simulation sim(m);
  double closest = 1e9;
  while (!sim.finished()) {
    sim.step();
    ASSERT_TRUE(sim.metrics().min_obstacle_margin.has_value());
    closest = std::min(closest, *sim.metrics().min_obstacle_margin);
  }
  EXPECT_FALSE(sim.failed()) << sim.error();
  EXPECT_GE(closest, 0.0);
  EXPECT_LT(closest, 0.01);  // it pressed against the buffer: the filter is not just braking
  EXPECT_GT(sim.record().filter_active, 0);
  // Without the filter the same run goes through the sphere.
  ScenarioSpec spec = load_scenario_text(kIntoTheWall, "t.yaml");
  spec.safety.filter = SafetyFilter::kNone;
  const Model plain = compile(spec);
  Simulation bare(plain);
  bare.run();
  EXPECT_FALSE(bare.record().safety.obstacle_violations.empty());
}

TEST(SafetyFilter, HeadOnPairSharesTheCondition) {
  const Model m = compile_text(R"(name: head_on
dt: 0.05
duration: 6
apf: {enabled: false, d_safe: 0.1}
safety: {filter: cbf}
agents:
  - {id: A, role: follower, control: goal, u_max: 1, sensor_range: 3, start: [-3, 0], goal: [3, 0]}
  - {id: B, role: follower, control: goal, u_max: 1, sensor_range: 3, start: [3, 0], goal: [-3, 0]}
)");
  Simulation sim(m);
  double closest = 1e9;
  while (!sim.finished()) {
    sim.step();
    closest = std::min(closest, *sim.metrics().min_agent_margin);
  }
  EXPECT_FALSE(sim.failed()) << sim.error();
  EXPECT_GE(closest, 0.0);
  EXPECT_LT(closest, 0.01);
}

// A ram faster than the agent runs it down, with the filter's `safety` section given.
Model run_down(const std::string& safety) {
  return compile_text(R"(name: run_down
dt: 0.05
duration: 10
apf: {enabled: false}
safety: )" + safety + R"(
agents:
  - {id: A, role: follower, control: goal, u_max: 0.5, sensor_range: 3, start: [0, 0], goal: [0, 0]}
obstacles:
  - {id: ram, shape: sphere, center: [6, 0, 0], radius: 0.5, motion: {type: velocity, velocity: [-2, 0, 0]}}
)");
}

TEST(SafetyFilter, StopsWhenNoCommandIsSafe) {
  // An obstacle faster than the agent runs it down: the filter must say so and the run stop
  // before the margin breaks.
  const Model m = run_down("{filter: cbf}");
  Simulation sim(m);
  sim.run();
  ASSERT_TRUE(sim.failed());
  EXPECT_NE(sim.error().find("safety filter"), std::string::npos) << sim.error();
  EXPECT_NE(sim.error().find("agent A"), std::string::npos) << sim.error();
  EXPECT_GE(sim.record().filter_infeasible_agent, 0);
  EXPECT_TRUE(sim.record().safety.obstacle_violations.empty());
  EXPECT_LT(sim.state().t, 10.0);
}

TEST(SafetyFilter, RelaxedTakesTheCommandThatFallsShortLeastAndSaysSo) {
  // The same ram with safety.infeasible: relax: the agent cannot keep (5), so it flees at its
  // full speed straight away from the ram (the command whose condition falls short the least)
  // and the run goes on; the ram still catches it, and the record says so.
  const Model m = run_down("{filter: cbf, infeasible: relax}");
  Simulation sim(m);
  bool checked = false;
  bool relaxed = false;  // the last step decided a relaxed command, which the next step applies
  while (!sim.finished()) {
    const std::int64_t before = sim.record().filter_relaxed;
    const Vec3 p0 = sim.state().position[0];
    sim.step();
    if (!checked && relaxed) {
      // The first relaxed command: displacement u dt with u = 0.5 m/s along -x.
      const Vec3 v = (sim.state().position[0] - p0) / 0.05;
      EXPECT_NEAR(v.x, -0.5, 1e-9);
      EXPECT_NEAR(v.y, 0.0, 1e-9);
      EXPECT_NEAR(v.z, 0.0, 1e-9);
      checked = true;
    }
    relaxed = sim.record().filter_relaxed > before;
  }
  EXPECT_TRUE(checked) << "no step was relaxed";
  EXPECT_FALSE(sim.failed()) << sim.error();
  EXPECT_EQ(sim.record().filter_infeasible_agent, -1);
  EXPECT_GT(sim.record().filter_relaxed, 0);
  EXPECT_FALSE(sim.record().safety.obstacle_violations.empty());  // honest: it was run down
  EXPECT_DOUBLE_EQ(sim.state().t, 10.0);
}

TEST(SafetyFilter, ChangesNothingWhenNothingIsNear) {
  // formation_containment_sine keeps well clear of everything: the filter must leave every
  // command bit for bit as the controller made it.
  ScenarioSpec spec = load_scenario("formation_containment_sine");
  const Model plain = compile(spec);
  spec.safety.filter = SafetyFilter::kCbf;
  const Model filtered = compile(spec);
  Simulation a(plain), b(filtered);
  for (int k = 0; k < 600; ++k) {
    a.step();
    b.step();
  }
  EXPECT_EQ(b.record().filter_active, 0);
  ASSERT_EQ(a.state().position.size(), b.state().position.size());
  EXPECT_EQ(std::memcmp(a.state().position.data(), b.state().position.data(),
                        a.state().position.size() * sizeof(Vec3)),
            0);
}

TEST(SafetyFilter, ShortSensorRangeIsRejectedAtLoad) {
  try {
    compile_text(R"(name: blind
safety: {filter: cbf, gamma: 0.01}
agents:
  - {id: A, role: follower, control: goal, u_max: 2, sensor_range: 0.5, start: [0, 0], goal: [1, 0]}
  - {id: B, role: follower, control: goal, u_max: 2, sensor_range: 5, start: [3, 0], goal: [1, 0]}
)");
    FAIL() << "expected a ScenarioError";
  } catch (const ScenarioError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("agents[0]"), std::string::npos) << what;
    EXPECT_NE(what.find("sensor_range"), std::string::npos) << what;
  }
}

}  // namespace
}  // namespace cohort
