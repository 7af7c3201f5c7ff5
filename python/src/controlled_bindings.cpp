// A simulation whose chosen agents are decided in Python (docs/controllers.md): the library's
// Simulation with external decisions. Each step, every agent observes exactly as in `cohort run`;
// the agents of Python's groups get their observations as padded numpy arrays and Python returns
// their nominal commands; the rest decide in C++ (decide_into). Every command then goes through
// what follows a law for any law (after_law: APF, (28), (1), the safety filter) and the step is
// the library's.
#include <pybind11/stl.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "bindings.hpp"
#include "cohort/agent.hpp"
#include "cohort/control/law.hpp"
#include "cohort/io/summary.hpp"
#include "cohort/simulation.hpp"
#include "scenario.hpp"

namespace cohort::python {
namespace {

// The law a Python-decided agent stands for: its command is given, everything after it applies.
const Law& python_law() {
  static const Law kLaw = [] {
    Law law;
    law.name = "python";
    law.decide = [](const LawInput&, AgentMemory&) { return LawOutput{}; };
    return law;
  }();
  return kLaw;
}

// One agent's observation buffers, reused from step to step.
struct Seen {
  std::vector<Message> inbox;
  std::vector<SensedObstacle> obstacles;
  std::vector<SensedAgent> agents;
  Observation obs;
};

class ControlledSimulation {
 public:
  // `groups`: the agent indices of each Python-decided group (disjoint).
  ControlledSimulation(const PyScenario& scenario, const std::vector<std::vector<int>>& groups,
                       int threads)
      : scenario_(scenario), groups_(groups) {
    const Model& m = *scenario_.model;
    owner_.assign(static_cast<std::size_t>(m.agent_count), -1);
    for (std::size_t g = 0; g < groups_.size(); ++g) {
      for (const int i : groups_[g]) {
        if (i < 0 || i >= m.agent_count) throw py::value_error("agent index out of range");
        if (owner_[static_cast<std::size_t>(i)] >= 0) {
          throw py::value_error("an agent is matched by two controllers");
        }
        owner_[static_cast<std::size_t>(i)] = static_cast<int>(g);
      }
    }
    options_.threads = threads;
    options_.external_decisions = true;
    seen_.resize(static_cast<std::size_t>(m.agent_count));
    reset();
  }

  // A new run from t = 0 (the scenario's seed, or `seed`).
  void reset() {
    sim_ = std::make_unique<Simulation>(*scenario_.model, options_);
    sense();
  }

