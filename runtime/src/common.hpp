#pragma once
// What the world, the agents and launch share: loading the scenario, the process heartbeat.

#include <atomic>
#include <cstdint>
#include <string>
#include <thread>

#include "codec.hpp"
#include "cohort/model.hpp"
#include "transport.hpp"

namespace cohort::dds {

// Loads and compiles the scenario; also refuses ids that become the same topic name (two agents,
// or an agent and the world), naming both (ScenarioError: exit 2).
Model load(const CommonOptions& options);

// The agents whose state agent i may hear: its `hears` list, or anyone with range links.
std::vector<int> possible_senders(const Model& model, int i);

// The agent index of `id` (an agent id, or a plain index); -1 when there is none.
int find_agent(const Model& model, const std::string& id);

// Publishes this process's Heartbeat_ every `period` seconds of wall time on its own thread,
// with the step it is at and its sample counts.
class Heartbeater {
 public:
  Heartbeater(Domain& domain, const std::string& topic, int sender, double period);
  ~Heartbeater();
  Heartbeater(const Heartbeater&) = delete;
  Heartbeater& operator=(const Heartbeater&) = delete;
  std::atomic<std::int64_t> step{-1};
  std::atomic<std::uint64_t> written{0}, received{0};
  std::atomic<std::uint64_t> rejected{0};                   // samples it dropped before use
  std::uint64_t sent() const { return writer_.written(); }  // heartbeats written so far

 private:
  void loop();
  Writer<HeartbeatMsg> writer_;
  int sender_;
  double period_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

}  // namespace cohort::dds
