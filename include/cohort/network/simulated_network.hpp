#pragma once
// The simulated network between the agents (the scenario's `network:`): messages delayed by a
// whole number of steps, lost at random on each link, cut on a link during an outage. A
// receiver that gets nothing new from a sender keeps the last message it had from it. Without
// `network:` every message arrives at once and this class is not used (the step publishes
// straight from the State).

#include <cstdint>
#include <span>
#include <utility>
#include <vector>

#include "cohort/agent/vocabulary.hpp"
#include "cohort/export.hpp"
#include "cohort/model.hpp"
#include "cohort/state.hpp"
#include "cohort/vec3.hpp"

namespace cohort {

// Agent i's heartbeat table in `tables` ([agents * model.heartbeat_width], the State's layout):
// its group's size, or empty when its formation does not gossip heartbeats.
template <class T>
std::span<T> heartbeat_table(const Model& model, std::span<T> tables, int i) {
  const AgentParams& a = model.agents[static_cast<std::size_t>(i)];
  if (model.heartbeat_width <= 0 || a.group == nullptr || !a.group->heartbeats) return {};
  const auto width = static_cast<std::size_t>(model.heartbeat_width);
  return tables.subspan(static_cast<std::size_t>(i) * width, a.group->members.size());
}

class COHORT_API SimulatedNetwork {
 public:
  SimulatedNetwork() = default;
  // `model` must outlive the network. Enabled when the scenario delays, drops or cuts messages.
  explicit SimulatedNetwork(const Model& model);

  bool enabled() const { return model_ != nullptr; }

  // What every agent publishes at state.t, into the ring of the last delay + 1 steps (after
  // act; no allocation once each slot has been filled once).
  void record(const State& state);

  // The communicate phase of receiver i at state.step, over the links from `senders`: draws
  // which messages get through and keeps each sender's last one. Writes only receiver i's
  // entries, so receivers may be delivered in parallel; draws depend on (seed, step, receiver,
  // sender) alone, so neither visiting order nor thread count changes them.
  void deliver(int i, std::span<const int> senders, const State& state);

  // What receiver i holds from `senders` at state.step, after deliver(): the message published
  // `delay` steps ago where one got through this step (with its heartbeat table), the last one
  // it had otherwise (without: a stale table would read as fresh), nothing from a sender never
  // heard or failed. Into `inbox` (at least senders.size() long); returns how many.
  std::size_t receive(int i, std::span<const int> senders, const State& state,
                      std::span<Message> inbox) const;

 private:
  // What the agents published at one step (the parts of the State a message reads).
  struct Published {
    double t = 0.0;
    std::vector<Vec3> position, velocity;
    std::vector<AgentMemory> memory;
    std::vector<double> heartbeat;
  };
  // A receiver's last message from one sender, and the step it arrived at.
  struct Heard {
    int sender = 0;
    std::int64_t step = -1;
    Message message;  // without heartbeats
  };
  const Published* sent_at(const State& state) const;  // the delayed slot, or null before it
  bool lost(int i, int j, const State& state) const;

  const Model* model_ = nullptr;
  std::int64_t delay_steps_ = 0;
  std::vector<Published> history_;         // [delay_steps + 1] ring of what agents published
  std::vector<std::vector<Heard>> heard_;  // [agents] per receiver, ascending first hearing
};

}  // namespace cohort