  // Group g's observation at t as padded arrays (rows in the group's agent order).
  py::dict observe(std::size_t g) const {
    if (g >= groups_.size()) throw py::index_error("no such group");
    const std::vector<int>& members = groups_[g];
    const auto n = static_cast<py::ssize_t>(members.size());
    std::size_t k_in = 0, k_obs = 0, k_body = 0;
    for (const int i : members) {
      const Observation& o = seen_[static_cast<std::size_t>(i)].obs;
      k_in = std::max(k_in, o.inbox.size());
      k_obs = std::max(k_obs, o.obstacles.size());
      k_body = std::max(k_body, o.agents.size());
    }
    const auto K = static_cast<py::ssize_t>(k_in), M = static_cast<py::ssize_t>(k_obs),
               B = static_cast<py::ssize_t>(k_body);
    py::array_t<std::int64_t> index(n);
    py::array_t<double> position({n, py::ssize_t{3}}), velocity({n, py::ssize_t{3}}),
        offset({n, py::ssize_t{3}});
    py::array_t<double> u_max(n), radius(n);
    py::array_t<std::int8_t> role(n);
    py::array_t<bool> in_mask({n, K});
    py::array_t<std::int64_t> in_sender({n, K});
    py::array_t<std::int8_t> in_role({n, K}), in_control({n, K});
    py::array_t<double> in_position({n, K, py::ssize_t{3}}), in_velocity({n, K, py::ssize_t{3}}),
        in_offset({n, K, py::ssize_t{3}});
    py::array_t<bool> ob_mask({n, M});
    py::array_t<std::int64_t> ob_id({n, M});
    py::array_t<double> ob_distance({n, M}), ob_normal({n, M, py::ssize_t{3}});
    py::array_t<bool> bo_mask({n, B});
    py::array_t<std::int64_t> bo_id({n, B});
    py::array_t<double> bo_position({n, B, py::ssize_t{3}}), bo_radius({n, B});
    // Zero-filled, then each agent's rows written.
    for (py::array* a : std::initializer_list<py::array*>{
             &in_mask, &in_sender, &in_role, &in_control, &in_position, &in_velocity, &in_offset,
             &ob_mask, &ob_id, &ob_distance, &ob_normal, &bo_mask, &bo_id, &bo_position,
             &bo_radius}) {
      if (a->nbytes() > 0) std::memset(a->mutable_data(), 0, static_cast<std::size_t>(a->nbytes()));
    }
    const auto put3 = [](double* at, const Vec3& v) {
      at[0] = v.x;
      at[1] = v.y;
      at[2] = v.z;
    };
    const Model& m = *scenario_.model;
    for (py::ssize_t r = 0; r < n; ++r) {
      const auto i = static_cast<std::size_t>(members[static_cast<std::size_t>(r)]);
      const Observation& o = seen_[i].obs;
      const AgentParams& a = m.agents[i];
      index.mutable_at(r) = static_cast<std::int64_t>(i);
      put3(position.mutable_data(r, 0), o.position);
      put3(velocity.mutable_data(r, 0), o.velocity);
      put3(offset.mutable_data(r, 0), sim_->next_memory()[i].offset);
      u_max.mutable_at(r) = a.u_max();
      radius.mutable_at(r) = a.radius();
      role.mutable_at(r) = static_cast<std::int8_t>(a.role);
      for (std::size_t k = 0; k < o.inbox.size(); ++k) {
        const Message& msg = o.inbox[k];
        const auto c = static_cast<py::ssize_t>(k);
        in_mask.mutable_at(r, c) = true;
        in_sender.mutable_at(r, c) = msg.sender;
        in_role.mutable_at(r, c) = static_cast<std::int8_t>(msg.role);
        in_control.mutable_at(r, c) = static_cast<std::int8_t>(msg.control);
        put3(in_position.mutable_data(r, c, 0), msg.position);
        put3(in_velocity.mutable_data(r, c, 0), msg.velocity);
        put3(in_offset.mutable_data(r, c, 0), msg.offset);
      }
      for (std::size_t k = 0; k < o.obstacles.size(); ++k) {
        const auto c = static_cast<py::ssize_t>(k);
        ob_mask.mutable_at(r, c) = true;
        ob_id.mutable_at(r, c) = o.obstacles[k].obstacle;
        ob_distance.mutable_at(r, c) = o.obstacles[k].distance;
        put3(ob_normal.mutable_data(r, c, 0), o.obstacles[k].normal);
      }
      for (std::size_t k = 0; k < o.agents.size(); ++k) {
        const auto c = static_cast<py::ssize_t>(k);
        bo_mask.mutable_at(r, c) = true;
        bo_id.mutable_at(r, c) = o.agents[k].index;
        put3(bo_position.mutable_data(r, c, 0), o.agents[k].position);
        bo_radius.mutable_at(r, c) = o.agents[k].radius;
      }
    }
    const ControllerSpec& gains = m.profiles.front().gains;
    py::dict d;
    d["t"] = sim_->state().t;
    d["dt"] = m.spec.dt;
    d["index"] = index;
    d["position"] = position;
    d["velocity"] = velocity;
    d["offset"] = offset;
    d["role"] = role;
    d["u_max"] = u_max;
    d["radius"] = radius;
    d["inbox_mask"] = in_mask;
    d["inbox_sender"] = in_sender;
    d["inbox_role"] = in_role;
    d["inbox_control"] = in_control;
    d["inbox_position"] = in_position;
    d["inbox_velocity"] = in_velocity;
    d["inbox_offset"] = in_offset;
    d["obstacle_mask"] = ob_mask;
    d["obstacle_id"] = ob_id;
    d["obstacle_distance"] = ob_distance;
    d["obstacle_normal"] = ob_normal;
    d["body_mask"] = bo_mask;
    d["body_id"] = bo_id;
    d["body_position"] = bo_position;
    d["body_radius"] = bo_radius;
    d["gains"] = py::dict(py::arg("k_f") = gains.k_f, py::arg("gamma") = gains.gamma,
                          py::arg("k_c") = gains.k_c, py::arg("mu") = gains.mu,
                          py::arg("k_att") = gains.k_att,
                          py::arg("switching") = std::string(to_string(gains.switching)),
                          py::arg("boundary_layer") = gains.boundary_layer);
    return d;
  }

