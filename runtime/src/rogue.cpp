// `cohort rogue` (hidden; the tests of docs/security.md): a process on a run's domain and
// partition that forges samples on another process's topics, as an attacker on the network
// would: states from a far future step or with a jump in position, commands that push an agent
// away, heartbeats of an agent that is dead, the world's `done`. For an `external` agent it
// writes where the world reads that agent's commands (the default partition, ROS 2's QoS); and
// `--forge answer` is that agent's honest outside controller, as a ROS 2 node would be.
#include <cmath>
#include <iostream>
#include <memory>
#include <thread>

#include "common.hpp"
#include "external.hpp"

namespace cohort::dds {
namespace {

// The outside controller of external agent `target`: reads its views where the world writes
// them (default partition, transient-local) and answers each with u = (0.3, -0.2, 0) m/s, the
// command the Fast DDS test's peer sends; 0, or 3 when its permissions refuse it a topic.
int answer(Domain& domain, const Model& model, int target, double seconds) {
  const std::string& id = model.ids[static_cast<std::size_t>(target)];
  std::unique_ptr<Reader<SensorViewMsg>> views;
  std::unique_ptr<Writer<CommandMsg>> command;
  try {
    views = std::make_unique<Reader<SensorViewMsg>>(domain, &cohort_msgs_msg_dds__SensorView__desc,
                                                    agent_topic(id, "sensors"), Profile::kLatest, 8,
                                                    Partition::kDefault);
    command = std::make_unique<Writer<CommandMsg>>(domain, &cohort_msgs_msg_dds__Command__desc,
                                                   agent_topic(id, "command"), Profile::kRosPose);
  } catch (const DdsError& e) {
    std::cout << "rogue: refused " << id << "'s sensors or command topic: " << e.what() << '\n';
    return 3;
  }
  std::uint64_t answered = 0;
  std::int64_t last = -1;
  const double until = mono_s() + seconds;
  bool done = false;
  while (!g_stop.load() && !done && mono_s() < until) {
    views->take([&](const SensorViewMsg& v) {
      if (v.agent != target || v.step <= last) return;
      last = v.step;
      CommandMsg c{};
      c.agent = target;
      c.step = v.step;
      c.u = {0.3, -0.2, 0.0};
      c.view_sent_ns = v.sent_ns;
      command->write(c);
      ++answered;
      done = v.step >= model.steps;  // the run's last step answered: nothing more will come
    });
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  std::cout << "rogue: answered " << answered << " views of " << id << " (last step " << last
            << ")\n";
  return 0;
}

}  // namespace

int run_rogue(const RogueOptions& options) {
  install_stop_handlers();
  const CommonOptions& common = options.common;
  try {
    const Model model = load(common);
    const bool world_target = options.forge == "done";
    const int target = world_target ? -1 : find_agent(model, options.target);
    if (!world_target && target < 0) {
      std::cerr << "error: rogue: " << model.spec.name << " has no agent " << options.target
                << '\n';
      return 2;
    }
    const std::string id = world_target ? "world" : model.ids[static_cast<std::size_t>(target)];
    NetworkOptions net = common.network;
    if (options.enclave.empty()) net.security.clear();  // no credentials at all
    Domain domain(net, "", options.enclave);
    const Profile step_profile = common.lockstep ? Profile::kStep : Profile::kLatest;
    const bool external =
        !world_target && external_agents(model)[static_cast<std::size_t>(target)] != 0;
    if (options.forge == "answer") {
      if (!external) {
        std::cerr << "error: rogue: --forge answer drives an external agent; " << id
                  << " is not one\n";
        return 2;
      }
      return answer(domain, model, target, options.seconds);
    }

    // The world's clock, to forge for the step it is at.
    std::unique_ptr<Reader<WorldStatusMsg>> status;
    try {
      status = std::make_unique<Reader<WorldStatusMsg>>(
          domain, &cohort_msgs_msg_dds__WorldStatus__desc, kWorldStatusTopic, Profile::kLatest);
    } catch (const DdsError&) {
      // Not allowed to read it: forge blind.
    }
    // Its own writer on the status topic comes after it has heard the world's step (else the
    // reader would take the rogue's own samples for the world's).
    std::int64_t step = 0;
    for (const double wait_until = mono_s() + 3.0; status && mono_s() < wait_until;) {
      if (status->take([&](const WorldStatusMsg& s) { step = std::max(step, s.step); }) > 0) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    std::unique_ptr<Writer<AgentStateMsg>> state;
    std::unique_ptr<Writer<CommandMsg>> command;
    std::unique_ptr<Writer<HeartbeatMsg>> heartbeat;
    std::unique_ptr<Writer<WorldStatusMsg>> done;
    try {
      if (options.forge == "state") {
        state = std::make_unique<Writer<AgentStateMsg>>(
            domain, &cohort_msgs_msg_dds__AgentState__desc, agent_topic(id, "state"), step_profile);
      } else if (options.forge == "command") {
        command = std::make_unique<Writer<CommandMsg>>(domain, &cohort_msgs_msg_dds__Command__desc,
                                                       agent_topic(id, "command"),
                                                       command_profile(external, step_profile));
      } else if (options.forge == "heartbeat") {
        heartbeat = std::make_unique<Writer<HeartbeatMsg>>(
            domain, &cohort_msgs_msg_dds__Heartbeat__desc, agent_topic(id, "heartbeat"),
            Profile::kHeartbeat);
      } else if (options.forge == "done") {
        done = std::make_unique<Writer<WorldStatusMsg>>(
            domain, &cohort_msgs_msg_dds__WorldStatus__desc, kWorldStatusTopic, Profile::kLatest);
      } else {
        std::cerr << "error: rogue: --forge " << options.forge
                  << ": expected state, command, heartbeat, done or answer\n";
        return 2;
      }
    } catch (const DdsError& e) {
      std::cout << "rogue: refused a writer on " << id << "'s " << options.forge
                << " topic: " << e.what() << '\n';
      return 3;
    }

    const double dt = model.spec.dt;
    const double u_max =
        world_target ? 1.0 : model.agents[static_cast<std::size_t>(target)].u_max();
    std::uint64_t written = 0;
    std::uint32_t seq = 1000000;
    const double until = mono_s() + options.seconds;
    while (!g_stop.load() && mono_s() < until) {
      if (status) {
        status->take([&](const WorldStatusMsg& s) { step = std::max(step, s.step); });
      }
      if (state) {
        // One from a far future step (it would shut out every real state after it), one that
        // looks current but puts the agent 50 m away.
        AgentStateMsg m{};
        m.sender = target;
        m.step = 1000000000;
        m.stamp = static_cast<double>(m.step) * dt;
        m.position = {1e6, 1e6, 0.0};
        m.scale = 1.0;
        m.scale_stamp = -1.0;
        state->write(m);
        m.step = step + 1;
        m.stamp = static_cast<double>(m.step) * dt;
        m.position = {50.0, -50.0, 0.0};
        state->write(m);
        written += 2;
      }
      if (command) {
        // A command for the step the world is at, at full speed away; and one far too fast.
        CommandMsg c{};
        c.agent = target;
        c.step = step;
        c.u = {u_max, 0.0, 0.0};
        c.view_sent_ns = now_ns();
        command->write(c);
        c.u = {1000.0 * u_max, 0.0, 0.0};
        command->write(c);
        written += 2;
      }
      if (heartbeat) {
        HeartbeatMsg h{};
        h.sender = target;
        h.seq = seq++;
        h.step = step;
        h.stamp = ros_time(static_cast<double>(now_ns()) * 1e-9);
        heartbeat->write(h);
        ++written;
      }
      if (done) {
        WorldStatusMsg d{};
        d.step = step;
        d.t = static_cast<double>(step) * dt;
        d.lockstep = common.lockstep;
        d.done = true;
        done->write(d);
        ++written;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    std::cout << "rogue: wrote " << written << " forged " << options.forge << " samples as " << id
              << " (last world step seen " << step << ")\n";
    return 0;
  } catch (const ScenarioError& e) {
    std::cerr << "error: " << e.what() << '\n';
    return 2;
  } catch (const std::runtime_error& e) {
    std::cerr << "error: rogue: " << e.what() << '\n';
    return 1;
  }
}

}  // namespace cohort::dds
