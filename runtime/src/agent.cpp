// `cohort agent`: one robot. It knows its own parameters (compiled from the scenario, as every
// robot is configured) and nothing of any other agent but what their state messages say.
#include <algorithm>
#include <cmath>
#include <deque>
#include <iostream>
#include <memory>
#include <optional>

#include "checks.hpp"
#include "cohort/error.hpp"
#include "cohort/safety/barrier.hpp"
#include "common.hpp"

namespace cohort::dds {
namespace {

// The newest few states from one sender.
struct Inbox {
  int sender = 0;
  std::deque<StateRecord> states;  // ascending step
  void add(const StateRecord& r) {
    // In step order; a late one still goes in its place (one sample from a far future must not
    // shut out every real one after it: those are dropped before they get here).
    auto it = states.begin();
    while (it != states.end() && it->step < r.step) ++it;
    if (it != states.end() && it->step == r.step) {
      *it = r;
      return;
    }
    states.insert(it, r);
    while (states.size() > 8) states.pop_front();
  }
  const StateRecord* at(std::int64_t step) const {
    for (const auto& s : states) {
      if (s.step == step) return &s;
    }
    return nullptr;
  }
  const StateRecord* latest() const { return states.empty() ? nullptr : &states.back(); }
};

}  // namespace

namespace {
int agent_loop(const AgentOptions& options);
}  // namespace

int run_agent(const AgentOptions& options) {
  install_stop_handlers();
  try {
    return agent_loop(options);
  } catch (const ScenarioError& e) {
    std::cerr << "error: " << e.what() << '\n';
    return 2;
  } catch (const DdsUsageError& e) {
    std::cerr << "error: agent " << options.id << ": " << e.what() << '\n';
    return 2;
  } catch (const std::runtime_error& e) {
    std::cerr << "error: agent " << options.id << ": " << e.what() << '\n';
    return 1;
  }
}

namespace {

int agent_loop(const AgentOptions& options) {
  const CommonOptions& common = options.common;
  const Model model = load(common);
  const int i = find_agent(model, options.id);
  if (i < 0) {
    std::cerr << "error: " << model.spec.source << " has no agent " << options.id << '\n';
    return 2;
  }
  const auto ui = static_cast<std::size_t>(i);
  const AgentParams& self = model.agents[ui];
  const std::string& id = model.ids[ui];
  const bool lockstep = common.lockstep;

  // Who it may hear: its `hears` list, or (with range links) anyone in radio range.
  const std::vector<int> possible = possible_senders(model, i);

  Domain domain(common.network, "", ros_name(id));
  const Profile step_profile = lockstep ? Profile::kStep : Profile::kLatest;
  Reader<SensorViewMsg> views(domain, &cohort_msgs_msg_dds__SensorView__desc,
                              agent_topic(id, "sensors"), Profile::kLatest);
  Reader<WorldStatusMsg> status(domain, &cohort_msgs_msg_dds__WorldStatus__desc, kWorldStatusTopic,
                                Profile::kLatest);
  std::vector<std::unique_ptr<Reader<AgentStateMsg>>> state_readers;
  std::vector<Inbox> inboxes;
  for (int j : possible) {
    state_readers.push_back(std::make_unique<Reader<AgentStateMsg>>(
        domain, &cohort_msgs_msg_dds__AgentState__desc,
        agent_topic(model.ids[static_cast<std::size_t>(j)], "state"), step_profile));
    inboxes.push_back({j, {}});
  }
  Writer<AgentStateMsg> state_writer(domain, &cohort_msgs_msg_dds__AgentState__desc,
                                     agent_topic(id, "state"), step_profile);
  Writer<PoseStampedMsg> pose_writer(domain, &geometry_msgs_msg_dds__PoseStamped__desc,
                                     agent_topic(id, "pose"), Profile::kRosPose);
  Writer<CommandMsg> command_writer(domain, &cohort_msgs_msg_dds__Command__desc,
                                    agent_topic(id, "command"), step_profile);
  WaitSet waitset(domain);
  waitset.attach(views);
  waitset.attach(status);
  for (const auto& r : state_readers) waitset.attach(*r);
  Heartbeater heartbeat(domain, agent_topic(id, "heartbeat"), i, common.heartbeat_period);

  // Its own controller state and heartbeat table.
  AgentMemory memory = initial_memory(self);
  AgentMemory next;
  const bool gossips = model.heartbeat_width > 0 && self.group != nullptr && self.group->heartbeats;
  const std::size_t table_size = gossips ? self.group->members.size() : 0;
  std::vector<double> table(table_size, 0.0), table_next(table_size, 0.0);
  const std::string frame = "world";

  std::optional<ViewRecord> view;
  std::int64_t decided = -1, published = -1;
  std::vector<Message> inbox;
  const double started = mono_s();
  // How far ahead of its own view a neighbour's state may be: in lockstep the world is at most one
  // step ahead of any agent's view (it waits for this agent's command); running free, a few
  // steps of scheduling.
  const std::int64_t margin = lockstep ? 2 : 10;
  const double dt = model.spec.dt;
  Rejections rejected;
  // Free-running with the safety filter: its margins cover the age of the view it acts on plus
  // the hold (AgentOptions), and a view older than its sensor range covers is not acted on: a
  // body it cannot see may be closer by then (safety/barrier.hpp, sensed_delay_limit).
  const bool ages = !lockstep && self.barrier;
  double age_limit = 0.0;
  if (ages) {
    double fastest = 0.0;  // the fastest other body it may meet, m/s
    for (std::size_t j = 0; j < model.agents.size(); ++j) {
      if (j != ui && model.agents[j].role != Role::kTarget) {
        fastest = std::max(fastest, model.max_speed[j]);
      }
    }
    for (const double v : model.obstacle_speed) fastest = std::max(fastest, v);
    age_limit = sensed_delay_limit(self.sensor_range(), self.radius(), model.max_radius,
                                   model.spec.apf.d_safe, self.u_max(), fastest, dt,
                                   model.spec.safety.gamma);
  }
  std::int64_t too_old = 0;  // views it stopped on, being older than age_limit allows
  std::int64_t relaxed = 0;  // commands that fall short of their conditions by the least
  // The world's `done` ends the agent only once it has decided the step the world ended at: the
  // world publishes it after the last step, so it cannot come earlier from the world itself.
  std::int64_t done_at = -1;
  while (!g_stop.load()) {
    waitset.wait(0.2);
    views.take([&](const SensorViewMsg& m) {
      if (!tally(check_view(m, i, dt), rejected)) return false;
      if (!view || m.step >= view->step) view = from_msg(m);
      return true;
    });
    status.take([&](const WorldStatusMsg& s) {
      if (s.done && s.step >= 0) done_at = std::max(done_at, s.step);
    });
    if (done_at >= 0 && (done_at <= decided || (view && !view->alive))) break;
    for (std::size_t k = 0; k < state_readers.size(); ++k) {
      state_readers[k]->take([&](const AgentStateMsg& m) {
        const Verdict v = check_state(m, inboxes[k].sender, view ? view->step : 0, margin, dt);
        const bool passed = tally(v, rejected);
        if (passed) inboxes[k].add(from_msg(m));
        return passed;
      });
    }
    std::uint64_t foreign = views.foreign() + status.foreign();
    for (const auto& r : state_readers) foreign += r->foreign();
    heartbeat.rejected.store(rejected.total() + foreign);
    std::uint64_t received = views.received() + status.received();
    for (const auto& r : state_readers) received += r->received();
    heartbeat.received.store(received);
    if (!view) {
      if (mono_s() - started > common.startup_timeout) {
        std::cerr << "error: agent " << id << ": no sensor view from the world in "
                  << common.startup_timeout << " s\n";
        return 1;
      }
      continue;
    }
    if (view->step <= decided) continue;
    if (!view->alive) {  // its scheduled fault: silent from now on
      decided = view->step;
      heartbeat.step.store(decided);
      continue;
    }

    // Its state at the step, for those that hear it (and a pose for anyone listening).
    if (published < view->step) {
      Message own;
      make_message(self, memory, view->position, view->velocity, view->t,
                   std::span<const double>(table.data(), table.size()), own);
      state_writer.write(to_msg(view->step, own));
      PoseStampedMsg pose{};
      pose.header.stamp = ros_time(view->t);
      pose.header.frame_id = const_cast<char*>(frame.c_str());
      pose.pose.position = {view->position.x, view->position.y, view->position.z};
      pose.pose.orientation = {0.0, 0.0, 0.0, 1.0};
      pose_writer.write(pose);
      published = view->step;
    }

    // What it hears: in lockstep, exactly the step's state of every sender in range; running
    // free, the newest state it has of each.
    inbox.clear();
    bool complete = true;
    for (int j : view->senders) {
      const auto it = std::find_if(inboxes.begin(), inboxes.end(),
                                   [j](const Inbox& b) { return b.sender == j; });
      const StateRecord* r = nullptr;
      if (it != inboxes.end()) r = lockstep ? it->at(view->step) : it->latest();
      if (r == nullptr) {
        complete = complete && !lockstep;
        continue;
      }
      inbox.push_back(r->message);
    }
    if (!complete) continue;

    Observation obs;
    obs.t = view->t;
    obs.position = view->position;
    obs.velocity = view->velocity;
    obs.inbox = inbox;
    obs.obstacles = view->obstacles;
    obs.agents = view->agents;
    obs.corridor = view->corridor;
    obs.heartbeats = std::span<const double>(table.data(), table.size());
    // The view's age when the command stops acting: now less the world's stamp, in simulated s,
    // plus the hold. A clock error costs only stops: the world checks the age in its own steps
    // (docs/distributed.md, "Deploying on real robots").
    double valid_for = 0.0;
    if (ages) {
      const double age =
          std::max(0.0, static_cast<double>(now_ns() - view->sent_ns) * 1e-9) * options.rate;
      valid_for = age + options.hold;
      obs.delay = valid_for;
    }
    Command c = decide_into(self, memory, obs, next,
                            std::span<double>(table_next.data(), table_next.size()));
    if (ages && valid_for > age_limit) {
      // Too old to trust: stop (a zero command keeps every margin a static body or a filtering
      // agent shares), and for good, until a fresher view replaces it.
      if (too_old++ == 0) {
        std::cerr << "agent " << id << ": view of t = " << view->t << " s is " << valid_for
                  << " s old with its hold, beyond the " << age_limit
                  << " s its sensor range covers: stopped on it (and on any such view)\n";
      }
      c.u = {};
      c.filter = FilterOutcome::kProjected;
      valid_for = 0.0;
    }

    CommandMsg cmd{};
    cmd.step = view->step;
    cmd.agent = i;
    cmd.u = {c.u.x, c.u.y, c.u.z};
    cmd.xi_sq = norm_squared(c.xi);
    cmd.zeta_sq = norm_squared(c.zeta);
    cmd.apf_clamped = c.apf_clamped;
    cmd.filter = static_cast<std::int32_t>(c.filter);
    relaxed += c.filter == FilterOutcome::kRelaxed ? 1 : 0;
    cmd.memory._maximum = cmd.memory._length = sizeof(AgentMemory);
    cmd.memory._buffer = reinterpret_cast<std::uint8_t*>(&next);
    cmd.memory._release = false;
    cmd.view_sent_ns = view->sent_ns;
    cmd.valid_for = valid_for;
    command_writer.write(cmd);
    memory = next;
    table.swap(table_next);
    decided = view->step;
    heartbeat.step.store(decided);
    heartbeat.written.store(state_writer.written() + pose_writer.written() +
                            command_writer.written());
  }
  if (too_old > 0) {
    std::cerr << "agent " << id << ": stopped on " << too_old << " view(s) older than its "
              << age_limit << " s\n";
  }
  if (relaxed > 0) {
    std::cerr << "agent " << id << ": no command kept every safety condition for " << relaxed
              << " view(s); it sent the one that falls short by the least (safety.infeasible)\n";
  }
  return g_stop.load() ? 130 : 0;
}

}  // namespace

}  // namespace cohort::dds
