#include "common.hpp"

#include <algorithm>
#include <chrono>

#include "cohort/io/scenario_loader.hpp"

namespace cohort::dds {

Model load(const CommonOptions& options) {
  std::vector<Override> overrides;
  overrides.reserve(options.overrides.size());
  for (const std::string& s : options.overrides) overrides.push_back(parse_override(s));
  return compile(load_scenario(options.scenario, overrides));
}

int find_agent(const Model& model, const std::string& id) {
  const auto it = std::find(model.ids.begin(), model.ids.end(), id);
  if (it != model.ids.end()) return static_cast<int>(it - model.ids.begin());
  if (!id.empty() &&
      std::all_of(id.begin(), id.end(), [](char c) { return c >= '0' && c <= '9'; })) {
    const long i = std::stol(id);
    if (i < model.agent_count) return static_cast<int>(i);
  }
  return -1;
}

Heartbeater::Heartbeater(Domain& domain, const std::string& topic, int sender, double period)
    : writer_(domain, &cohort_msgs_msg_dds__Heartbeat__desc, topic, Profile::kHeartbeat),
      sender_(sender),
      period_(period),
      thread_([this] { loop(); }) {}

Heartbeater::~Heartbeater() {
  stop_.store(true);
  thread_.join();
}

void Heartbeater::loop() {
  std::uint32_t seq = 0;
  auto next = std::chrono::steady_clock::now();
  while (!stop_.load()) {
    HeartbeatMsg m{};
    m.sender = sender_;
    m.seq = seq++;
    m.step = step.load();
    m.stamp = ros_time(static_cast<double>(now_ns()) * 1e-9);
    m.written = written.load() + writer_.written();
    m.received = received.load();
    try {
      writer_.write(m);
    } catch (const DdsError&) {
      // Best effort: a missed heartbeat is what the others look for anyway.
    }
    next += std::chrono::duration_cast<std::chrono::steady_clock::duration>(
        std::chrono::duration<double>(period_));
    // Sleep in short slices so that stopping is quick.
    while (!stop_.load() && std::chrono::steady_clock::now() < next) {
      std::this_thread::sleep_for(std::min<std::chrono::steady_clock::duration>(
          next - std::chrono::steady_clock::now(), std::chrono::milliseconds(20)));
    }
  }
}

}  // namespace cohort::dds
