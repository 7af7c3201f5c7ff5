// No heap allocation inside the simulation step after warm-up: global operator new is replaced
// by one that counts, and the count must not move over hundreds of steps. A binary of its own,
// so the replacement touches no other test.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cstdlib>
#include <new>
#include <vector>

#include "cohort/io/builtin_scenarios.hpp"
#include "cohort/io/scenario_loader.hpp"
#include "cohort/simulation.hpp"

namespace {
std::atomic<long> g_allocations{0};
}  // namespace

void* operator new(std::size_t size) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t size) { return operator new(size); }
void* operator new(std::size_t size, std::align_val_t align) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  const auto a = static_cast<std::size_t>(align);
  if (void* p = std::aligned_alloc(a, (size + a - 1) / a * a)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t size, std::align_val_t align) { return operator new(size, align); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }

namespace cohort {
namespace {

long allocations_over(Simulation& sim, int warmup, int steps) {
  for (int k = 0; k < warmup; ++k) sim.step();
  const long before = g_allocations.load();
  for (int k = 0; k < steps && !sim.finished(); ++k) sim.step();
  return g_allocations.load() - before;
}

TEST(NoAllocation, CounterSeesAllocations) {
  const long before = g_allocations.load();
  auto* p = new std::vector<int>(100);
  delete p;
  EXPECT_GE(g_allocations.load() - before, 2);  // the hook is live: the test below can fail
}

TEST(NoAllocation, BuiltinScenariosStepWithoutTheHeap) {
  for (const BuiltinScenario& b : builtin_scenarios()) {
    const Model m = compile(load_scenario(b.name));
    Simulation sim(m, {1});
    EXPECT_EQ(allocations_over(sim, 20, 300), 0) << b.name;
  }
}

// A fault, its detection from the heartbeats, the election and the reconfiguration all happen
// inside the counted steps (the faults are at t = 15 s, step 750): the moment itself and every
// step after it must leave the heap alone too.
TEST(NoAllocation, FaultScenariosStepWithoutTheHeapAcrossTheFault) {
  for (const char* name : {"leader_failure", "reconfiguration"}) {
    const Model m = compile(load_scenario(name));
    double first_fault = 1e300;
    for (double at : m.fault_at) first_fault = std::min(first_fault, at);
    const int warmup = 20;
    const int steps = 1000;
    ASSERT_GT(first_fault, warmup * m.spec.dt) << name;                  // the fault is counted
    ASSERT_LT(first_fault + 2.0, (warmup + steps) * m.spec.dt) << name;  // and what follows it
    for (int threads : {1, 2}) {
      Simulation sim(m, {threads});
      EXPECT_EQ(allocations_over(sim, warmup, steps), 0) << name << ", " << threads << " threads";
      EXPECT_EQ(sim.state().step, warmup + steps) << name;
      EXPECT_FALSE(sim.record().reconfigurations.empty()) << name;  // the fault did happen
    }
  }
}

// The asynchrony model (network/asynchrony.hpp) with the filter's delay margin, on the built-in
// scenarios with obstacles and on a fault scenario (its heartbeat tables held between ticks):
// the commands in flight live in a ring filled at construction.
TEST(NoAllocation, AsynchronyStepsWithoutTheHeap) {
  const std::vector<Override> set{{"asynchrony.period", "[2, 4]"}, {"asynchrony.offset", "10"},
                                  {"asynchrony.jitter", "1"},      {"asynchrony.max_delay", "0.2"},
                                  {"safety.filter", "cbf"},        {"apf.enabled", "false"}};
  for (const char* name : {"apf_single_agent", "heart_formation", "reconfiguration"}) {
    const Model m = compile(load_scenario(name, set));
    Simulation sim(m, {1});
    EXPECT_EQ(allocations_over(sim, 20, 300), 0) << name;
  }
}

TEST(NoAllocation, ParallelStepAtScaleWithoutTheHeap) {
  const Override more{"generate.swarms", "600"};
  const Model m = compile(load_scenario("scale_swarms", std::span(&more, 1)));
  for (int threads : {1, 2}) {
    Simulation sim(m, {threads});
    EXPECT_EQ(allocations_over(sim, 10, 60), 0) << threads << " threads";
  }
}

}  // namespace
}  // namespace cohort
