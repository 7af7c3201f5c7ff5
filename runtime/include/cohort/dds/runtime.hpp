#pragma once
// The distributed runtime (docs/distributed.md): the same scenario as `cohort run`, with one
// process per robot talking over Eclipse Cyclone DDS.
//   world:  owns time, physics and sensors; publishes each agent's sensor view, integrates the
//           commands it receives, writes the run's record (the outputs of `cohort run`).
//   agent:  one robot; hears its in-neighbours' states and its own sensor view, runs the
//           library's per-agent decide and publishes its state, command and heartbeats.
//   launch: starts the world and one agent per robot on this machine and stops them all.
// Each returns the process exit code: 0 done, 1 the run failed, 2 bad input or usage.

#include <string>
#include <vector>

namespace cohort::dds {

// How a process joins the DDS domain.
struct NetworkOptions {
  int domain = 0;  // DDS domain id (0-232): separate runs on one network use separate ids
  // Network interface. "lo" (the default): this machine only, unicast discovery over loopback.
  // Any other name: that interface, with multicast discovery (across machines). Ignored when
  // CYCLONEDDS_URI is set (the configuration is then entirely the user's).
  std::string iface = "lo";
  std::vector<std::string> peers;  // unicast discovery peers (addresses), on top of multicast
  // The run's identity: its samples travel in DDS partition cohort_<run_id>, so two runs on one
  // domain never exchange a sample. 1-64 of [A-Za-z0-9_-]; launch draws a fresh one per run.
  std::string run_id = "cohort";
  // A keystore made by `cohort keys` (docs/security.md): "" = no DDS Security. With one, each
  // process authenticates with its own certificate and may write only its own topics.
  std::string security;
};

struct CommonOptions {
  std::string scenario;
  std::vector<std::string> overrides;  // --set KEY=VALUE
  bool lockstep = false;               // world steps only once every live agent's command is in
  NetworkOptions network;
  double heartbeat_period = 0.1;  // s of wall time between process heartbeats
  double liveness_timeout = 2.0;  // s of wall time without a heartbeat: the process is dead
  double startup_timeout = 60.0;  // s to wait for every process to show up
};

struct WorldOptions {
  CommonOptions common;
  std::string out_dir;  // "" = out/<scenario name>
  bool quiet = false;
  bool check = false;  // exit 1 unless the scenario's expectations hold
  double rate = 1.0;   // free-running: simulated seconds per wall second
};

struct AgentOptions {
  CommonOptions common;
  std::string id;  // agent id (or index)
  // Free-running with the safety filter (docs/safety.md, "Delay"): the world's simulated seconds
  // per wall second (to turn a view's age on the wall clock into simulated time), and the hold,
  // simulated s: how long after its decision a command may still act (the way back to the world
  // and the wait for the next decision). Each command is filtered for the view's age + hold and
  // acts no longer than that.
  double rate = 1.0;
  double hold = 0.2;
};

struct LaunchOptions {
  CommonOptions common;
  std::string out_dir;
  bool quiet = false;
  bool check = false;
  double rate = 1.0;
  double hold = 0.2;  // each agent's AgentOptions::hold
  // Faults for real: SIGKILL agent ID once the world's time reaches T ("ID@T"); these deaths are
  // expected, any other death of a process stops the run.
  std::vector<std::string> kills;
  std::string self;          // path of the cohort executable (argv[0] resolved)
  bool fresh_run_id = true;  // draw a run id of its own (no --run-id given)
};

// What a ROS 2 tool would see: the topics and types published on the domain.
struct TopicsOptions {
  NetworkOptions network;
  double seconds = 3.0;  // how long to listen to discovery
  // A pose topic to print as well, as ROS 2 names it (/cohort/<id>/pose) or DDS does
  // (rt/cohort/<id>/pose), read with ROS 2's default QoS as `ros2 topic echo` would: one line
  // per sample, "sec.nanosec frame x y z". No sample in `seconds`: a line saying why, exit 1.
  std::string echo;
};

// `cohort keys DIR [SCENARIO]`: a DDS Security keystore (docs/security.md).
struct KeysOptions {
  std::string dir;
  CommonOptions common;  // its scenario ("" = the CAs, governance and launch's enclave only)
  bool quiet = false;
};

// A process that forges samples on a run's topics, for the tests of docs/security.md (hidden).
struct RogueOptions {
  CommonOptions common;
  // state | command | heartbeat | done: what it forges, as `target` (an agent id; the world for
  // done) would have written it: future steps, huge values, a replayed step, the run's end.
  std::string forge;
  std::string target;
  std::string enclave;   // with --security: whose identity it uses ("" = none: no credentials)
  double seconds = 5.0;  // how long to keep forging
};

int run_world(const WorldOptions& options);
int run_keys(const KeysOptions& options);
int run_rogue(const RogueOptions& options);
// Prints one line per topic seen: DDS topic, DDS type, and the ROS 2 names they map to.
int run_topics(const TopicsOptions& options);
int run_agent(const AgentOptions& options);
int run_launch(const LaunchOptions& options);

}  // namespace cohort::dds
