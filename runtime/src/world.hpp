#pragma once
// `cohort world` (docs/distributed.md): time, physics and sensors. A World runs the library's
// Simulation with the decisions taken elsewhere (SimulationOptions::external_decisions): each step
// it publishes every agent's sensor view, collects the commands, supplies them and steps; it
// writes the same record as `cohort run`, plus what the run over DDS did (summary.json's `dds`,
// dds.json).

#include <array>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "checks.hpp"
#include "cohort/io/run_writer.hpp"
#include "cohort/io/summary.hpp"
#include "cohort/simulation.hpp"
#include "common.hpp"
#include "ros_clock_tf.hpp"

namespace cohort::dds {

class World {
 public:
  // Opens the run folder (refuses an --out it may not write: OutputError), joins the domain and
  // opens every agent's topics (DdsError).
  World(const WorldOptions& options, const Model& model);
  // Waits for every agent, steps to the end or a stop, writes the record: the exit code.
  int run();

 private:
  // What the world has of one agent.
  struct Link {
    std::unique_ptr<Writer<SensorViewMsg>> view;
    std::unique_ptr<Reader<CommandMsg>> command;
    std::unique_ptr<Reader<HeartbeatMsg>> heartbeat;
    bool external = false;    // decided outside cohort (external.hpp)
    double last_seen = -1.0;  // mono_s() of its last heartbeat; < 0 = never
    std::uint64_t written = 0, received = 0, rejected = 0;  // its own counts (heartbeats)
    bool dead = false;         // its process stopped (missed heartbeats)
    bool told_failed = false;  // it got its last view (alive = false), or is dead
    bool has_command = false;
    std::int64_t command_step = -1;  // the step of the view its command answers
    Simulation::Commitment decision;
    AgentMemory memory;
    double latency_s = 0.0;     // its command's view sent to received, wall s
    std::int64_t commands = 0;  // commands taken and used
    std::int64_t held = 0;      // steps held still for want of any command (running free)
    // Running free: its command acts only while its view is at most this old, s (the delay its
    // safety filter allowed for; 0 = no bound), and the steps it stood still once it was older.
    double valid_for = 0.0;
    std::int64_t expired = 0;
    // The views sent it lately, by step: a command must answer one of them (its view_sent_ns).
    std::array<SentView, 256> sent{};
  };
  struct Death {
    int agent;
    double t;     // simulated time the world saw it
    double wall;  // s since the run began
  };
  // What running over the network did, one entry per command applied.
  struct Stats {
    std::vector<double> step_s;     // lockstep: views out to the last command in, s
    std::vector<double> command_s;  // view sent to its command received, wall s
    std::vector<double> staleness;  // steps between the view a command answered and its use
  };

  // Start-up: every agent shows up, and no other world is on the domain. 0, or the exit code.
  int wait_for_agents();
  // Takes every agent's heartbeats and commands; `step` is the world's.
  void poll(std::int64_t step);
  void take_heartbeats(Link& l, int i);
  void take_commands(Link& l, int i, std::int64_t step);
  // Agents whose heartbeats stopped for --liveness-timeout fail (a fault nobody is told of);
  // in lockstep an agent that has answered this step is not waited on. True when one died.
  bool detect_deaths();
  void publish_view(std::size_t i);
  void publish_status(bool done);
  // One step's decisions: views out, commands in (all of them in lockstep; what is there when
  // the step's time is up running free), supplied to the simulation. False when interrupted.
  bool exchange();
  bool await_commands(std::int64_t step);  // lockstep
  bool await_tick(std::int64_t step);      // free-running
  void supply(std::int64_t step);
  // What the run over DDS did, gathered once at its end.
  struct Account {
    Json lost = Json::array(), silent = Json::array();  // agent ids: died; never commanded
    Json contested = Json::array();  // the world's topics that another writer wrote on
    Json rejected;                   // samples dropped, by why
    std::int64_t held = 0;           // agent-steps without a command
    std::int64_t expired = 0;        // agent-steps stopped: the command outlived its view
    std::uint64_t agents_dropped = 0;
    std::string problem;  // why the run is not completed ("" = nothing lost)
    Json step_latency, command_latency, latency_periods, staleness, staleness_s;
  };
  Account account();                         // also adds the readers' foreign samples to rejected_
  Json summary_dds(const Account& a) const;  // summary.json's `dds`
  Json dds_record(const Account& a, double wall) const;  // dds.json
  void print_result(const Account& a, const Json& summary, double wall) const;
  // The record: summary.json (with its `dds` block), dds.json; the console; the exit code.
  int finish(bool stopped);

  const WorldOptions& options_;
  const CommonOptions& common_;
  const Model& model_;
  const std::size_t agents_;
  const std::filesystem::path out_;
  RunWriter writer_;
  Simulation sim_;
  const std::int64_t started_ns_;
  Domain domain_;
  dds_entity_t participants_ = 0;  // the built-in reader of discovered participants
  std::vector<Link> links_;
  WaitSet waitset_;
  Writer<WorldStatusMsg> status_;
  Heartbeater heartbeat_;
  RosClockTf ros_;       // rt/clock and rt/tf, each recorded step
  Rejections rejected_;  // samples the world dropped (the agents report theirs in heartbeats)
  // Scratch of observe_agent and the view's message, reused every step.
  std::vector<Message> inbox_;
  std::vector<SensedObstacle> obstacles_;
  std::vector<SensedAgent> sensed_;
  ViewScratch scratch_;
  Stats stats_;
  std::vector<Death> deaths_;
  double run_start_ = 0.0;
  double tick_ = 0.0;  // free-running: mono_s() at which the current step's time is up
};

}  // namespace cohort::dds
