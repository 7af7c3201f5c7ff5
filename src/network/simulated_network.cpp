#include "cohort/network/simulated_network.hpp"

#include <algorithm>
#include <cmath>

namespace cohort {
namespace {

// A uniform draw in [0, 1) that depends only on (seed, step, receiver, sender): message loss is
// the same whatever the thread count or visiting order.
double link_draw(std::uint64_t seed, std::int64_t step, int receiver, int sender) {
  std::uint64_t x = seed ^ (static_cast<std::uint64_t>(step) * 0x9E3779B97F4A7C15ULL) ^
                    (static_cast<std::uint64_t>(receiver) << 32) ^
                    static_cast<std::uint64_t>(sender);
  x ^= x >> 30;
  x *= 0xBF58476D1CE4E5B9ULL;
  x ^= x >> 27;
  x *= 0x94D049BB133111EBULL;
  x ^= x >> 31;
  return static_cast<double>(x >> 11) * 0x1.0p-53;
}

}  // namespace

SimulatedNetwork::SimulatedNetwork(const Model& model) {
  const NetworkSpec& net = model.spec.network;
  if (net.delay <= 0.0 && net.drop <= 0.0 && net.outages.empty()) return;
  model_ = &model;
  delay_steps_ = std::llround(net.delay / model.spec.dt);
  history_.resize(static_cast<std::size_t>(delay_steps_) + 1);
  heard_.resize(static_cast<std::size_t>(model.agent_count));
}

void SimulatedNetwork::record(const State& state) {
  Published& slot =
      history_[static_cast<std::size_t>(state.step % static_cast<std::int64_t>(history_.size()))];
  slot.t = state.t;
  slot.position = state.position;
  slot.velocity = state.velocity;
  slot.memory = state.memory;
  slot.heartbeat = state.heartbeat;
}

const SimulatedNetwork::Published* SimulatedNetwork::sent_at(const State& state) const {
  // What arrives now was published `delay` steps ago.
  const std::int64_t sent_step = state.step - delay_steps_;
  if (sent_step < 0) return nullptr;
  return &history_[static_cast<std::size_t>(sent_step %
                                            static_cast<std::int64_t>(history_.size()))];
}

bool SimulatedNetwork::lost(int i, int j, const State& state) const {
  // Lost at random, or on a link in an outage.
  const Model& m = *model_;
  const NetworkSpec& net = m.spec.network;
  bool cut = net.drop > 0.0 && link_draw(m.spec.seed, state.step, i, j) < net.drop;
  for (const Model::Outage& o : m.outages) {
    cut = cut || (o.to == i && o.from == j && state.t >= o.start && state.t < o.end);
  }
  return cut;
}

void SimulatedNetwork::deliver(int i, std::span<const int> senders, const State& state) {
  const Model& m = *model_;
  const Published* sent = sent_at(state);
  if (sent == nullptr) return;  // nothing published long enough ago
  auto& heard = heard_[static_cast<std::size_t>(i)];
  for (int j : senders) {
    if (state.failed[static_cast<std::size_t>(j)] != 0) continue;  // a failed agent is silent
    if (lost(i, j, state)) continue;
    auto entry =
        std::find_if(heard.begin(), heard.end(), [j](const Heard& h) { return h.sender == j; });
    if (entry == heard.end()) {
      heard.push_back({j, -1, {}});
      entry = heard.end() - 1;
    }
    const auto uj = static_cast<std::size_t>(j);
    entry->step = state.step;
    make_message(m.agents[uj], sent->memory[uj], sent->position[uj], sent->velocity[uj], sent->t,
                 {}, entry->message);
  }
}

std::size_t SimulatedNetwork::receive(int i, std::span<const int> senders, const State& state,
                                      std::span<Message> inbox) const {
  const Model& m = *model_;
  const Published* sent = sent_at(state);
  const auto& heard = heard_[static_cast<std::size_t>(i)];
  std::size_t received = 0;
  for (int j : senders) {
    if (state.failed[static_cast<std::size_t>(j)] != 0) continue;  // a failed agent is silent
    const auto entry =
        std::find_if(heard.begin(), heard.end(), [j](const Heard& h) { return h.sender == j; });
    if (entry == heard.end()) continue;  // never heard
    Message& out = inbox[received++];
    out = entry->message;
    // Fresh this step: with the table it was sent with.
    if (entry->step == state.step && sent != nullptr) {
      out.heartbeats = heartbeat_table(m, std::span<const double>(sent->heartbeat), j);
    }
  }
  return received;
}

}  // namespace cohort