  // Takes the step: `commands[g]` is group g's (n, 3) nominal commands at t; the other agents
  // decide in C++. Returns false when the run was already over.
  bool act(const std::vector<DoubleArray>& commands) {
    if (commands.size() != groups_.size()) {
      throw py::value_error("one command array per controller group is needed");
    }
    for (std::size_t g = 0; g < groups_.size(); ++g) {
      const DoubleArray& c = commands[g];
      if (c.ndim() != 2 || c.shape(1) != 3 ||
          c.shape(0) != static_cast<py::ssize_t>(groups_[g].size())) {
        throw py::value_error("controller group " + std::to_string(g) + ": commands must be (" +
                              std::to_string(groups_[g].size()) + ", 3)");
      }
    }
    if (sim_->finished() || sim_->failed()) return false;
    const Model& m = *scenario_.model;
    const std::vector<AgentMemory>& memory = sim_->next_memory();
    const auto supply = [&](std::size_t i, const Command& c, const AgentMemory& next) {
      Simulation::Commitment k;
      k.u = c.u;
      k.xi_sq = norm_squared(c.xi);
      k.zeta_sq = norm_squared(c.zeta);
      k.apf_clamped = c.apf_clamped;
      k.filter = c.filter;
      sim_->supply(static_cast<int>(i), k, next);
    };
    // Python's groups: their commands, then what follows every law.
    for (std::size_t g = 0; g < groups_.size(); ++g) {
      const auto c = commands[g].unchecked<2>();
      for (std::size_t r = 0; r < groups_[g].size(); ++r) {
        const auto i = static_cast<std::size_t>(groups_[g][r]);
        const auto ri = static_cast<py::ssize_t>(r);
        const Vec3 u{c(ri, 0), c(ri, 1), c(ri, 2)};
        if (!std::isfinite(u.x) || !std::isfinite(u.y) || !std::isfinite(u.z)) {
          throw py::value_error("controller group " + std::to_string(g) +
                                ": a command is not finite (agent index " + std::to_string(i) +
                                ")");
        }
        AgentMemory next = memory[i];
        LawOutput out;
        out.u = u;
        const Command cmd =
            after_law(m.agents[i], memory[i], seen_[i].obs, python_law(), out, next);
        supply(i, cmd, next);
      }
    }
    // The others: the library's own decision.
    for (std::size_t i = 0; i < owner_.size(); ++i) {
      if (owner_[i] >= 0) continue;
      AgentMemory next;
      const Command cmd = decide_into(m.agents[i], memory[i], seen_[i].obs, next, {});
      supply(i, cmd, next);
    }
    sim_->commit_supplied();
    sim_->step();
    sense();
    return true;
  }

  const Simulation& sim() const { return *sim_; }
  Simulation& sim() { return *sim_; }
  std::size_t groups() const { return groups_.size(); }

 private:
  // Every agent's observation at t (what the step gives decide).
  void sense() {
    for (std::size_t i = 0; i < seen_.size(); ++i) {
      Seen& s = seen_[i];
      s.obs = sim_->observe_agent(static_cast<int>(i), s.inbox, s.obstacles, s.agents);
    }
  }

  PyScenario scenario_;
  std::vector<std::vector<int>> groups_;
  std::vector<int> owner_;  // [agents] the group deciding it, -1 = C++
  SimulationOptions options_;
  std::unique_ptr<Simulation> sim_;
  std::vector<Seen> seen_;
};

}  // namespace

void bind_controlled(py::module_& m) {
  py::class_<ControlledSimulation>(m, "_ControlledSimulation")
      .def(py::init<const PyScenario&, const std::vector<std::vector<int>>&, int>(),
           py::arg("scenario"), py::arg("groups"), py::arg("threads") = 0)
      .def("reset", &ControlledSimulation::reset)
      .def("observe", &ControlledSimulation::observe, py::arg("group"))
      .def("act", &ControlledSimulation::act, py::arg("commands"))
      .def_property_readonly("t", [](const ControlledSimulation& s) { return s.sim().state().t; })
      .def_property_readonly("steps",
                             [](const ControlledSimulation& s) { return s.sim().state().step; })
      .def_property_readonly("finished",
                             [](const ControlledSimulation& s) { return s.sim().finished(); })
      .def_property_readonly("failed",
                             [](const ControlledSimulation& s) { return s.sim().failed(); })
      .def_property_readonly(
          "positions",
          [](const ControlledSimulation& s) { return from_vec3s(s.sim().state().position); })
      .def_property_readonly(
          "velocities",
          [](const ControlledSimulation& s) { return from_vec3s(s.sim().state().velocity); })
      .def("summary", [](const ControlledSimulation& s) {
        Json j = summarize(s.sim(), 0.0);
        check_expectations(s.sim().model().spec, j);
        return to_python(j);
      });
}

}  // namespace cohort::python
