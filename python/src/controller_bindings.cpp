// The controllers on their own, for a loop of the caller's (or a real robot): each function calls
// the library's own code, so it gives the simulator's bits. Messages are built the way the
// simulator builds them from what the caller passes.
#include <pybind11/stl.h>

#include <limits>
#include <string>
#include <vector>

#include "bindings.hpp"
#include "cohort/agent.hpp"
#include "cohort/avoidance/apf.hpp"
#include "cohort/control/consensus.hpp"
#include "cohort/control/switching.hpp"

namespace cohort::python {
namespace {

Switching to_switching(const std::string& name) {
  for (const Switching s : {Switching::kSign, Switching::kSaturation, Switching::kTanh}) {
    if (name == to_string(s)) return s;
  }
  throw py::value_error("switching must be sign, saturation or tanh, not \"" + name + "\"");
}

void require_positive_eps(Switching kind, double eps) {
  if (kind != Switching::kSign && !(eps > 0.0)) {
    throw py::value_error("boundary_layer must be > 0 with saturation or tanh");
  }
}

// What a neighbour that holds a formation slot sends (or a reference, with offset 0): counted
// by (7)/(15).
std::vector<Message> formation_inbox(const py::object& positions, const py::object& offsets) {
  const std::vector<Vec3> p = to_vec3s(positions, "neighbour_positions");
  const std::vector<Vec3> h = to_vec3s(offsets, "neighbour_offsets");
  if (!offsets.is_none() && h.size() != p.size()) {
    throw py::value_error("neighbour_offsets must have as many rows as neighbour_positions");
  }
  std::vector<Message> inbox(p.size());
  for (std::size_t j = 0; j < p.size(); ++j) {
    inbox[j].sender = static_cast<int>(j);
    inbox[j].role = Role::kLeader;
    inbox[j].control = ControlLaw::kFormation;
    inbox[j].position = p[j];
    if (!h.empty()) inbox[j].offset = h[j];
  }
  return inbox;
}

// What a leader or follower sends: counted by (13)/(16).
std::vector<Message> containment_inbox(const py::object& positions) {
  const std::vector<Vec3> p = to_vec3s(positions, "neighbour_positions");
  std::vector<Message> inbox(p.size());
  for (std::size_t j = 0; j < p.size(); ++j) {
    inbox[j].sender = static_cast<int>(j);
    inbox[j].role = Role::kFollower;
    inbox[j].control = ControlLaw::kContainment;
    inbox[j].position = p[j];
  }
  return inbox;
}

ApfSpec apf_spec(double k_rep, double d_safe, double d_max, double d_min) {
  if (!(k_rep > 0.0) || !(d_max > 0.0) || !(d_min > 0.0 && d_min < d_max) || !(d_safe >= 0.0)) {
    throw py::value_error("APF needs k_rep > 0, d_safe >= 0, d_max > 0 and 0 < d_min < d_max");
  }
  ApfSpec a;
  a.enabled = true;
  a.k_rep = k_rep;
  a.d_safe = d_safe;
  a.d_max = d_max;
  a.d_min = d_min;
  return a;
}

// (26)-(27) by the library's per-agent decision itself: an agent whose nominal law gives zero
// (goal law without a goal) and whose sensor reports the given obstacles and bodies; the
// decision's avoidance term is the sum of APF forces the simulator adds to u.
py::tuple apf_repulsion(const DoubleArray& position, double radius,
                        const py::object& obstacle_distances, const py::object& obstacle_normals,
                        const py::object& agent_positions, const py::object& agent_radii,
                        double k_rep, double d_safe, double d_max, double d_min, int index,
                        const py::object& agent_indices) {
  ControlProfile profile;
  profile.apf = apf_spec(k_rep, d_safe, d_max, d_min);

  std::vector<SensedObstacle> obstacles;
  const std::vector<Vec3> normals = to_vec3s(obstacle_normals, "obstacle_normals");
  if (!obstacle_distances.is_none()) {
    const auto d = DoubleArray::ensure(obstacle_distances);
    if (!d || d.ndim() != 1 || static_cast<std::size_t>(d.shape(0)) != normals.size()) {
      throw py::value_error("obstacle_distances must have shape (K,) with obstacle_normals (K, 3)");
    }
    obstacles.resize(normals.size());
    for (std::size_t k = 0; k < normals.size(); ++k) {
      obstacles[k] = {static_cast<int>(k), d.data()[k], normals[k]};
    }
  } else if (!normals.empty()) {
    throw py::value_error("obstacle_normals given without obstacle_distances");
  }

  const std::vector<Vec3> bodies = to_vec3s(agent_positions, "agent_positions");
  std::vector<SensedAgent> agents(bodies.size());
  std::vector<double> radii(bodies.size(), radius);
  if (!agent_radii.is_none()) {
    const auto r = DoubleArray::ensure(agent_radii);
    if (!r || r.ndim() != 1 || static_cast<std::size_t>(r.shape(0)) != bodies.size()) {
      throw py::value_error("agent_radii must have shape (M,) with agent_positions (M, 3)");
    }
    std::copy(r.data(), r.data() + r.shape(0), radii.begin());
  }
  std::vector<int> indices(bodies.size());
  for (std::size_t j = 0; j < bodies.size(); ++j) indices[j] = index + 1 + static_cast<int>(j);
  if (!agent_indices.is_none()) indices = agent_indices.cast<std::vector<int>>();
  if (indices.size() != bodies.size()) {
    throw py::value_error("agent_indices must have one entry per row of agent_positions");
  }
  for (std::size_t j = 0; j < bodies.size(); ++j) agents[j] = {indices[j], bodies[j], radii[j]};

  AgentParams self;
  self.index = index;
  self.role = Role::kFollower;
  self.control = ControlLaw::kGoal;
  self.goal = nullptr;
  self.planar = false;
  profile.u_max = std::numeric_limits<double>::infinity();
  profile.radius = radius;
  self.profile = &profile;
  Observation obs;
  obs.position = to_vec3(position, "position");
  obs.obstacles = obstacles;
  obs.agents = agents;
  const Decision d = decide(self, initial_memory(self), obs);
  return py::make_tuple(from_vec3(d.avoidance), d.apf_clamped);
}

}  // namespace

void bind_controllers(py::module_& m) {
  const ControllerSpec gains;
  const ApfSpec apf;
  const char* default_switching = to_string(gains.switching);

  m.def(
      "formation_error",
      [](const DoubleArray& p, const DoubleArray& h, const py::object& positions,
         const py::object& offsets) {
        const std::vector<Message> inbox = formation_inbox(positions, offsets);
        return from_vec3(formation_error(to_vec3(p, "p"), to_vec3(h, "h"), inbox));
      },
      py::arg("p"), py::arg("h"), py::arg("neighbour_positions"),
      py::arg("neighbour_offsets") = py::none(), R"doc(
(7)/(15): xi_i = sum_j ((p_i - h_i) - (p_j - h_j)), over the neighbours agent i hears that hold a
formation slot, and over its references (virtual target, path-driven leader) with h_j = 0.

p, h: (3,) own position and offset h_i, m. neighbour_positions: (M, 3) p_j. neighbour_offsets:
(M, 3) h_j (zeros, or None, for references). Returns xi, (3,) float64.
)doc");

  m.def(
      "containment_error",
      [](const DoubleArray& p, const py::object& positions) {
        const std::vector<Message> inbox = containment_inbox(positions);
        return from_vec3(containment_error(to_vec3(p, "p"), inbox));
      },
      py::arg("p"), py::arg("neighbour_positions"), R"doc(
(13)/(16): zeta_i = sum_j (p_i - p_j) over the leaders and followers agent i hears (virtual
targets do not count: leave them out). p: (3,); neighbour_positions: (M, 3). Returns (3,).
)doc");

  m.def(
      "consensus_control",
      [](const DoubleArray& error, double k, double c, const std::string& switching,
         double boundary_layer) {
        const Switching kind = to_switching(switching);
        require_positive_eps(kind, boundary_layer);
        return from_vec3(consensus_control(to_vec3(error, "error"), k, c, kind, boundary_layer));
      },
      py::arg("error"), py::arg("k"), py::arg("c"), py::arg("switching") = default_switching,
      py::arg("boundary_layer") = gains.boundary_layer, R"doc(
(9)/(14): u = -k e - c s(e), with s the switching term ("sign": sgn element-wise, sgn(0) = 0;
"saturation": sat(e / boundary_layer); "tanh": tanh(e / boundary_layer)). Returns (3,).
)doc");

  m.def(
      "switching_term",
      [](const DoubleArray& x, const std::string& switching, double boundary_layer) {
        const Switching kind = to_switching(switching);
        require_positive_eps(kind, boundary_layer);
        return from_vec3(switching_term(to_vec3(x, "x"), kind, boundary_layer));
      },
      py::arg("x"), py::arg("switching") = default_switching,
      py::arg("boundary_layer") = gains.boundary_layer,
      "The switching term of (9)/(14): sgn(x), sat(x/eps) or tanh(x/eps), element-wise. (3,).");

  m.def(
      "formation_control",
      [](const DoubleArray& p, const DoubleArray& h, const py::object& positions,
         const py::object& offsets, double k_f, double gamma, const std::string& switching,
         double boundary_layer) {
        const Switching kind = to_switching(switching);
        require_positive_eps(kind, boundary_layer);
        const std::vector<Message> inbox = formation_inbox(positions, offsets);
        const Vec3 xi = formation_error(to_vec3(p, "p"), to_vec3(h, "h"), inbox);
        return from_vec3(consensus_control(xi, k_f, gamma, kind, boundary_layer));
      },
      py::arg("p"), py::arg("h"), py::arg("neighbour_positions"),
      py::arg("neighbour_offsets") = py::none(), py::arg("k_f") = gains.k_f,
      py::arg("gamma") = gains.gamma, py::arg("switching") = default_switching,
      py::arg("boundary_layer") = gains.boundary_layer, R"doc(
The formation law (7)/(15) + (9) of agent i: u_i = -k_f xi_i - gamma s(xi_i), the nominal
velocity command before APF and the u_max bound (what the simulator computes for an agent with
control formation). Arguments as formation_error and consensus_control; the defaults are the
scenario defaults. Returns u, (3,) float64 in m/s.
)doc");

  m.def(
      "containment_control",
      [](const DoubleArray& p, const py::object& positions, double k_c, double mu,
         const std::string& switching, double boundary_layer) {
        const Switching kind = to_switching(switching);
        require_positive_eps(kind, boundary_layer);
        const std::vector<Message> inbox = containment_inbox(positions);
        const Vec3 zeta = containment_error(to_vec3(p, "p"), inbox);
        return from_vec3(consensus_control(zeta, k_c, mu, kind, boundary_layer));
      },
      py::arg("p"), py::arg("neighbour_positions"), py::arg("k_c") = gains.k_c,
      py::arg("mu") = gains.mu, py::arg("switching") = default_switching,
      py::arg("boundary_layer") = gains.boundary_layer, R"doc(
The containment law (13)/(16) + (14) of follower i: u_i = -k_c zeta_i - mu s(zeta_i), before APF
and the u_max bound. neighbour_positions: the leaders and followers it hears, (M, 3). Returns u,
(3,) float64 in m/s.
)doc");

  m.def(
      "apf_potential",
      [](double d, double k_rep, double d_max, double d_min) {
        return apf_potential(d, apf_spec(k_rep, 0.0, d_max, d_min));
      },
      py::arg("d"), py::arg("k_rep") = apf.k_rep, py::arg("d_max") = apf.d_max,
      py::arg("d_min") = apf.d_min, R"doc(
(20)/(24): U = 1/2 k_rep (1/d - 1/d_max)^2 for 0 < d <= d_max, 0 beyond; below d_min continued
linearly with the force at d_min. d: effective distance, m.
)doc");

  m.def(
      "apf_force",
      [](double d, const DoubleArray& grad, double k_rep, double d_max, double d_min) {
        const ApfForce f =
            apf_force(d, to_vec3(grad, "grad_d"), apf_spec(k_rep, 0.0, d_max, d_min));
        return py::make_tuple(from_vec3(f.force), f.clamped);
      },
      py::arg("d"), py::arg("grad_d"), py::arg("k_rep") = apf.k_rep, py::arg("d_max") = apf.d_max,
      py::arg("d_min") = apf.d_min, R"doc(
One APF term, -grad U = k_rep (1/d - 1/d_max) (1/d^2) grad_d (docs/equations.md on why not the
report's squared bracket): zero beyond d_max, capped at its d_min value (direction kept) for
d <= d_min. grad_d: (3,) unit gradient of d, pointing towards the agent. Returns
(force (3,), clamped: bool, True when d <= d_min).
)doc");

  m.def("obstacle_effective_distance", &obstacle_effective_distance, py::arg("surface_distance"),
        py::arg("r_i"), py::arg("d_safe") = apf.d_safe,
        "(19): surface_distance - (r_i + d_safe), m.");
  m.def("agent_effective_distance", &agent_effective_distance, py::arg("center_distance"),
        py::arg("r_i"), py::arg("r_j"), py::arg("d_safe") = apf.d_safe,
        "(23): center_distance - (r_i + r_j + 2 d_safe), m.");

  m.def("apf_repulsion", &apf_repulsion, py::arg("position"), py::arg("radius") = 0.2,
        py::arg("obstacle_distances") = py::none(), py::arg("obstacle_normals") = py::none(),
        py::arg("agent_positions") = py::none(), py::arg("agent_radii") = py::none(),
        py::arg("k_rep") = apf.k_rep, py::arg("d_safe") = apf.d_safe, py::arg("d_max") = apf.d_max,
        py::arg("d_min") = apf.d_min, py::arg("index") = 0, py::arg("agent_indices") = py::none(),
        R"doc(
(26)-(27): the sum of APF forces on an agent at `position` (radius r_i, m) from what its sensor
reports, computed by the library's per-agent decision itself (the term the simulator adds to u
before the u_max bound).

obstacle_distances: (K,) signed distances from the agent's centre to each obstacle's surface
(a sphere: |p - c| - r_o); obstacle_normals: (K, 3) unit vectors from the obstacle towards the
agent. agent_positions: (M, 3) other bodies' centres; agent_radii: (M,) their radii (default:
radius). index / agent_indices: agent numbers that fix the push direction when two centres
coincide (default: index 0, the others 1..M). Bodies beyond d_max exert nothing.
Returns (force (3,) float64 in m/s, clamped: the number of terms at d <= d_min).
)doc");
}

}  // namespace cohort::python
