#include "common.hpp"

#include <algorithm>
#include <chrono>
#include <map>

#include "cohort/io/scenario_loader.hpp"

namespace cohort::dds {

Model load(const CommonOptions& options) {
  std::vector<Override> overrides;
  overrides.reserve(options.overrides.size());
  for (const std::string& s : options.overrides) overrides.push_back(parse_override(s));
  Model model = compile(load_scenario(options.scenario, overrides));
  // Topics are named by ros_name(id): two ids that map to one name would share every topic.
  std::map<std::string, std::size_t> owner;
  const auto where = [&](std::size_t i) {
    return i < model.spec.agents.size() ? model.spec.agents[i].where
                                        : SourceLocation{model.spec.source, 0, 0, "agents"};
  };
  for (std::size_t i = 0; i < model.ids.size(); ++i) {
    const std::string name = ros_name(model.ids[i]);
    if (name == "world") {
      throw ScenarioError(where(i), "agent id '" + model.ids[i] +
                                        "' becomes DDS topics rt/cohort/world/*, the world's own; "
                                        "give the agent another id");
    }
    const auto [it, fresh] = owner.emplace(name, i);
    if (!fresh) {
      throw ScenarioError(where(i), "agent ids '" + model.ids[it->second] + "' and '" +
                                        model.ids[i] + "' both become DDS topics rt/cohort/" +
                                        name +
                                        "/* (ids map to letters, digits and '_'); give them ids "
                                        "that differ in a letter or digit");
    }
  }
  return model;
}

std::vector<int> possible_senders(const Model& model, int i) {
  std::vector<int> out;
  if (model.has_range_links) {
    for (int j = 0; j < model.agent_count; ++j) {
      if (j != i) out.push_back(j);
    }
  } else {
    const auto in = model.fixed_graph.in_neighbours(i);
    out.assign(in.begin(), in.end());
  }
  return out;
}

int find_agent(const Model& model, const std::string& id) {
  if (const int i = model.ids.find(id); i >= 0) return i;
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
    m.rejected = rejected.load();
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
