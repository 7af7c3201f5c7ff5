// `cohort world`: time, physics and sensors. It runs the library's Simulation with the decisions
// taken elsewhere (SimulationOptions::external_decisions): each step it publishes every agent's
// sensor view, collects the commands, supplies them and steps; it writes the same record as
// `cohort run`, plus dds.json (timings, rates, faults seen).
#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>
#include <thread>

#include "checks.hpp"
#include "cohort/io/run_writer.hpp"
#include "cohort/io/scenario_loader.hpp"
#include "cohort/io/summary.hpp"
#include "cohort/simulation.hpp"
#include "common.hpp"
#include "external.hpp"
#include "ros_clock_tf.hpp"

namespace cohort::dds {
namespace {

struct Link {  // what the world has of one agent
  std::unique_ptr<Writer<SensorViewMsg>> view;
  std::unique_ptr<Reader<CommandMsg>> command;
  std::unique_ptr<Reader<HeartbeatMsg>> heartbeat;
  double last_seen = -1.0;  // mono_s() of its last heartbeat; < 0 = never
  std::uint64_t written = 0, received = 0;
  bool dead = false;  // its process stopped (missed heartbeats)
  bool has_command = false;
  std::int64_t command_step = -1;
  Simulation::Commitment decision;
  AgentMemory memory;
  std::int64_t view_sent_ns = 0;
  double received_at = 0.0;
  std::int64_t commands = 0;  // commands taken and used
  std::int64_t held = 0;      // steps held still for want of any command (running free)
  // The views sent it lately, by step: a command must answer one of them (its view_sent_ns).
  std::array<SentView, 256> sent{};
};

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

struct Stats {
  std::vector<double> step_s;     // lockstep: views out to the last command in, s
  std::vector<double> command_s;  // view sent to its command received, s
  std::vector<double> staleness;  // free-running: steps between the view a command used and now
};

Json percentiles(std::vector<double> v) {
  if (v.empty()) return nullptr;
  std::sort(v.begin(), v.end());
  const auto at = [&](double q) {
    return v[std::min(v.size() - 1, static_cast<std::size_t>(q * static_cast<double>(v.size())))];
  };
  double sum = 0;
  for (double x : v) sum += x;
  return {{"count", v.size()}, {"mean", sum / static_cast<double>(v.size())},
          {"p50", at(0.5)},    {"p90", at(0.9)},
          {"p99", at(0.99)},   {"max", v.back()}};
}

}  // namespace

int run_world(const WorldOptions& options) {
  install_stop_handlers();
  const CommonOptions& common = options.common;
  try {
    const Model model = load(common);
    const int n = model.agent_count;
    const auto un = static_cast<std::size_t>(n);
    const std::filesystem::path out = options.out_dir.empty()
                                          ? std::filesystem::path("out") / model.spec.name
                                          : std::filesystem::path(options.out_dir);
    RunWriter writer(out, model, "world");  // refuses an --out it may not write (output_dir.hpp)
    SimulationOptions so;
    so.threads = 1;
    so.external_decisions = true;
    Simulation sim(model, so);

    const std::int64_t started_ns = now_ns();
    Domain domain(common.network,
                  "cohort-world " + common.network.run_id + " " + std::to_string(started_ns),
                  "world");
    dds_guid_t self_guid{};
    check(dds_get_guid(domain.participant(), &self_guid), "dds_get_guid");
    const dds_entity_t participants =
        check(dds_create_reader(domain.participant(), DDS_BUILTIN_TOPIC_DCPSPARTICIPANT, nullptr,
                                nullptr),
              "dds_create_reader(DCPSParticipant)");
    const Profile step_profile = common.lockstep ? Profile::kStep : Profile::kLatest;
    std::vector<Link> links(un);
    WaitSet waitset(domain);
    const std::vector<std::uint8_t> external = external_agents(model);
    for (std::size_t i = 0; i < un; ++i) {
      const std::string& id = model.ids[i];
      // An external agent's view goes where its outside controller (a ROS 2 node) reads.
      links[i].view = std::make_unique<Writer<SensorViewMsg>>(
          domain, &cohort_msgs_msg_dds__SensorView__desc, agent_topic(id, "sensors"),
          Profile::kLatest, 8, external[i] != 0 ? Partition::kDefault : Partition::kRun);
      links[i].command = std::make_unique<Reader<CommandMsg>>(
          domain, &cohort_msgs_msg_dds__Command__desc, agent_topic(id, "command"),
          command_profile(external[i] != 0, step_profile));
      links[i].heartbeat =
          std::make_unique<Reader<HeartbeatMsg>>(domain, &cohort_msgs_msg_dds__Heartbeat__desc,
                                                 agent_topic(id, "heartbeat"), Profile::kHeartbeat);
      waitset.attach(*links[i].command);
      waitset.attach(*links[i].heartbeat);
    }
    Writer<WorldStatusMsg> status(domain, &cohort_msgs_msg_dds__WorldStatus__desc,
                                  kWorldStatusTopic, Profile::kLatest);
    Heartbeater heartbeat(domain, kWorldHeartbeatTopic, -1, common.heartbeat_period);
    RosClockTf ros(domain, model);  // rt/clock and rt/tf, each recorded step

    // Samples dropped before use (the world's own; the agents report theirs in heartbeats).
    Rejections rejected;
    std::vector<std::uint64_t> agent_rejected(un, 0);
    const auto poll = [&](std::int64_t step) {
      for (std::size_t i = 0; i < un; ++i) {
        Link& l = links[i];
        // An external controller sends no heartbeats: it is there while it is matched.
        if (external[i] != 0 && matched_writers(l.command->entity()) > 0) l.last_seen = mono_s();
        l.heartbeat->take([&](const HeartbeatMsg& h) {
          if (h.sender != static_cast<std::int32_t>(i)) {
            ++rejected.wrong_sender;
            return;
          }
          l.last_seen = mono_s();
          l.written = h.written;
          l.received = h.received;
          agent_rejected[i] = h.rejected;
        });
        l.command->take([&](const CommandMsg& c) {
          if (common.lockstep && c.step < step) return;  // an old one
          const SentView& v =
              l.sent[static_cast<std::size_t>(std::max<std::int64_t>(c.step, 0)) % l.sent.size()];
          if (!tally(check_command(c, static_cast<int>(i), step, model.agents[i].u_max, v),
                     rejected)) {
            return;
          }
          if (!common.lockstep && c.step < l.command_step) return;  // older than what it has
          l.has_command = true;
          l.command_step = c.step;
          l.decision = {{c.u.x, c.u.y, c.u.z},
                        c.xi_sq,
                        c.zeta_sq,
                        c.apf_clamped,
                        static_cast<FilterOutcome>(std::clamp(c.filter, 0, 2))};
          l.memory = memory_from_bytes(c.memory, sim.state().memory[i]);
          l.view_sent_ns = c.view_sent_ns;
          l.received_at = static_cast<double>(now_ns() - c.view_sent_ns) * 1e-9;
        });
      }
    };

    // Every agent must show up first; meanwhile, no other world may be on this domain.
    const double start_wait = mono_s();
    while (!g_stop.load()) {
      poll(0);
      if (const auto other =
              other_world(participants, self_guid, started_ns, common.network.run_id);
          other && other->earlier) {
        std::cerr << "error: world: another cohort world (run " << other->run_id
                  << ") is already on DDS domain " << common.network.domain
                  << "; give this run a domain of its own with --domain N (0-232), on world, "
                     "agents and launch alike (a world killed a moment ago stays visible for its "
                     "lease, about 10 s)\n";
        return 2;
      }
      const auto missing = std::count_if(links.begin(), links.end(),
                                         [](const Link& l) { return l.last_seen < 0.0; });
      // A short look at discovery first, so a world that started earlier is seen.
      if (missing == 0 && mono_s() - start_wait > 0.5) break;
      if (mono_s() - start_wait > common.startup_timeout) {
        std::cerr << "error: world: " << missing << " of " << n << " agents did not show up in "
                  << common.startup_timeout << " s (first missing: ";
        for (std::size_t i = 0; i < un; ++i) {
          if (links[i].last_seen < 0.0) {
            std::cerr << model.ids[i];
            break;
          }
        }
        std::cerr << ")\n";
        return 1;
      }
      waitset.wait(0.05);
    }
    if (!options.quiet) {
      std::cerr << "world: " << n << " agents up in " << mono_s() - start_wait << " s, "
                << (common.lockstep ? "lockstep" : "free-running") << '\n';
    }

    std::vector<Message> inbox;
    std::vector<SensedObstacle> obstacles;
    std::vector<SensedAgent> agents;
    ViewScratch scratch;
    std::vector<std::uint8_t> told_failed(un, 0);
    const auto publish_view = [&](std::size_t i) {
      const State& s = sim.state();
      ViewRecord v;
      v.step = s.step;
      v.t = s.t;
      v.agent = static_cast<int>(i);
      v.alive = s.failed[i] == 0;
      v.position = s.position[i];
      v.velocity = s.velocity[i];
      if (v.alive) {
        const Observation obs = sim.observe_agent(static_cast<int>(i), inbox, obstacles, agents);
        v.obstacles.assign(obs.obstacles.begin(), obs.obstacles.end());
        v.agents.assign(obs.agents.begin(), obs.agents.end());
        v.corridor = obs.corridor;
        for (const Message& m : obs.inbox) v.senders.push_back(m.sender);
      }
      v.sent_ns = now_ns();
      SentView& sent = links[i].sent[static_cast<std::size_t>(v.step) % links[i].sent.size()];
      if (sent.step != v.step) sent = {v.step, v.sent_ns, v.sent_ns};
      sent.last_ns = v.sent_ns;
      links[i].view->write(to_msg(v, scratch));
    };
    const auto publish_status = [&](bool done) {
      WorldStatusMsg st{};
      st.step = sim.state().step;
      st.t = sim.state().t;
      st.lockstep = common.lockstep;
      st.done = done;
      status.write(st);
    };

    Stats stats;
    struct Death {
      int agent;
      double t;     // simulated time the world saw it
      double wall;  // s since the run began
    };
    std::vector<Death> deaths;
    const double run_start = mono_s();
    const double dt = model.spec.dt;
    double tick = mono_s();

    // One step's decisions: views out, commands in (all of them in lockstep; whatever is there
    // when the step's time is up running free), supplied to the simulation. On SIGINT/SIGTERM it
    // stops waiting, supplies what came (the others hold still) so the step is measured and can
    // be recorded, and returns false.
    const auto exchange = [&]() -> bool {
      bool interrupted = false;
      const State& s = sim.state();
      const std::int64_t k = s.step;
      const double t0 = mono_s();
      for (std::size_t i = 0; i < un; ++i) {
        if (common.lockstep) links[i].has_command = false;
        if (s.failed[i] == 0 || !told_failed[i]) publish_view(i);
        if (s.failed[i] != 0) told_failed[i] = 1;
      }
      publish_status(false);
      heartbeat.step.store(k);
      if (common.lockstep) {
        while (true) {
          if (g_stop.load()) {
            interrupted = true;
            break;
          }
          poll(k);
          bool all = true;
          bool someone_died = false;
          for (std::size_t i = 0; i < un; ++i) {
            Link& l = links[i];
            if (sim.state().failed[i] != 0 || l.has_command) continue;
            if (mono_s() - l.last_seen > common.liveness_timeout) {
              // Its process is gone: a fault, found by its missed heartbeats.
              l.dead = true;
              sim.fail(static_cast<int>(i));
              told_failed[i] = 1;
              deaths.push_back({static_cast<int>(i), sim.state().t, mono_s() - run_start});
              someone_died = true;
              if (!options.quiet) {
                std::cerr << "world: agent " << model.ids[i] << " missed its heartbeats for "
                          << common.liveness_timeout << " s at t = " << sim.state().t
                          << " s: failed\n";
              }
              continue;
            }
            all = false;
          }
          if (someone_died) {
            // The ones still deciding this step hear that the dead one is silent.
            for (std::size_t i = 0; i < un; ++i) {
              if (sim.state().failed[i] == 0 && !links[i].has_command) publish_view(i);
            }
          }
          if (all) break;
          waitset.wait(0.05);
        }
        if (!interrupted) stats.step_s.push_back(mono_s() - t0);
      } else {
        tick += dt / options.rate;
        while (mono_s() < tick) {
          if (g_stop.load()) {
            interrupted = true;
            break;
          }
          poll(k);
          waitset.wait(std::max(0.0, std::min(0.02, tick - mono_s())));
        }
        poll(k);
        for (std::size_t i = 0; i < un; ++i) {
          Link& l = links[i];
          if (sim.state().failed[i] != 0 || l.dead) continue;
          if (mono_s() - l.last_seen > common.liveness_timeout) {
            l.dead = true;
            sim.fail(static_cast<int>(i));
            deaths.push_back({static_cast<int>(i), sim.state().t, mono_s() - run_start});
            if (!options.quiet) {
              std::cerr << "world: agent " << model.ids[i]
                        << " missed its heartbeats at t = " << sim.state().t << " s: failed\n";
            }
          }
        }
      }
      for (std::size_t i = 0; i < un; ++i) {
        Link& l = links[i];
        if (sim.state().failed[i] != 0) continue;
        if (!l.has_command) {  // running free, nothing yet: hold still
          ++l.held;
          sim.supply(static_cast<int>(i), {}, sim.state().memory[i]);
          continue;
        }
        sim.supply(static_cast<int>(i), l.decision, l.memory);
        ++l.commands;
        stats.command_s.push_back(l.received_at);
        if (!common.lockstep) stats.staleness.push_back(static_cast<double>(k - l.command_step));
      }
      sim.commit_supplied();
      return !interrupted;
    };

    // A stop keeps the step in progress: it is measured and recorded, then the loop ends.
    bool stopped = !exchange();
    writer.record(sim);
    ros.publish(sim.state());
    while (!stopped && !sim.finished()) {
      sim.step();
      if (sim.failed()) break;
      stopped = !exchange();
      writer.record(sim);
      ros.publish(sim.state());
    }
    const double wall = mono_s() - run_start;
    publish_status(true);
    // Stopped or failed, the record is written all the same; its summary's status says why.
    // A last look at the counters, then the record.
    poll(sim.state().step);
    Json summary = summarize(sim, wall, stopped ? stop_signal_name() : "");
    // What the DDS run adds to the summary: who was lost, who never sent a command, which
    // samples were dropped. A run that lost agents or never heard one is not completed.
    Json lost = Json::array(), silent = Json::array();
    for (const Death& d : deaths) lost.push_back(model.ids[static_cast<std::size_t>(d.agent)]);
    for (std::size_t i = 0; i < un; ++i) {
      if (links[i].commands == 0 && !links[i].dead) silent.push_back(model.ids[i]);
    }
    for (std::size_t i = 0; i < un; ++i)
      rejected.foreign_writer += links[i].command->foreign() + links[i].heartbeat->foreign();
    std::int64_t held = 0;
    for (const Link& l : links) held += l.held;
    std::uint64_t agents_dropped = 0;
    for (std::uint64_t r : agent_rejected) agents_dropped += r;
    const Json rejected_json{{"foreign_writer", rejected.foreign_writer},
                             {"wrong_sender", rejected.wrong_sender},
                             {"non_finite", rejected.non_finite},
                             {"future_step", rejected.future_step},
                             {"inconsistent", rejected.inconsistent},
                             {"by_world", rejected.total()},
                             {"by_agents", agents_dropped}};
    std::string problem;
    if (!lost.empty()) {
      problem = "lost " + std::to_string(lost.size()) + " agent process(es): ";
      for (std::size_t k = 0; k < lost.size(); ++k) {
        problem += (k ? ", " : "") + lost[k].get<std::string>();
      }
    }
    if (!silent.empty()) {
      problem += std::string(problem.empty() ? "" : "; ") + "never received a command from ";
      for (std::size_t k = 0; k < silent.size(); ++k) {
        problem += (k ? ", " : "") + silent[k].get<std::string>();
      }
    }
    if (!problem.empty() && summary.value("status", "") == "completed") {
      summary["status"] = "failed";
      summary["reason"] = problem;
      summary["stopped"] = "lost_agents";
    }
    const Json step_latency = percentiles(stats.step_s);
    const Json command_latency = percentiles(stats.command_s);
    const Json staleness = percentiles(stats.staleness);
    summary["dds"] = {{"mode", common.lockstep ? "lockstep" : "free-running"},
                      {"run_id", common.network.run_id},
                      {"domain", common.network.domain},
                      {"security", !common.network.security.empty()},
                      {"lost_agents", lost},
                      {"never_commanded", silent},
                      {"agent_steps_without_command", held},
                      {"rejected_samples", rejected_json},
                      // What running over the network did to the run (free-running above all).
                      {"step_latency_s", step_latency},
                      {"command_latency_s", command_latency},
                      {"command_staleness_steps", staleness}};
    const std::vector<std::string> failures = check_expectations(model.spec, summary);

    std::uint64_t written = heartbeat.sent() + status.written() + ros.written(), received = 0;
    for (const Link& l : links) {
      written += l.view->written();
      received += l.command->received() + l.heartbeat->received();
    }
    std::uint64_t agents_written = 0, agents_received = 0;
    for (const Link& l : links) {
      agents_written += l.written;
      agents_received += l.received;
    }
    Json deaths_json = Json::array();
    for (const Death& d : deaths) {
      const auto ui = static_cast<std::size_t>(d.agent);
      const auto& at = sim.record().detected_at;
      deaths_json.push_back(
          {{"agent", model.ids[ui]},
           {"world_saw_at_t", d.t},
           {"wall_s", d.wall},
           {"members_saw_at_t", at.empty() || at[ui] < 0.0 ? Json(nullptr) : Json(at[ui])}});
    }
    const double steps = static_cast<double>(sim.state().step + 1);
    Json dds{{"mode", common.lockstep ? "lockstep" : "free-running"},
             {"agents", n},
             {"steps", sim.state().step + 1},
             {"wall_time_s", wall},
             {"steps_per_s", steps / wall},
             {"step_latency_s", step_latency},
             {"command_latency_s", command_latency},
             {"command_staleness_steps", staleness},
             {"samples_written", written + agents_written},
             {"samples_written_per_s", static_cast<double>(written + agents_written) / wall},
             {"samples_received", received + agents_received},
             {"samples_received_per_s", static_cast<double>(received + agents_received) / wall},
             {"dead_processes", deaths_json},
             {"rejected_samples", rejected_json},
             {"run_id", common.network.run_id},
             {"domain", common.network.domain}};
    writer.commit(summary, to_resolved_yaml(model.spec), {{"dds.json", dds.dump(2) + "\n"}});
    if (summary["status"] == "interrupted") {
      std::cerr << "world: interrupted (" << stop_signal_name() << ") at t = " << sim.state().t
                << " s: what was simulated is in " << out.string() << '\n';
      return 130;
    }
    if (sim.failed()) {
      std::cerr << "error: " << model.spec.source << ": the simulation stopped: " << sim.error()
                << " (what it did is in " << out.string() << ")\n";
      return 1;
    }
    if (!problem.empty()) std::cerr << "world: the run failed: " << problem << '\n';
    if (rejected.total() + agents_dropped > 0) {
      std::cerr << "world: dropped " << rejected.total() << " samples (agents: " << agents_dropped
                << ") that their senders could not have written (dds.json: rejected_samples)\n";
    }
    if (!options.quiet) {
      std::cout << model.spec.name << ": " << steps << " steps over DDS ("
                << (common.lockstep ? "lockstep" : "free-running") << ", " << n << " agents) in "
                << wall << " s; formation final " << summary["formation"]["final_error"].dump()
                << " m\n";
      if (command_latency.is_object()) {
        std::cout << "  command latency p50 / p99 " << command_latency["p50"].get<double>() * 1e3
                  << " / " << command_latency["p99"].get<double>() * 1e3 << " ms";
        if (staleness.is_object()) {
          std::cout << ", staleness mean / p99 / max " << staleness["mean"].get<double>() << " / "
                    << staleness["p99"].get<double>() << " / " << staleness["max"].get<double>()
                    << " steps";
        }
        std::cout << '\n';
      }
      std::cout << "  results in " << out.string() << '\n';
    }
    // Give the agents a moment to read `done` before this participant goes away.
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    if (options.check) {
      for (const std::string& f : failures) std::cerr << "expectation failed: " << f << '\n';
      if (!failures.empty()) return 1;
    }
    return problem.empty() ? 0 : 1;
  } catch (const ScenarioError& e) {
    std::cerr << "error: " << e.what() << '\n';
    return 2;
  } catch (const std::runtime_error& e) {
    std::cerr << "error: " << e.what() << '\n';
    return 2;
  }
}

}  // namespace cohort::dds
