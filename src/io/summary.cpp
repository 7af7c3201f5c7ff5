#include "cohort/io/summary.hpp"

#include <algorithm>
#include <sstream>

namespace cohort {
namespace {

Json optional_number(const std::optional<double>& v) { return v ? Json(*v) : Json(nullptr); }

// The value at a dotted path ("safety.collisions", "containment.per_follower.0.inside").
const Json* find_path(const Json& root, const std::string& path) {
  const Json* node = &root;
  std::stringstream parts(path);
  std::string part;
  while (std::getline(parts, part, '.')) {
    if (node->is_object()) {
      const auto it = node->find(part);
      if (it == node->end()) return nullptr;
      node = &*it;
    } else if (node->is_array() && !part.empty() &&
               std::all_of(part.begin(), part.end(), [](char c) { return c >= '0' && c <= '9'; })) {
      const std::size_t k = std::stoul(part);
      if (k >= node->size()) return nullptr;
      node = &(*node)[k];
    } else {
      return nullptr;
    }
  }
  return node;
}

// Who collided with what: [agent id, agent or obstacle id] (the first 50).
Json collision_pairs(const Model& m, const SafetyRecord& safety) {
  Json out = Json::array();
  for (const auto& [i, j] : safety.collisions) {
    if (out.size() == 50) break;
    const std::string& other = j >= 0 ? m.ids[static_cast<std::size_t>(j)]
                                      : m.obstacle_ids[static_cast<std::size_t>(-1 - j)];
    out.push_back({m.ids[static_cast<std::size_t>(i)], other});
  }
  return out;
}

std::string number_text(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

}  // namespace

Json summarize(const Simulation& sim, double wall_time_s, const std::string& interrupted_by) {
  const Model& m = sim.model();
  const State& s = sim.state();
  const RunRecord& rec = sim.record();
  const StepMetrics& last = sim.metrics();
  Json j;
  j["scenario"] = m.spec.name;
  j["seed"] = m.spec.seed;
  j["dt"] = m.spec.dt;
  j["steps"] = s.step;
  j["sim_time"] = s.t;
  j["wall_time_s"] = wall_time_s;
  // How it ended: failed (the simulation's own stop), else interrupted when it did not reach its
  // end (a signal, or a caller that stopped stepping), else completed.
  const bool interrupted = !sim.failed() && !sim.finished();
  j["status"] = sim.failed() ? "failed" : interrupted ? "interrupted" : "completed";
  j["error"] = sim.failed() ? Json(sim.error()) : Json(nullptr);
  if (sim.failed()) {
    j["reason"] = sim.error();
  } else if (interrupted) {
    j["reason"] = interrupted_by.empty() ? std::string("stopped before its end")
                                         : "interrupted by " + interrupted_by;
  } else {
    j["reason"] = nullptr;
  }
  if (sim.failed()) {
    j["stopped"] = "error";
  } else if (interrupted) {
    j["stopped"] = "signal";
  } else if (s.step >= m.steps) {
    j["stopped"] = "duration";
  } else if (m.spec.stop.goals_reached && sim.goals_reached()) {
    j["stopped"] = "goals_reached";
  } else {
    j["stopped"] = "mission_done";
  }
  j["stopped_at"] = s.t;
  j["agents"] = {{"total", m.agent_count - m.targets},
                 {"leaders", m.leaders},
                 {"followers", m.followers},
                 {"targets", m.targets}};

  // Formation (2).
  const bool has_slots =
      std::any_of(m.reference.begin(), m.reference.end(), [](int r) { return r >= 0; });
  Json formation = {{"final_error", nullptr},
                    {"max_error", nullptr},
                    {"settling_time", nullptr},
                    {"slots", std::count_if(m.reference.begin(), m.reference.end(),
                                            [](int r) { return r >= 0; })},
                    {"final_xi_norm", last.xi_norm}};
  if (has_slots) {
    formation["final_error"] = last.formation_error;
    formation["max_error"] = rec.max_formation_error;
    if (last.formation_error <= m.spec.metrics.settling_tolerance) {
      formation["settling_time"] =
          rec.last_unsettled_t < 0.0 ? 0.0 : rec.last_unsettled_t + m.spec.dt;
    }
  }
  j["formation"] = formation;

  // Containment (4)/(12).
  const std::vector<FollowerContainment> contained = measure_containment(m, s, sim.links());
  Json per = Json::array();
  int inside = 0;
  for (const FollowerContainment& c : contained) {
    Json leaders = Json::array();
    for (int k : c.leaders) leaders.push_back(m.ids[static_cast<std::size_t>(k)]);
    per.push_back({{"id", m.ids[static_cast<std::size_t>(c.index)]},
                   {"inside", c.inside},
                   {"hull_distance", c.linked ? Json(c.hull_distance) : Json(nullptr)},
                   {"centroid_distance", c.linked ? Json(c.centroid_distance) : Json(nullptr)},
                   {"leaders", leaders}});
    inside += c.inside ? 1 : 0;
  }
  j["containment"] = {
      {"followers", contained.size()},
      {"followers_inside", inside},
      {"final_error", contained.empty() ? Json(nullptr) : Json(last.containment_error)},
      {"final_zeta_norm", last.zeta_norm},
      {"per_follower", per}};

  // Safety (5)-(6).
  const SafetyRecord& safety = rec.safety;
  j["safety"] = {{"min_obstacle_margin", optional_number(safety.min_obstacle_margin)},
                 {"min_agent_margin", optional_number(safety.min_agent_margin)},
                 {"obstacle_violations", safety.obstacle_violations.size()},
                 {"agent_violations", safety.agent_violations.size()},
                 {"collisions", safety.collisions.size()},
                 {"collision_pairs", collision_pairs(m, safety)},
                 {"filter", to_string(m.spec.safety.filter)},
                 {"filter_active", rec.filter_active},
                 {"filter_infeasible", rec.filter_infeasible_agent >= 0 ? 1 : 0},
                 {"filter_relaxed", rec.filter_relaxed},
                 {"apf_clamped", rec.apf_clamped}};

  // Navigation: agents that steer to a goal.
  int with_goal = 0;
  int reached = 0;
  std::optional<double> worst;
  for (const AgentParams& a : m.agents) {
    if (a.goal == nullptr) continue;
    ++with_goal;
    const double d = norm(s.position[static_cast<std::size_t>(a.index)] - *a.goal);
    if (d <= m.goal_tolerance[static_cast<std::size_t>(a.index)]) ++reached;
    if (!worst || d > *worst) worst = d;
  }
  j["navigation"] = {{"agents_with_goal", with_goal},
                     {"reached", reached},
                     {"max_final_distance", optional_number(worst)}};

  // Scaling (10)-(11).
  j["scaling"] = m.spec.scaling.enabled
                     ? Json{{"min_factor", rec.min_scale}, {"events", rec.scale_events}}
                     : Json(nullptr);

  // Faults and what the members made of them.
  if (!m.spec.faults.empty() || m.heartbeat_width > 0) {
    int injected = 0, detected = 0;
    std::optional<double> worst_delay;
    for (int i = 0; i < m.agent_count; ++i) {
      const auto ui = static_cast<std::size_t>(i);
      if (s.failed[ui] == 0) continue;
      ++injected;
      const double seen = rec.detected_at.empty() ? -1.0 : rec.detected_at[ui];
      if (seen < 0.0) continue;
      ++detected;
      const double delay = seen - m.fault_at[ui];
      if (!worst_delay || delay > *worst_delay) worst_delay = delay;
    }
    j["faults"] = {{"injected", injected},
                   {"detected", detected},
                   {"detection_delay_max", optional_number(worst_delay)},
                   {"reconfigurations", rec.reconfigurations.size()},
                   {"false_alarms", rec.false_alarms},
                   {"max_leaders_after_settle", rec.max_leaders_after_settle}};
  } else {
    j["faults"] = nullptr;
  }

  // The rescue mission (report §4): phases as the explorers went through them, and the outcome:
  // a lost robot is rescued when it ends inside its rescuers' hull and inside the safe zone.
  if (!m.missions.empty()) {
    Json phases = Json::array();
    phases.push_back({{"name", "allocation"}, {"t", 0.0}});
    const char* names[] = {"formation", "search", "rescue", "return", "done"};
    for (std::size_t k = 0; k < 5; ++k) {
      const double at = k == 4 ? rec.done_at : rec.phase_at[k];
      if (at >= 0.0) phases.push_back({{"name", names[k]}, {"t", at}});
    }
    const MissionPlan& plan = m.missions.front();
    int rescued = 0;
    for (const FollowerContainment& c : contained) {
      if (std::find(plan.lost.begin(), plan.lost.end(), c.index) == plan.lost.end()) continue;
      const Vec3& p = s.position[static_cast<std::size_t>(c.index)];
      const MissionSpec& ms = *m.spec.mission;
      const bool safe = std::hypot(p.x - ms.safe_zone.x, p.y - ms.safe_zone.y) <= ms.safe_radius;
      rescued += c.inside && safe ? 1 : 0;
    }
    const int lost = static_cast<int>(plan.lost.size());
    j["mission"] = {{"success", rescued == lost && safety.collisions.empty() && rec.done_at >= 0.0},
                    {"phases", phases},
                    {"rescued", rescued},
                    {"lost", lost}};
  } else {
    j["mission"] = nullptr;
  }

  Json assumptions = Json::array();
  for (const AssumptionCheck& c : m.assumptions) {
    assumptions.push_back({{"name", c.name},
                           {"applies", c.applies},
                           {"holds", c.holds},
                           {"allowed", c.allowed},
                           {"detail", c.detail}});
  }
  j["assumptions"] = assumptions;
  j["expect"] = {{"passed", true}, {"failed", Json::array()}};
  return j;
}

std::vector<std::string> check_expectations(const ScenarioSpec& spec, Json& summary) {
  std::vector<std::string> failures;
  if (summary.value("status", "") != "completed") {
    const Json& reason = summary.contains("reason") ? summary["reason"] : summary["error"];
    failures.push_back("the run did not complete: " +
                       (reason.is_string() ? reason.get<std::string>() : std::string("?")));
  }
  for (const ExpectCheck& c : spec.expect) {
    const Json* v = find_path(summary, c.path);
    if (v == nullptr || v->is_null()) {
      failures.push_back(c.path + " is " + (v ? "null" : "not in the summary"));
      continue;
    }
    if (c.equals) {
      const std::string text = v->is_string() ? v->get<std::string>() : v->dump();
      if (text != *c.equals) failures.push_back(c.path + " = " + text + ", expected " + *c.equals);
    }
    if (c.min || c.max) {
      if (!v->is_number() && !v->is_boolean()) {
        failures.push_back(c.path + " = " + v->dump() + " is not a number");
        continue;
      }
      const double x = v->is_boolean() ? (v->get<bool>() ? 1.0 : 0.0) : v->get<double>();
      if (c.min && x < *c.min) {
        failures.push_back(c.path + " = " + number_text(x) +
                           ", expected >= " + number_text(*c.min));
      }
      if (c.max && x > *c.max) {
        failures.push_back(c.path + " = " + number_text(x) +
                           ", expected <= " + number_text(*c.max));
      }
    }
  }
  Json failed = Json::array();
  for (const std::string& f : failures) failed.push_back(f);
  summary["expect"] = {{"passed", failures.empty()}, {"failed", failed}};
  return failures;
}

}  // namespace cohort
