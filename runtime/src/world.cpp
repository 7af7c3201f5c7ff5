// `cohort world`: the World class (world.hpp). Each step it publishes every agent's sensor view,
// collects the commands, supplies them and steps; it writes the same record as `cohort run`, plus
// what the run over DDS did (summary.json's `dds`, dds.json: timings, rates, faults seen).
#include "world.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <iostream>
#include <optional>
#include <sstream>
#include <thread>

#include "cohort/io/scenario_loader.hpp"
#include "external.hpp"

namespace cohort::dds {
namespace {

// Another cohort world on the domain (its participant's USER_DATA, "cohort-world RUN START_NS"):
// the one that started later refuses, so two runs never share a domain unknowingly.
struct OtherWorld {
  std::string run_id;
  bool earlier = false;
};
std::optional<OtherWorld> other_world(dds_entity_t reader, const dds_guid_t& self,
                                      std::int64_t started_ns, const std::string& run_id) {
  std::optional<OtherWorld> found;
  while (true) {
    void* samples[16] = {nullptr};
    dds_sample_info_t infos[16];
    const dds_return_t n = dds_take(reader, samples, infos, 16, 16);
    if (n <= 0) break;
    for (dds_return_t k = 0; k < n; ++k) {
      if (!infos[k].valid_data) continue;
      const auto* p = static_cast<const dds_builtintopic_participant_t*>(samples[k]);
      if (std::memcmp(p->key.v, self.v, sizeof(self.v)) == 0) continue;
      void* data = nullptr;
      std::size_t size = 0;
      if (p->qos == nullptr || !dds_qget_userdata(p->qos, &data, &size) || data == nullptr) {
        continue;
      }
      std::istringstream in(std::string(static_cast<const char*>(data), size));
      dds_free(data);
      std::string tag, id;
      std::int64_t at = 0;
      if (!(in >> tag >> id >> at) || tag != "cohort-world") continue;
      // Ties (same nanosecond) go by run id, so exactly one of the two refuses.
      const bool earlier = at < started_ns || (at == started_ns && id < run_id);
      if (earlier || !found) found = OtherWorld{id, earlier};
    }
    dds_return_loan(reader, samples, n);
    if (n < 16) break;
  }
  return found;
}

// count, mean, p50, p90, p99 and max of v, each times `scale`; null when v is empty.
Json percentiles(std::vector<double> v, double scale = 1.0) {
  if (v.empty()) return nullptr;
  std::sort(v.begin(), v.end());
  const auto at = [&](double q) {
    return scale *
           v[std::min(v.size() - 1, static_cast<std::size_t>(q * static_cast<double>(v.size())))];
  };
  double sum = 0;
  for (double x : v) sum += x;
  return {{"count", v.size()}, {"mean", scale * sum / static_cast<double>(v.size())},
          {"p50", at(0.5)},    {"p90", at(0.9)},
          {"p99", at(0.99)},   {"max", scale * v.back()}};
}

SimulationOptions external_options() {
  SimulationOptions so;
  so.threads = 1;
  so.external_decisions = true;
  return so;
}

std::string joined(const Json& ids) {
  std::string s;
  for (std::size_t k = 0; k < ids.size(); ++k) s += (k ? ", " : "") + ids[k].get<std::string>();
  return s;
}

}  // namespace

World::World(const WorldOptions& options, const Model& model)
    : options_(options),
      common_(options.common),
      model_(model),
      agents_(static_cast<std::size_t>(model.agent_count)),
      out_(options.out_dir.empty() ? std::filesystem::path("out") / model.spec.name
                                   : std::filesystem::path(options.out_dir)),
      writer_(out_, model, "world"),  // refuses an --out it may not write (output_dir.hpp)
      sim_(model, external_options()),
      started_ns_(now_ns()),
      domain_(common_.network,
              "cohort-world " + common_.network.run_id + " " + std::to_string(started_ns_),
              "world"),
      links_(agents_),
      waitset_(domain_),
      status_(domain_, &cohort_msgs_msg_dds__WorldStatus__desc, kWorldStatusTopic,
              Profile::kLatest),
      heartbeat_(domain_, kWorldHeartbeatTopic, -1, common_.heartbeat_period),
      ros_(domain_, model) {
  participants_ = check(
      dds_create_reader(domain_.participant(), DDS_BUILTIN_TOPIC_DCPSPARTICIPANT, nullptr, nullptr),
      "dds_create_reader(DCPSParticipant)");
  const Profile step_profile = common_.lockstep ? Profile::kStep : Profile::kLatest;
  const std::vector<std::uint8_t> external = external_agents(model);
  for (std::size_t i = 0; i < agents_; ++i) {
    Link& l = links_[i];
    const std::string& id = model.ids[i];
    l.external = external[i] != 0;
    // An external agent's view goes where its outside controller (a ROS 2 node) reads.
    l.view = std::make_unique<Writer<SensorViewMsg>>(
        domain_, &cohort_msgs_msg_dds__SensorView__desc, agent_topic(id, "sensors"),
        Profile::kLatest, 8, l.external ? Partition::kDefault : Partition::kRun);
    l.command = std::make_unique<Reader<CommandMsg>>(domain_, &cohort_msgs_msg_dds__Command__desc,
                                                     agent_topic(id, "command"),
                                                     command_profile(l.external, step_profile));
    waitset_.attach(*l.command);
    if (l.external) continue;  // an outside controller sends no heartbeats
    l.heartbeat =
        std::make_unique<Reader<HeartbeatMsg>>(domain_, &cohort_msgs_msg_dds__Heartbeat__desc,
                                               agent_topic(id, "heartbeat"), Profile::kHeartbeat);
    waitset_.attach(*l.heartbeat);
  }
}

int World::run() {
  if (const int code = wait_for_agents(); code != 0) return code;
  run_start_ = mono_s();
  tick_ = run_start_;
  // A stop keeps the step in progress: it is measured and recorded, then the loop ends.
  bool stopped = !exchange();
  writer_.record(sim_);
  ros_.publish(sim_.state());
  while (!stopped && !sim_.finished()) {
    sim_.step();
    if (sim_.failed()) break;
    stopped = !exchange();
    writer_.record(sim_);
    ros_.publish(sim_.state());
  }
  return finish(stopped);
}

// Every agent must show up first; meanwhile, no other world may be on this domain.
int World::wait_for_agents() {
  dds_guid_t self{};
  check(dds_get_guid(domain_.participant(), &self), "dds_get_guid");
  const double start = mono_s();
  while (!g_stop.load()) {
    poll(0);
    if (const auto other = other_world(participants_, self, started_ns_, common_.network.run_id);
        other && other->earlier) {
      std::cerr << "error: world: another cohort world (run " << other->run_id
                << ") is already on DDS domain " << common_.network.domain
                << "; give this run a domain of its own with --domain N (0-232), on world, "
                   "agents and launch alike (a world killed a moment ago stays visible for its "
                   "lease, about 10 s)\n";
      return 2;
    }
    const auto missing = std::count_if(links_.begin(), links_.end(),
                                       [](const Link& l) { return l.last_seen < 0.0; });
    // A short look at discovery first, so a world that started earlier is seen.
    if (missing == 0 && mono_s() - start > 0.5) break;
    if (mono_s() - start > common_.startup_timeout) {
      const auto first = std::find_if(links_.begin(), links_.end(),
                                      [](const Link& l) { return l.last_seen < 0.0; });
      std::cerr << "error: world: " << missing << " of " << agents_ << " agents did not show up in "
                << common_.startup_timeout << " s (first missing: "
                << model_.ids[static_cast<std::size_t>(first - links_.begin())] << ")\n";
      return 1;
    }
    waitset_.wait(0.05);
  }
  if (!options_.quiet) {
    std::cerr << "world: " << agents_ << " agents up in " << mono_s() - start << " s, "
              << (common_.lockstep ? "lockstep" : "free-running") << '\n';
  }
  return 0;
}

void World::poll(std::int64_t step) {
  for (std::size_t i = 0; i < agents_; ++i) {
    Link& l = links_[i];
    // An external controller sends no heartbeats: it is there while it is matched.
    if (l.external && matched_writers(l.command->entity()) > 0) l.last_seen = mono_s();
    take_heartbeats(l, static_cast<int>(i));
    take_commands(l, static_cast<int>(i), step);
  }
}

void World::take_heartbeats(Link& l, int i) {
  if (!l.heartbeat) return;
  l.heartbeat->take([&](const HeartbeatMsg& h) {
    if (h.sender != i) {
      ++rejected_.wrong_sender;
      return false;
    }
    l.last_seen = mono_s();
    l.written = h.written;
    l.received = h.received;
    l.rejected = h.rejected;
    return true;
  });
}

void World::take_commands(Link& l, int i, std::int64_t step) {
  const auto ui = static_cast<std::size_t>(i);
  // True for a command its owner could have sent (the first such pins the topic's writer).
  l.command->take([&](const CommandMsg& c) {
    if (common_.lockstep && c.step < step) return false;  // an old one
    const SentView& v =
        l.sent[static_cast<std::size_t>(std::max<std::int64_t>(c.step, 0)) % l.sent.size()];
    if (!tally(check_command(c, i, step, model_.agents[ui].u_max(), v), rejected_)) return false;
    if (!common_.lockstep && c.step < l.command_step) return true;  // older than what it has
    l.has_command = true;
    l.command_step = c.step;
    l.decision = {{c.u.x, c.u.y, c.u.z},
                  c.xi_sq,
                  c.zeta_sq,
                  c.apf_clamped,
                  static_cast<FilterOutcome>(std::clamp(c.filter, 0, 3))};
    l.memory = memory_from_bytes(c.memory, sim_.state().memory[ui]);
    l.latency_s = static_cast<double>(now_ns() - c.view_sent_ns) * 1e-9;
    l.valid_for = std::max(c.valid_for, 0.0);
    return true;
  });
}

bool World::detect_deaths() {
  bool someone = false;
  for (std::size_t i = 0; i < agents_; ++i) {
    Link& l = links_[i];
    if (sim_.state().failed[i] != 0) continue;
    // In lockstep an agent that answered this step is alive enough for it.
    if (common_.lockstep && l.has_command) continue;
    if (mono_s() - l.last_seen <= common_.liveness_timeout) continue;
    // Its process is gone: a fault, found by its missed heartbeats; it stops like a `stop` fault
    // and gets no more views.
    l.dead = true;
    l.told_failed = true;
    sim_.fail(static_cast<int>(i));
    deaths_.push_back({static_cast<int>(i), sim_.state().t, mono_s() - run_start_});
    someone = true;
    if (!options_.quiet) {
      std::cerr << "world: agent " << model_.ids[i] << " missed its heartbeats for "
                << common_.liveness_timeout << " s at t = " << sim_.state().t << " s: failed\n";
    }
  }
  return someone;
}

void World::publish_view(std::size_t i) {
  const State& s = sim_.state();
  ViewRecord v;
  v.step = s.step;
  v.t = s.t;
  v.agent = static_cast<int>(i);
  v.alive = s.failed[i] == 0;
  v.position = s.position[i];
  v.velocity = s.velocity[i];
  if (v.alive) {
    const Observation obs = sim_.observe_agent(static_cast<int>(i), inbox_, obstacles_, sensed_);
    v.obstacles.assign(obs.obstacles.begin(), obs.obstacles.end());
    v.agents.assign(obs.agents.begin(), obs.agents.end());
    v.corridor = obs.corridor;
    for (const Message& m : obs.inbox) v.senders.push_back(m.sender);
  }
  v.sent_ns = now_ns();
  Link& l = links_[i];
  SentView& sent = l.sent[static_cast<std::size_t>(v.step) % l.sent.size()];
  if (sent.step != v.step) sent = {v.step, v.sent_ns, v.sent_ns};
  sent.last_ns = v.sent_ns;
  l.view->write(to_msg(v, scratch_));
}

void World::publish_status(bool done) {
  WorldStatusMsg st{};
  st.step = sim_.state().step;
  st.t = sim_.state().t;
  st.lockstep = common_.lockstep;
  st.done = done;
  status_.write(st);
}

// On SIGINT/SIGTERM it stops waiting and supplies what came (the others hold still), so the step
// is measured and can be recorded.
bool World::exchange() {
  const State& s = sim_.state();
  const std::int64_t k = s.step;
  for (std::size_t i = 0; i < agents_; ++i) {
    Link& l = links_[i];
    if (common_.lockstep) l.has_command = false;
    // A failed agent gets one last view (alive = false: it falls silent), then none.
    if (s.failed[i] == 0 || !l.told_failed) publish_view(i);
    if (s.failed[i] != 0) l.told_failed = true;
  }
  publish_status(false);
  heartbeat_.step.store(k);
  const bool complete = common_.lockstep ? await_commands(k) : await_tick(k);
  supply(k);
  return complete;
}

bool World::await_commands(std::int64_t step) {
  const double t0 = mono_s();
  while (!g_stop.load()) {
    poll(step);
    if (detect_deaths()) {
      // The ones still deciding this step hear that the dead one is silent.
      for (std::size_t i = 0; i < agents_; ++i) {
        if (sim_.state().failed[i] == 0 && !links_[i].has_command) publish_view(i);
      }
    }
    bool all = true;
    for (std::size_t i = 0; i < agents_; ++i) {
      all = all && (sim_.state().failed[i] != 0 || links_[i].has_command);
    }
    if (all) {
      stats_.step_s.push_back(mono_s() - t0);
      return true;
    }
    waitset_.wait(0.05);
  }
  return false;
}

bool World::await_tick(std::int64_t step) {
  tick_ += model_.spec.dt / options_.rate;
  bool interrupted = false;
  while (mono_s() < tick_) {
    if (g_stop.load()) {
      interrupted = true;
      break;
    }
    poll(step);
    waitset_.wait(std::max(0.0, std::min(0.02, tick_ - mono_s())));
  }
  poll(step);
  detect_deaths();
  return !interrupted;
}

void World::supply(std::int64_t step) {
  for (std::size_t i = 0; i < agents_; ++i) {
    Link& l = links_[i];
    const int ii = static_cast<int>(i);
    if (sim_.state().failed[i] != 0) continue;
    if (!l.has_command) {  // running free, nothing yet: hold still
      ++l.held;
      sim_.supply(ii, {}, sim_.state().memory[i]);
      continue;
    }
    // A command filtered for views up to valid_for old acts no longer than that: past it, the
    // margins it kept no longer cover how far the bodies can have moved (docs/safety.md, "Delay"),
    // so the robot stops, as a velocity controller's command timeout stops it. The margin is
    // checked in steps of the world's own clock, so it holds however the agents' clocks are set.
    if (!common_.lockstep && l.valid_for > 0.0 &&
        static_cast<double>(step - l.command_step) * model_.spec.dt > l.valid_for * (1.0 + 1e-9)) {
      ++l.expired;
      sim_.supply(ii, {}, sim_.state().memory[i]);
      continue;
    }
    sim_.supply(ii, l.decision, l.memory);
    ++l.commands;
    stats_.command_s.push_back(l.latency_s);
    // The age of the view the command was decided from: 0 in lockstep, by construction.
    stats_.staleness.push_back(static_cast<double>(step - l.command_step));
  }
  sim_.commit_supplied();
}

World::Account World::account() {
  Account a;
  for (const Death& d : deaths_) a.lost.push_back(model_.ids[static_cast<std::size_t>(d.agent)]);
  for (std::size_t i = 0; i < agents_; ++i) {
    const Link& l = links_[i];
    if (l.commands == 0 && !l.dead) a.silent.push_back(model_.ids[i]);
    const std::uint64_t command_foreign = l.command->foreign();
    const std::uint64_t heartbeat_foreign = l.heartbeat ? l.heartbeat->foreign() : 0;
    if (command_foreign > 0) a.contested.push_back(agent_topic(model_.ids[i], "command"));
    if (heartbeat_foreign > 0) a.contested.push_back(agent_topic(model_.ids[i], "heartbeat"));
    rejected_.foreign_writer += command_foreign + heartbeat_foreign;
    a.held += l.held;
    a.expired += l.expired;
    a.agents_dropped += l.rejected;
  }
  a.rejected = {{"foreign_writer", rejected_.foreign_writer},
                {"wrong_sender", rejected_.wrong_sender},
                {"non_finite", rejected_.non_finite},
                {"future_step", rejected_.future_step},
                {"inconsistent", rejected_.inconsistent},
                {"by_world", rejected_.total()},
                {"by_agents", a.agents_dropped}};
  if (!a.lost.empty()) {
    a.problem = "lost " + std::to_string(a.lost.size()) + " agent process(es): " + joined(a.lost);
  }
  if (!a.silent.empty()) {
    a.problem += std::string(a.problem.empty() ? "" : "; ") + "never received a command from " +
                 joined(a.silent);
  }
  // Staleness: the age of the view each applied command was decided from, in steps (= control
  // periods: an agent decides once per view) and in simulated s. Latency: view sent to command
  // received, wall s, and (free-running, where a step lasts dt / rate of wall time) in periods.
  const double dt = model_.spec.dt;
  a.step_latency = percentiles(stats_.step_s);
  a.command_latency = percentiles(stats_.command_s);
  a.staleness = percentiles(stats_.staleness);
  a.staleness_s = percentiles(stats_.staleness, dt);
  a.latency_periods =
      common_.lockstep ? Json(nullptr) : percentiles(stats_.command_s, options_.rate / dt);
  return a;
}

Json World::summary_dds(const Account& a) const {
  return {{"mode", common_.lockstep ? "lockstep" : "free-running"},
          {"run_id", common_.network.run_id},
          {"domain", common_.network.domain},
          {"security", !common_.network.security.empty()},
          {"lost_agents", a.lost},
          {"never_commanded", a.silent},
          {"agent_steps_without_command", a.held},
          {"agent_steps_command_expired", a.expired},
          {"rejected_samples", a.rejected},
          {"topics_with_other_writers", a.contested},
          // What running over the network did to the run (free-running above all).
          {"control_period_s", model_.spec.dt},
          {"rate", common_.lockstep ? Json(nullptr) : Json(options_.rate)},
          {"step_latency_s", a.step_latency},
          {"command_latency_s", a.command_latency},
          {"command_latency_periods", a.latency_periods},
          {"command_staleness_steps", a.staleness},
          {"command_staleness_s", a.staleness_s}};
}

Json World::dds_record(const Account& a, double wall) const {
  std::uint64_t written = heartbeat_.sent() + status_.written() + ros_.written(), received = 0;
  for (const Link& l : links_) {
    written += l.view->written() + l.written;
    received += l.command->received() + (l.heartbeat ? l.heartbeat->received() : 0) + l.received;
  }
  Json deaths = Json::array();
  const auto& members_saw = sim_.record().detected_at;
  for (const Death& d : deaths_) {
    const auto ui = static_cast<std::size_t>(d.agent);
    const bool seen = !members_saw.empty() && members_saw[ui] >= 0.0;
    deaths.push_back({{"agent", model_.ids[ui]},
                      {"world_saw_at_t", d.t},
                      {"wall_s", d.wall},
                      {"members_saw_at_t", seen ? Json(members_saw[ui]) : Json(nullptr)}});
  }
  const double steps = static_cast<double>(sim_.state().step + 1);
  return {{"mode", common_.lockstep ? "lockstep" : "free-running"},
          {"agents", agents_},
          {"steps", sim_.state().step + 1},
          {"wall_time_s", wall},
          {"steps_per_s", steps / wall},
          {"step_latency_s", a.step_latency},
          {"command_latency_s", a.command_latency},
          {"command_staleness_steps", a.staleness},
          {"samples_written", written},
          {"samples_written_per_s", static_cast<double>(written) / wall},
          {"samples_received", received},
          {"samples_received_per_s", static_cast<double>(received) / wall},
          {"dead_processes", deaths},
          {"rejected_samples", a.rejected},
          {"topics_with_other_writers", a.contested},
          {"run_id", common_.network.run_id},
          {"domain", common_.network.domain}};
}

void World::print_result(const Account& a, const Json& summary, double wall) const {
  std::cout << model_.spec.name << ": " << sim_.state().step + 1 << " steps over DDS ("
            << (common_.lockstep ? "lockstep" : "free-running") << ", " << agents_ << " agents) in "
            << wall << " s; formation final " << summary["formation"]["final_error"].dump()
            << " m\n";
  const auto fig = [](const Json& p, const char* q, double scale = 1.0) {
    std::ostringstream o;
    o.precision(3);
    o << p[q].get<double>() * scale;
    return o.str();
  };
  if (common_.lockstep && a.command_latency.is_object()) {
    std::cout << "  command latency p50 / p99 " << fig(a.command_latency, "p50", 1e3) << " / "
              << fig(a.command_latency, "p99", 1e3) << " ms\n";
  }
  // Running free is not `cohort run`'s run: say by how much the decisions lagged behind.
  if (!common_.lockstep && a.staleness.is_object()) {
    std::cout << "  free-running, so not lockstep's (= `cohort run`'s) run: commands acted on "
              << "views " << fig(a.staleness, "mean") << " / " << fig(a.staleness, "p99") << " / "
              << fig(a.staleness, "max") << " steps old (mean / p99 / max; "
              << fig(a.staleness_s, "mean") << " / " << fig(a.staleness_s, "p99") << " / "
              << fig(a.staleness_s, "max") << " s; lockstep: 0) and came "
              << fig(a.command_latency, "p50", 1e3) << " / " << fig(a.command_latency, "p99", 1e3)
              << " ms after their view (p50 / p99; " << fig(a.latency_periods, "p50", 100) << " / "
              << fig(a.latency_periods, "p99", 100) << " % of a step)";
    if (a.held > 0) std::cout << "; " << a.held << " agent-steps held still without a command";
    if (a.expired > 0) {
      std::cout << "; " << a.expired << " agent-steps stopped, their command older than its "
                << "filter allowed for";
    }
    std::cout << '\n';
  }
  std::cout << "  results in " << out_.string() << '\n';
}

int World::finish(bool stopped) {
  const double wall = mono_s() - run_start_;
  publish_status(true);
  // Stopped or failed, the record is written all the same; its summary's status says why.
  // A last look at the counters, then the record.
  poll(sim_.state().step);
  Json summary = summarize(sim_, wall, stopped ? stop_signal_name() : "");
  // What the DDS run adds to the summary: who was lost, who never sent a command, which
  // samples were dropped. A run that lost agents or never heard one is not completed.
  const Account a = account();
  if (!a.problem.empty() && summary.value("status", "") == "completed") {
    summary["status"] = "failed";
    summary["reason"] = a.problem;
    summary["stopped"] = "lost_agents";
  }
  summary["dds"] = summary_dds(a);
  const std::vector<std::string> failures = check_expectations(model_.spec, summary);
  writer_.commit(summary, to_resolved_yaml(model_.spec),
                 {{"dds.json", dds_record(a, wall).dump(2) + "\n"}});

  if (summary["status"] == "interrupted") {
    std::cerr << "world: interrupted (" << stop_signal_name() << ") at t = " << sim_.state().t
              << " s: what was simulated is in " << out_.string() << '\n';
    return 130;
  }
  if (sim_.failed()) {
    std::cerr << "error: " << model_.spec.source << ": the simulation stopped: " << sim_.error()
              << " (what it did is in " << out_.string() << ")\n";
    return 1;
  }
  if (!a.problem.empty()) std::cerr << "world: the run failed: " << a.problem << '\n';
  if (rejected_.total() + a.agents_dropped > 0) {
    std::cerr << "world: dropped " << rejected_.total() << " samples (agents: " << a.agents_dropped
              << ") that their senders could not have written (dds.json: rejected_samples)\n";
  }
  if (!options_.quiet) print_result(a, summary, wall);
  // Give the agents a moment to read `done` before this participant goes away.
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  if (options_.check) {
    for (const std::string& f : failures) std::cerr << "expectation failed: " << f << '\n';
    if (!failures.empty()) return 1;
  }
  return a.problem.empty() ? 0 : 1;
}

int run_world(const WorldOptions& options) {
  install_stop_handlers();
  try {
    const Model model = load(options.common);
    World world(options, model);
    return world.run();
  } catch (const ScenarioError& e) {
    std::cerr << "error: " << e.what() << '\n';
    return 2;
  } catch (const std::runtime_error& e) {
    std::cerr << "error: " << e.what() << '\n';
    return 2;
  }
}

}  // namespace cohort::dds
