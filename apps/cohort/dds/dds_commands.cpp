#include "dds_commands.hpp"

#include <unistd.h>

#include <climits>
#include <memory>
#include <string>

#include "cohort/dds/runtime.hpp"

namespace cohort::cli {

struct DdsCommands {
  CLI::App* world = nullptr;
  CLI::App* agent = nullptr;
  CLI::App* launch = nullptr;
  CLI::App* topics = nullptr;
  CLI::App* keys = nullptr;
  CLI::App* rogue = nullptr;
  dds::KeysOptions keys_options;
  dds::RogueOptions rogue_options;
  dds::TopicsOptions topics_options;
  dds::WorldOptions world_options;
  dds::AgentOptions agent_options;
  dds::LaunchOptions launch_options;
};

namespace {

// --hold, the same on `agent` and `launch` (which passes it to every agent).
void add_hold(CLI::App* c, double& hold) {
  c->add_option("--hold", hold,
                "Free-running with the safety filter: how long a command may act after its "
                "decision, simulated s (its margins cover the view's age plus this)")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 60.0));
}

void add_common(CLI::App* c, dds::CommonOptions& o) {
  c->add_option("scenario", o.scenario, "YAML file or built-in scenario name")->required();
  c->add_option("--set", o.overrides, "Override a value: KEY=VALUE (dotted path)");
  c->add_flag("--lockstep", o.lockstep,
              "Step only once every live agent's command for the step is in (reproduces run)");
  c->add_option("--domain", o.network.domain, "DDS domain id (0-232)")
      ->capture_default_str()
      ->check(CLI::Range(0, 232));
  c->add_option("--iface", o.network.iface,
                "Network interface: lo = this machine only; another = multicast discovery on it")
      ->capture_default_str();
  c->add_option("--peer", o.network.peers, "Unicast discovery peer address (repeatable)");
  c->add_option("--run-id", o.network.run_id,
                "The run's identity: its samples travel in DDS partition cohort_<id> "
                "(launch draws a fresh one)")
      ->capture_default_str();
  c->add_option("--security", o.network.security,
                "DDS Security keystore made by `cohort keys` (docs/security.md)");
  c->add_option("--heartbeat-period", o.heartbeat_period, "Process heartbeat period, s")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  c->add_option("--liveness-timeout", o.liveness_timeout,
                "Wall time without heartbeats after which a process counts as dead, s")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  c->add_option("--startup-timeout", o.startup_timeout, "Wait for every process to show up, s")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
}

std::string self_path(const char* argv0) {
  char buf[PATH_MAX];
  const ssize_t n = readlink("/proc/self/exe", buf, sizeof(buf) - 1);
  if (n > 0) return std::string(buf, static_cast<std::size_t>(n));
  return argv0;
}

}  // namespace

DdsCommands* add_dds_commands(CLI::App& app) {
  static DdsCommands commands;
  DdsCommands* d = &commands;
  d->world = app.add_subcommand(
      "world", "Over DDS: own time, physics and sensors of a scenario; write its record");
  add_common(d->world, d->world_options.common);
  d->world->add_option("--out", d->world_options.out_dir, "Output folder (default out/<name>)");
  d->world
      ->add_option("--rate", d->world_options.rate,
                   "Free-running: simulated seconds per wall second")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  d->world->add_flag("--quiet", d->world_options.quiet, "Print nothing but errors");
  d->world->add_flag("--check", d->world_options.check, "Exit 1 unless every expectation holds");

  d->agent = app.add_subcommand("agent", "Over DDS: one agent of a scenario, in this process");
  add_common(d->agent, d->agent_options.common);
  d->agent->add_option("--id", d->agent_options.id, "Agent id (or index)")->required();
  d->agent
      ->add_option("--rate", d->agent_options.rate,
                   "Free-running: the world's simulated seconds per wall second")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  add_hold(d->agent, d->agent_options.hold);

  d->launch = app.add_subcommand(
      "launch", "Over DDS: start the world and one process per agent, collect the record");
  add_common(d->launch, d->launch_options.common);
  d->launch->add_option("--out", d->launch_options.out_dir, "Output folder (default out/<name>)");
  d->launch
      ->add_option("--rate", d->launch_options.rate,
                   "Free-running: simulated seconds per wall second")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  add_hold(d->launch, d->launch_options.hold);
  d->launch->add_option("--kill", d->launch_options.kills,
                        "SIGKILL an agent's process at a simulated time: ID@SECONDS (repeatable)");
  d->launch->add_flag("--quiet", d->launch_options.quiet, "Print nothing but errors");
  d->launch->add_flag("--check", d->launch_options.check, "Exit 1 unless every expectation holds");

  d->keys = app.add_subcommand(
      "keys",
      "DDS Security: a keystore with both CAs and each process's own key (docs/security.md)");
  d->keys->add_option("dir", d->keys_options.dir, "Keystore folder (new, empty, or cohort's own)")
      ->required();
  d->keys->add_option("scenario", d->keys_options.common.scenario,
                      "YAML file or built-in scenario: an enclave for its world and every agent");
  d->keys->add_option("--set", d->keys_options.common.overrides,
                      "Override a value: KEY=VALUE (dotted path)");
  d->keys->add_flag("--quiet", d->keys_options.quiet, "Print nothing but errors");

  // Hidden (no group): forges samples on a run's topics, for the security tests.
  d->rogue = app.add_subcommand("rogue", "");
  d->rogue->group("");
  add_common(d->rogue, d->rogue_options.common);
  d->rogue->add_option("--forge", d->rogue_options.forge, "state|command|heartbeat|done|answer")
      ->required();
  d->rogue->add_option("--target", d->rogue_options.target, "Agent whose topic it forges");
  d->rogue->add_option("--enclave", d->rogue_options.enclave,
                       "With --security: the identity it uses (an enclave name)");
  d->rogue->add_option("--seconds", d->rogue_options.seconds, "How long to forge")
      ->check(CLI::PositiveNumber);

  d->topics = app.add_subcommand(
      "topics",
      "Over DDS: list the topics and types published on a domain, with their ROS 2 names");
  d->topics->add_option("--domain", d->topics_options.network.domain, "DDS domain id (0-232)")
      ->capture_default_str()
      ->check(CLI::Range(0, 232));
  d->topics->add_option("--iface", d->topics_options.network.iface, "Network interface")
      ->capture_default_str();
  d->topics->add_option("--peer", d->topics_options.network.peers, "Unicast discovery peer");
  d->topics->add_option("--echo", d->topics_options.echo,
                        "Also print the samples of this pose topic, as ROS 2 names it "
                        "(/cohort/ID/pose) or DDS does (rt/cohort/ID/pose), with ROS 2's default "
                        "QoS; exit 1 when none arrives");
  d->topics->add_option("--seconds", d->topics_options.seconds, "How long to listen")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  return d;
}

int dispatch_dds(CLI::App& app, DdsCommands* d, const char* argv0) {
  (void)app;
  if (d->world->parsed()) return dds::run_world(d->world_options);
  if (d->agent->parsed()) return dds::run_agent(d->agent_options);
  if (d->topics->parsed()) return dds::run_topics(d->topics_options);
  if (d->keys->parsed()) return dds::run_keys(d->keys_options);
  if (d->rogue->parsed()) return dds::run_rogue(d->rogue_options);
  if (d->launch->parsed()) {
    d->launch_options.self = self_path(argv0);
    d->launch_options.fresh_run_id = d->launch->get_option("--run-id")->count() == 0;
    return dds::run_launch(d->launch_options);
  }
  return -1;
}

}  // namespace cohort::cli
