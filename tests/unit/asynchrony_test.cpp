// The asynchrony model (network/asynchrony.hpp): its generator against published values, its
// schedule by hand, the staleness bound it promises over many random clocks, and the safety
// filter's delay margin (safety/barrier.hpp) against hand-computed conditions.
#include "cohort/network/asynchrony.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "cohort/io/scenario_loader.hpp"
#include "cohort/safety/barrier.hpp"
#include "cohort/safety/qp.hpp"
#include "cohort/simulation.hpp"

namespace cohort {
namespace {

Model compile_text(const std::string& text) { return compile(load_scenario_text(text, "t.yaml")); }

std::string scenario(const std::string& asynchrony, int agents = 1) {
  std::string text = "name: t\ndt: 0.1\nduration: 2\nseed: 7\n" + asynchrony + "agents:\n";
  for (int i = 0; i < agents; ++i) {
    text += "  - {id: A" + std::to_string(i) + ", role: leader, control: goal, start: [" +
            std::to_string(3 * i) + ", 0], goal: [" + std::to_string(3 * i) + ", 5]}\n";
  }
  return text;
}

TEST(Asynchrony, GeneratorIsSplitmix64) {
  // The first two outputs of splitmix64 from state 0 (Steele, Lea and Flood 2014; Vigna's
  // reference code): the state advances by the golden-ratio increment before the finaliser.
  EXPECT_EQ(splitmix64(0), 0xE220A8397B1DCDAFULL);
  EXPECT_EQ(splitmix64(0x9E3779B97F4A7C15ULL), 0x6E789E6AA1B965F4ULL);
}

TEST(Asynchrony, DrawsCoverTheirRangeEvenly) {
  std::array<int, 5> seen{};
  for (int k = 0; k < 50'000; ++k) {
    const std::int64_t x = async_draw(3, 4, k % 17, k / 17, 4);
    ASSERT_GE(x, 0);
    ASSERT_LE(x, 4);
    ++seen[static_cast<std::size_t>(x)];
  }
  // 10,000 expected per value; 5 standard deviations is 447.
  for (const int count : seen) EXPECT_NEAR(count, 10'000, 450);
  EXPECT_EQ(async_draw(3, 4, 1, 2, 0), 0);
  // The same inputs give the same draw; another seed or stream another sequence.
  int differ_seed = 0, differ_stream = 0;
  for (int k = 0; k < 100; ++k) {
    EXPECT_EQ(async_draw(9, 1, 2, k, 1000), async_draw(9, 1, 2, k, 1000));
    differ_seed += async_draw(9, 1, 2, k, 1000) != async_draw(10, 1, 2, k, 1000);
    differ_stream += async_draw(9, 1, 2, k, 1000) != async_draw(9, 2, 2, k, 1000);
  }
  EXPECT_GT(differ_seed, 90);
  EXPECT_GT(differ_stream, 90);
}

TEST(Asynchrony, DefaultsAreOff) {
  EXPECT_FALSE(Asynchrony(compile_text(scenario(""))).enabled());
  EXPECT_FALSE(Asynchrony(compile_text(scenario("asynchrony: {period: 1}\n"))).enabled());
  EXPECT_TRUE(Asynchrony(compile_text(scenario("asynchrony: {max_delay: 0.1}\n"))).enabled());
}

TEST(Asynchrony, FixedPeriodTicksAndHoldsByHand) {
  // Period 3, no offset or jitter, max_delay 2 steps = the hold: the view is used at once
  // (budget A = 2 - (3 + 0 - 1) = 0), ticks at 0, 3, 6, ... and staleness 0, 1, 2, 0, 1, 2, ...
  const Model m = compile_text(scenario("asynchrony: {period: 3, max_delay: 0.2}\n"));
  const Asynchrony a(m);
  ASSERT_TRUE(a.enabled());
  EXPECT_EQ(a.max_delay_steps(), 2);
  EXPECT_EQ(a.clock(0).period, 3);
  EXPECT_EQ(a.clock(0).offset, 0);
  EXPECT_EQ(a.clock(0).age, 0);
  CommandHold<int> hold(1, a.max_delay_steps());
  for (std::int64_t k = 0; k < 12; ++k) {
    std::int64_t tick = -1;
    const bool t = a.ticks(0, k, &tick);
    EXPECT_EQ(t, k % 3 == 0) << k;
    if (t) {
      EXPECT_EQ(tick, k / 3);
      EXPECT_EQ(a.latency(0, tick), 0);
      hold.push(0, k, k + a.latency(0, tick), static_cast<int>(100 + k));
    }
    EXPECT_EQ(hold.acting(0, k), 100 + 3 * (k / 3)) << k;
    EXPECT_EQ(k - hold.decided_at(0), k % 3) << k;
  }
}

TEST(CommandHold, NewestDueCommandActsAndOvertakenOnesNever) {
  CommandHold<int> hold(2, 4);
  EXPECT_EQ(hold.acting(0, 0), 0);  // nothing decided yet: command 0
  EXPECT_EQ(hold.decided_at(0), -1);
  hold.push(0, 0, 4, 10);  // decided at 0, acts from 4
  hold.push(0, 1, 2, 11);  // decided at 1, acts from 2: overtakes the first
  EXPECT_EQ(hold.acting(0, 1), 0);
  EXPECT_EQ(hold.acting(0, 2), 11);
  EXPECT_EQ(hold.decided_at(0), 1);
  EXPECT_EQ(hold.acting(0, 4), 11);  // the overtaken command was dropped
  hold.push(0, 5, 5, 12);
  EXPECT_EQ(hold.acting(0, 5), 12);
  EXPECT_EQ(hold.acting(1, 5), 0);  // agents do not share
}

TEST(Asynchrony, StalenessNeverExceedsMaxDelayAndReachesIt) {
  // Random clocks: periods [2, 5], offsets up to 7, jitter 1, max_delay 9 steps. Each agent
  // ticks once per period, and the command acting at a step was decided at most 9 steps before;
  // the worst case occurs (the model does not stay short of what it declares).
  const Model m = compile_text(
      scenario("asynchrony: {period: [2, 5], offset: 7, jitter: 1, max_delay: 0.9}\n", 20));
  const Asynchrony a(m);
  ASSERT_EQ(a.max_delay_steps(), 9);
  CommandHold<int> hold(20, 9);
  std::int64_t worst = 0;
  std::vector<int> periods_seen(6, 0);
  for (int i = 0; i < 20; ++i) {
    const AgentClock& c = a.clock(i);
    ASSERT_GE(c.period, 2);
    ASSERT_LE(c.period, 5);
    ASSERT_LE(c.offset, 7);
    EXPECT_EQ(c.age, 9 - (c.period + 1 - 1));
    ++periods_seen[static_cast<std::size_t>(c.period)];
    std::int64_t last_tick = -1, ticks = 0;
    for (std::int64_t k = 0; k < 2000; ++k) {
      std::int64_t n = -1;
      if (a.ticks(i, k, &n)) {
        EXPECT_EQ(n, last_tick + 1) << "agent " << i << " step " << k;  // in order, none lost
        last_tick = n;
        ++ticks;
        const std::int64_t lat = a.latency(i, n);
        ASSERT_LE(lat, c.age);
        hold.push(i, k, k + lat, static_cast<int>(k));
      }
      hold.acting(i, k);
      if (hold.decided_at(i) >= 0) {
        const std::int64_t stale = k - hold.decided_at(i);
        ASSERT_LE(stale, 9) << "agent " << i << " step " << k;
        worst = std::max(worst, stale);
      } else {
        ASSERT_LE(k, c.offset + 1 + c.age) << "agent " << i << ": no command acting yet";
      }
    }
    EXPECT_NEAR(static_cast<double>(ticks), (2000.0 - c.offset) / c.period, 2.0);
  }
  EXPECT_EQ(worst, 9);
  for (int p = 2; p <= 5; ++p) EXPECT_GT(periods_seen[static_cast<std::size_t>(p)], 0) << p;
}

TEST(Asynchrony, LoaderRefusesWhatTheModelCannotPromise) {
  const auto error = [](const std::string& text) -> std::string {
    try {
      (void)load_scenario_text(text, "t.yaml");
    } catch (const ScenarioError& e) {
      return e.what();
    }
    return "";
  };
  // A hold longer than the declared staleness, a delay between steps, a tick that could pass the
  // next one, a range upside down.
  EXPECT_NE(error(scenario("asynchrony: {period: 4, max_delay: 0.2}\n")).find("at least"),
            std::string::npos);
  EXPECT_NE(error(scenario("asynchrony: {max_delay: 0.25}\n")).find("whole number of steps"),
            std::string::npos);
  EXPECT_NE(error(scenario("asynchrony: {period: 2, jitter: 2, max_delay: 1}\n")).find("jitter"),
            std::string::npos);
  EXPECT_NE(error(scenario("asynchrony: {period: [4, 2], max_delay: 1}\n")).find("hi >= lo"),
            std::string::npos);
  EXPECT_EQ(error(scenario("asynchrony: {period: [2, 4], jitter: 1, max_delay: 0.4}\n")), "");
  // A million generated agents with 10,001 commands in flight each: 640 GB, refused at load.
  const std::string crowd =
      "name: t\ndt: 0.1\nduration: 2\ngenerate: {swarms: 100000}\n"
      "asynchrony: {max_delay: 1000}\n";
  const std::string why = error(crowd);
  EXPECT_NE(why.find("asynchrony.max_delay"), std::string::npos) << why;
  EXPECT_NE(why.find("shorter max_delay"), std::string::npos) << why;
}

TEST(SafetyBarrier, DelayMarginByHand) {
  EXPECT_DOUBLE_EQ(delay_margin(1.0, 0.5, 0.2), 0.3);
  EXPECT_DOUBLE_EQ(delay_margin(1.2, 0.0, 0.0), 0.0);
  ControlProfile profile;
  profile.dt = 0.1;
  profile.apf.d_safe = 0.1;
  profile.safety.gamma = 0.5;  // gamma / dt = 5 /s
  profile.delay = 0.1;         // tau
  AgentParams self;
  self.index = 1;
  profile.radius = 0.2;
  profile.u_max = 1.0;
  self.profile = &profile;
  Observation obs;
  // Each margin (u_max + s) tau short. The static obstacle at 0.45 m: h = 0.45 - 0.3 - 1e-6 -
  // 0.1 = 0.049999, b = -5 h. The sharing agent at 0.7 m moving up to 1 m/s: h = 0.1 - 1e-6 -
  // 0.2 < 0, so only "do not close in", b = 0 (without a delay it would be the push away
  // -2.5 h, and the same scene at h_tau = -0.100001 would ask for 0.25 m/s away). The other at
  // 2 m moving 0.5: h = 1.4 - 1e-6 - 0.15, -5 h + 0.5 cannot bind.
  const std::vector<SensedObstacle> obstacles{{0, 0.45, {1, 0, 0}, 0.0}};
  const std::vector<SensedAgent> agents{{0, {0, 0.7, 0}, 0.2, 1.0, true},
                                        {2, {2, 0, 0}, 0.2, 0.5, false}};
  obs.obstacles = obstacles;
  obs.agents = agents;
  std::array<HalfSpace, 8> out;
  const BarrierConditions bc = barrier_conditions(self, obs, out);
  ASSERT_EQ(bc.count, 2u);
  EXPECT_NEAR(out[0].b, -5.0 * 0.049999, 1e-12);
  EXPECT_DOUBLE_EQ(out[1].a.y, -1.0);
  EXPECT_EQ(out[1].b, 0.0);
  // A moving obstacle adds its speed twice: to the margin (its travel in tau) and to the
  // condition (its travel in dt). At 0.5 m, speed 0.5: h = 0.5 - 0.3 - 1e-6 - 0.15; at 0.4 m
  // the margin is short and the agent must only keep ahead of it: b = 0.5.
  const std::vector<SensedObstacle> moving{{0, 0.5, {1, 0, 0}, 0.5}, {1, 0.4, {0, 1, 0}, 0.5}};
  obs.obstacles = moving;
  obs.agents = {};
  const BarrierConditions bc2 = barrier_conditions(self, obs, out);
  ASSERT_EQ(bc2.count, 2u);
  EXPECT_NEAR(out[0].b, -5.0 * (0.5 - 0.3 - 1e-6 - 0.15) + 0.5, 1e-12);
  EXPECT_EQ(out[1].b, 0.5);
  // Without a delay the same arithmetic as before, the push away included.
  profile.delay = 0.0;
  obs.agents = agents;
  obs.obstacles = {};
  const BarrierConditions bc3 = barrier_conditions(self, obs, out);
  ASSERT_EQ(bc3.count, 1u);
  EXPECT_NEAR(out[0].b, -2.5 * (0.1 - 1e-6), 1e-12);
}

// A stamped view's age (Observation::delay, the DDS agent's view age + hold) takes the margins
// short when it is longer than the declared bound, and only then.
TEST(SafetyBarrier, ObservedDelayTakesOverWhenLonger) {
  ControlProfile profile;
  profile.dt = 0.1;
  profile.apf.d_safe = 0.1;
  profile.safety.gamma = 0.5;  // gamma / dt = 5 /s
  profile.delay = 0.1;         // declared tau
  AgentParams self;
  self.index = 1;
  profile.radius = 0.2;
  profile.u_max = 1.0;
  self.profile = &profile;
  // A static obstacle at 0.6 m: h = 0.6 - 0.3 - 1e-6 = 0.299999 before any delay.
  const std::vector<SensedObstacle> obstacles{{0, 0.6, {1, 0, 0}, 0.0}};
  // A sharing agent at 1.3 m moving up to 1 m/s: h = 1.3 - 0.6 - 1e-6 = 0.699999.
  const std::vector<SensedAgent> agents{{0, {0, 1.3, 0}, 0.2, 1.0, true}};
  Observation obs;
  obs.obstacles = obstacles;
  obs.agents = agents;
  std::array<HalfSpace, 8> out;
  // A view younger than the declared bound: the declared 0.1 s counts. Obstacle: h = 0.299999 -
  // 1 * 0.1 = 0.199999, b = -5 h = -0.999995 (binds: above -u_max). Agent: h = 0.699999 -
  // 2 * 0.1 = 0.499999, b = -2.5 h = -1.2499975: cannot bind.
  obs.delay = 0.05;
  BarrierConditions bc = barrier_conditions(self, obs, out);
  ASSERT_EQ(bc.count, 1u);
  EXPECT_NEAR(out[0].b, -0.999995, 1e-12);
  // 0.25 s old with its hold: obstacle h = 0.299999 - 0.25 = 0.049999, b = -0.249995; agent
  // h = 0.699999 - 2 * 0.25 = 0.199999, b = -0.4999975.
  obs.delay = 0.25;
  bc = barrier_conditions(self, obs, out);
  ASSERT_EQ(bc.count, 2u);
  EXPECT_NEAR(out[0].b, -0.249995, 1e-12);
  EXPECT_NEAR(out[1].b, -0.4999975, 1e-12);
  EXPECT_DOUBLE_EQ(out[1].a.y, -1.0);
  // 0.6 s old: both margins possibly short (0.299999 - 0.6 < 0, 0.699999 - 1.2 < 0): do not close
  // in on either, b = 0, which the zero command still satisfies.
  obs.delay = 0.6;
  bc = barrier_conditions(self, obs, out);
  ASSERT_EQ(bc.count, 2u);
  EXPECT_EQ(out[0].b, 0.0);
  EXPECT_EQ(out[1].b, 0.0);
  // With nothing declared, the observed age alone: 0.25 s gives the same as above.
  profile.delay = 0.0;
  obs.delay = 0.25;
  bc = barrier_conditions(self, obs, out);
  ASSERT_EQ(bc.count, 2u);
  EXPECT_NEAR(out[0].b, -0.249995, 1e-12);
}

// How old a view may be before the sensor can miss a body that matters: the load check's
// bound solved for tau, for one agent. A ground robot (r 0.25, 1.2 m/s, range 3.5) among bodies
// of radius <= 0.3 moving <= 3 m/s, d_safe 0.1, dt 0.05, gamma 0.3:
// (3.5 - 0.25 - 0.3 - 0.2 - 2e-6) / (1.2 + 3) - 0.05 / 0.3 = 0.48809476... s.
TEST(SafetyBarrier, SensedDelayLimitByHand) {
  EXPECT_NEAR(sensed_delay_limit(3.5, 0.25, 0.3, 0.1, 1.2, 3.0, 0.05, 0.3),
              (2.75 - 2e-6) / 4.2 - 0.05 / 0.3, 1e-12);
  // Faster than everything else: the half of a shared condition binds at 2 u_max dt / gamma.
  EXPECT_NEAR(sensed_delay_limit(3.5, 0.25, 0.3, 0.1, 1.2, 0.5, 0.05, 0.3),
              (2.75 - 2e-6) / 2.4 - 0.05 / 0.3, 1e-12);
  // Too short a range for any delay: negative, so no view is acted on.
  EXPECT_LT(sensed_delay_limit(1.0, 0.25, 0.3, 0.1, 1.2, 3.0, 0.05, 0.3), 0.0);
  // Nothing moves: any age will do.
  EXPECT_TRUE(std::isinf(sensed_delay_limit(1.0, 0.25, 0.3, 0.1, 0.0, 0.0, 0.05, 0.3)));
}

TEST(SafetyBarrier, ScenarioDelayReachesTheFilterOnlyWithTheMargin) {
  const std::string async = "asynchrony: {period: 2, max_delay: 0.3}\n";
  const Model on = compile_text(scenario(async + "safety: {filter: cbf}\n"));
  EXPECT_DOUBLE_EQ(on.agents[0].profile->delay, 0.3);
  const Model off = compile_text(scenario(async + "safety: {filter: cbf, delay_margin: false}\n"));
  EXPECT_DOUBLE_EQ(off.agents[0].profile->delay, 0.0);
  EXPECT_DOUBLE_EQ(compile_text(scenario("")).agents[0].profile->delay, 0.0);
}

}  // namespace
}  // namespace cohort

namespace cohort {
namespace {

// Enough agents for the step to share them between threads (4,140 > 4,096): with the model on,
// 1 and 2 threads give the same bits, and the model does change the run.
TEST(Asynchrony, SameBitsAtOneAndTwoThreads) {
  const std::vector<Override> set{
      parse_override("generate.swarms=460"),     parse_override("safety.filter=cbf"),
      parse_override("asynchrony.period=[2,4]"), parse_override("asynchrony.offset=5"),
      parse_override("asynchrony.jitter=1"),     parse_override("asynchrony.max_delay=0.3")};
  const Model m = compile(load_scenario("scale_swarms", set));
  ASSERT_GT(m.agent_count, 4096);
  const Model lockstep = compile(load_scenario("scale_swarms", std::span(set).first(2)));
  const auto positions = [](const Model& model, int threads) {
    Simulation sim(model, {threads, NeighbourSearch::kAuto});
    for (int k = 0; k < 30 && !sim.finished(); ++k) sim.step();
    EXPECT_FALSE(sim.failed()) << sim.error();
    return sim.state().position;
  };
  const std::vector<Vec3> one = positions(m, 1);
  const std::vector<Vec3> two = positions(m, 2);
  ASSERT_EQ(one.size(), two.size());
  EXPECT_EQ(0, std::memcmp(one.data(), two.data(), one.size() * sizeof(Vec3)));
  const std::vector<Vec3> plain = positions(lockstep, 1);
  EXPECT_NE(0, std::memcmp(one.data(), plain.data(), one.size() * sizeof(Vec3)));
}

}  // namespace
}  // namespace cohort

namespace cohort {
namespace {

// A body on each side, both conditions at b = 0 (the delay margin's "do not close in"), normals
// 1.7e-4 rad from opposite (scaling_corridor under asynchrony): only a sliver is feasible and
// u = 0 is in it. The Gram matrix of the pair has determinant 3e-8; without a refinement step the
// apex missed A u = 0 by 3e-9 and the solver called the problem infeasible.
TEST(SafetyQp, NearlyOppositeConditionsStillFindTheApex) {
  const std::vector<HalfSpace> h{{{-0.99865231192066584, 0.051899517295528483, 0}, 0.0},
                                 {{0.99864322661610905, -0.052074042802213144, 0}, 0.0}};
  const Vec3 u_nom{1.4992230235438753, 0.048273446903664759, 0};
  for (const Projection& p :
       {project_command(u_nom, h, 1.5), project_command_exhaustive(u_nom, h, 1.5)}) {
    ASSERT_TRUE(p.feasible);
    EXPECT_LT(norm(p.u), 1e-12);
    for (const HalfSpace& c : h) EXPECT_GE(dot(c.a, p.u), -1e-15);
  }
}

}  // namespace
}  // namespace cohort
