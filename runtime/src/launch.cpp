// `cohort launch`: the world and one agent process per robot on this machine, all in one process
// group of their own; stops every one of them when the world is done, when any of them dies
// unexpectedly, and on Ctrl-C or SIGTERM. With PR_SET_PDEATHSIG the children also go when launch
// itself is killed.
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <optional>
#include <random>
#include <sstream>
#include <thread>

#include "cohort/io/output_dir.hpp"
#include "common.hpp"
#include "external.hpp"
#include "security.hpp"

namespace cohort::dds {
namespace {

struct Child {
  std::string name;  // "world" or the agent id
  pid_t pid = -1;
  bool running = false;
  int status = 0;
  bool kill_expected = false;
};

std::string describe(int status) {
  if (WIFEXITED(status)) return "exited with " + std::to_string(WEXITSTATUS(status));
  if (WIFSIGNALED(status)) return std::string("killed by signal ") + strsignal(WTERMSIG(status));
  return "stopped";
}

pid_t spawn(const std::vector<std::string>& args, pid_t group) {
  std::vector<char*> argv;
  argv.reserve(args.size() + 1);
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  const pid_t parent = getpid();
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error(std::string("fork: ") + std::strerror(errno));
  if (pid == 0) {
    setpgid(0, group);  // 0: a group of its own (the first child's pid becomes the group)
    prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (getppid() != parent) _exit(127);  // launch died before the line above
    signal(SIGINT, SIG_DFL);
    signal(SIGTERM, SIG_DFL);
    execv(argv[0], argv.data());
    std::fprintf(stderr, "launch: cannot run %s: %s\n", argv[0], std::strerror(errno));
    _exit(127);
  }
  setpgid(pid, group == 0 ? pid : group);  // also from here, so there is no race with exec
  return pid;
}

}  // namespace

int run_launch(const LaunchOptions& options) {
  install_stop_handlers();
  CommonOptions common = options.common;
  // A run id of its own: its world and agents never exchange a sample with another run's.
  if (options.fresh_run_id) {
    std::random_device rd;
    char id[20];
    std::snprintf(id, sizeof(id), "%08x%08x", rd(), rd());
    common.network.run_id = id;
  }
  if (const std::string bad = check_run_id(common.network.run_id); !bad.empty()) {
    std::cerr << "error: launch: " << bad << '\n';
    return 2;
  }
  Model model;
  try {
    model = load(common);
    // The world's --out, by the output rules, before any process starts (output_dir.hpp).
    check_output_dir(options.out_dir.empty() ? std::filesystem::path("out") / model.spec.name
                                             : std::filesystem::path(options.out_dir));
  } catch (const ScenarioError& e) {
    std::cerr << "error: " << e.what() << '\n';
    return 2;
  } catch (const std::runtime_error& e) {
    std::cerr << "error: " << e.what() << '\n';
    return 2;
  }
  // --kill ID@T
  struct Kill {
    int agent;
    double t;
    bool done = false;
  };
  std::vector<Kill> kills;
  for (const std::string& k : options.kills) {
    const auto at = k.rfind('@');
    const int agent = at == std::string::npos ? -1 : find_agent(model, k.substr(0, at));
    double t = 0;
    try {
      t = at == std::string::npos ? 0.0 : std::stod(k.substr(at + 1));
    } catch (const std::exception&) {
      t = -1;
    }
    if (agent < 0 || t < 0) {
      std::cerr << "error: --kill " << k << ": expected AGENT_ID@SECONDS with an agent of "
                << model.spec.name << '\n';
      return 2;
    }
    kills.push_back({agent, t});
  }

  // With DDS Security every process needs its own enclave: check them all before starting any.
  if (!common.network.security.empty()) {
    std::vector<std::string> names{"world"};
    if (!options.kills.empty()) names.emplace_back("launch");
    // An external agent's enclave is its outside controller's to load, not a process of launch.
    const std::vector<std::uint8_t> external = external_agents(model);
    for (std::size_t i = 0; i < model.ids.size(); ++i) {
      if (external[i] == 0) names.push_back(ros_name(model.ids[i]));
    }
    for (const std::string& name : names) {
      const std::filesystem::path dir =
          std::filesystem::path(common.network.security) / "enclaves" / "cohort" / name;
      if (!std::filesystem::exists(dir / "permissions.p7s")) {
        std::cerr << "error: launch: --security " << common.network.security << " has no enclave "
                  << enclave_path(name) << " for " << model.spec.name
                  << "; make it with `cohort keys " << common.network.security << " "
                  << common.scenario << "`\n";
        return 2;
      }
    }
  }
  // Unicast discovery on loopback gives each process a participant index, 0-119.
  const int processes = model.agent_count + 1 + (kills.empty() ? 0 : 1);
  const char* uri = std::getenv("CYCLONEDDS_URI");
  if (common.network.iface == "lo" && (uri == nullptr || *uri == '\0') && processes > 120) {
    std::cerr << "error: " << model.spec.name << " needs " << processes
              << " DDS participants; on loopback one machine and domain take at most 120 (run "
                 "agents on more machines: docs/distributed.md)\n";
    return 2;
  }

  std::vector<std::string> shared;
  shared.push_back(common.scenario);
  for (const std::string& s : common.overrides) shared.insert(shared.end(), {"--set", s});
  shared.insert(shared.end(), {"--domain", std::to_string(common.network.domain), "--iface",
                               common.network.iface});
  for (const std::string& p : common.network.peers) shared.insert(shared.end(), {"--peer", p});
  shared.insert(shared.end(), {"--run-id", common.network.run_id});
  if (!common.network.security.empty()) {
    shared.insert(shared.end(), {"--security", common.network.security});
  }
  const auto num = [](double x) {
    std::ostringstream o;
    o << x;
    return o.str();
  };
  shared.insert(shared.end(),
                {"--heartbeat-period", num(common.heartbeat_period), "--liveness-timeout",
                 num(common.liveness_timeout), "--startup-timeout", num(common.startup_timeout)});
  if (common.lockstep) shared.emplace_back("--lockstep");

  std::vector<Child> children;
  const auto stop_all = [&](int signal_number) {
    if (!children.empty() && children.front().pid > 0) kill(-children.front().pid, signal_number);
  };
  const auto reap = [&](bool block) {
    int reaped = 0;
    for (Child& c : children) {
      if (!c.running) continue;
      int st = 0;
      const pid_t r = waitpid(c.pid, &st, block ? 0 : WNOHANG);
      if (r == c.pid) {
        c.running = false;
        c.status = st;
        ++reaped;
      }
    }
    return reaped;
  };
  const auto running = [&] {
    int r = 0;
    for (const Child& c : children) r += c.running ? 1 : 0;
    return r;
  };
  // Everything still running: SIGTERM to the group, then SIGKILL after a grace period.
  const auto shut_down = [&](double grace) {
    stop_all(SIGTERM);
    const double until = mono_s() + grace;
    while (running() > 0 && mono_s() < until) {
      reap(false);
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    if (running() > 0) stop_all(SIGKILL);
    reap(true);
  };

  try {
    std::vector<std::string> world{options.self, "world"};
    world.insert(world.end(), shared.begin(), shared.end());
    if (!options.out_dir.empty()) world.insert(world.end(), {"--out", options.out_dir});
    if (options.quiet) world.emplace_back("--quiet");
    if (options.check) world.emplace_back("--check");
    world.insert(world.end(), {"--rate", num(options.rate)});
    children.push_back({"world", spawn(world, 0), true});
    const pid_t group = children.front().pid;
    const std::vector<std::uint8_t> external = external_agents(model);
    for (int i = 0; i < model.agent_count; ++i) {
      if (external[static_cast<std::size_t>(i)] != 0) continue;  // its controller is outside
      std::vector<std::string> agent{options.self, "agent"};
      agent.insert(agent.end(), shared.begin(), shared.end());
      agent.insert(agent.end(), {"--id", std::to_string(i), "--rate", num(options.rate), "--hold",
                                 num(options.hold)});
      children.push_back({model.ids[static_cast<std::size_t>(i)], spawn(agent, group), true});
    }
  } catch (const std::exception& e) {
    std::cerr << "error: launch: " << e.what() << '\n';
    shut_down(1.0);
    return 1;
  }
  if (!options.quiet) {
    std::cerr << "launch: world and " << children.size() - 1 << " agents started (process group "
              << children.front().pid << ", DDS domain " << common.network.domain << ", run id "
              << common.network.run_id
              << (common.network.security.empty() ? "" : ", DDS Security on") << ")\n";
  }

  // Listens to the world's clock only to time the kills.
  std::unique_ptr<Domain> domain;
  std::unique_ptr<Reader<WorldStatusMsg>> status;
  if (!kills.empty()) {
    domain = std::make_unique<Domain>(common.network, "", "launch");
    status = std::make_unique<Reader<WorldStatusMsg>>(
        *domain, &cohort_msgs_msg_dds__WorldStatus__desc, kWorldStatusTopic, Profile::kLatest);
  }

  int result = 0;
  while (true) {
    if (g_stop.load()) {
      // The world finishes its step and writes the run ("status": "interrupted"): it gets the
      // time that takes, the agents only the usual grace.
      std::cerr << "launch: interrupted: stopping every process\n";
      stop_all(g_stop_signal.load() == SIGINT ? SIGINT : SIGTERM);  // the world's summary names it
      const double until = mono_s() + 60.0;
      while (children.front().running && mono_s() < until) {
        reap(false);
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
      }
      shut_down(2.0);
      return 130;
    }
    if (status) {
      double t = -1;
      status->take([&](const WorldStatusMsg& s) { t = std::max(t, s.t); });
      for (Kill& k : kills) {
        if (k.done || t < k.t) continue;
        Child& c = children[static_cast<std::size_t>(k.agent) + 1];
        c.kill_expected = true;
        k.done = true;
        kill(c.pid, SIGKILL);
        if (!options.quiet) {
          std::cerr << "launch: killed agent " << c.name << " (pid " << c.pid << ") at t = " << t
                    << " s\n";
        }
      }
    }
    reap(false);
    const Child& w = children.front();
    if (!w.running) {
      result = WIFEXITED(w.status) ? WEXITSTATUS(w.status) : 1;
      if (result != 0) {
        std::cerr << "launch: the world " << describe(w.status) << ": stopping every process\n";
        shut_down(2.0);
        return result;
      }
      break;
    }
    const Child* died = nullptr;
    for (std::size_t k = 1; k < children.size(); ++k) {
      // An agent leaves with 0 only after the world's `done`; anything else is a death.
      const Child& c = children[k];
      const bool clean = WIFEXITED(c.status) && WEXITSTATUS(c.status) == 0;
      if (!c.running && !c.kill_expected && !clean) died = &c;
    }
    if (died != nullptr) {
      std::cerr << "launch: agent " << died->name << " " << describe(died->status)
                << ": stopping every process\n";
      shut_down(2.0);
      return 1;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  // The world is done: the agents leave on its `done`; whoever does not is stopped.
  const double until = mono_s() + 5.0;
  while (running() > 0 && mono_s() < until) {
    reap(false);
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  if (running() > 0) {
    if (!options.quiet) std::cerr << "launch: " << running() << " agents still running: stopped\n";
    shut_down(2.0);
  }
  return result;
}

}  // namespace cohort::dds
