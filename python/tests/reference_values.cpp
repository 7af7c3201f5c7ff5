// The C++ side of the Python binding tests: reads cases as JSON on stdin, computes each with the
// library's controller functions called directly (as tests/unit does), and writes the results as
// JSON (shortest round-trip numbers, so both sides compare to the last bit).
//
// The APF case sums apf_force term by term here, a second route to the total the binding takes
// from the per-agent decision.
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "cohort/agent.hpp"
#include "cohort/avoidance/apf.hpp"
#include "cohort/control/consensus.hpp"
#include "cohort/control/switching.hpp"

namespace {

using cohort::Vec3;
using Json = nlohmann::json;

Vec3 vec(const Json& j) {
  return {j.at(0).get<double>(), j.at(1).get<double>(), j.at(2).get<double>()};
}
Json json(const Vec3& v) { return Json::array({v.x, v.y, v.z}); }

cohort::Switching switching(const std::string& name) {
  if (name == "saturation") return cohort::Switching::kSaturation;
  if (name == "tanh") return cohort::Switching::kTanh;
  return cohort::Switching::kSign;
}

cohort::ApfSpec apf(const Json& c) {
  cohort::ApfSpec a;
  a.k_rep = c.at("k_rep").get<double>();
  a.d_safe = c.value("d_safe", 0.0);
  a.d_max = c.at("d_max").get<double>();
  a.d_min = c.at("d_min").get<double>();
  return a;
}

Json evaluate(const Json& c) {
  const std::string fn = c.at("fn").get<std::string>();
  if (fn == "formation_control" || fn == "containment_control") {
    const bool formation = fn == "formation_control";
    std::vector<cohort::Message> inbox;
    const Json& positions = c.at("positions");
    for (std::size_t j = 0; j < positions.size(); ++j) {
      cohort::Message m;
      m.sender = static_cast<int>(j);
      m.role = formation ? cohort::Role::kLeader : cohort::Role::kFollower;
      m.control = formation ? cohort::ControlLaw::kFormation : cohort::ControlLaw::kContainment;
      m.position = vec(positions[j]);
      if (formation) m.offset = vec(c.at("offsets")[j]);
      inbox.push_back(m);
    }
    const Vec3 p = vec(c.at("p"));
    const Vec3 e = formation ? cohort::formation_error(p, vec(c.at("h")), inbox)
                             : cohort::containment_error(p, inbox);
    const Vec3 u = cohort::consensus_control(e, c.at("k").get<double>(), c.at("c").get<double>(),
                                             switching(c.at("switching").get<std::string>()),
                                             c.at("eps").get<double>());
    return {{"error", json(e)}, {"u", json(u)}};
  }
  if (fn == "apf_force") {
    const cohort::ApfForce f =
        cohort::apf_force(c.at("d").get<double>(), vec(c.at("grad")), apf(c));
    return {{"force", json(f.force)},
            {"clamped", f.clamped},
            {"potential", cohort::apf_potential(c.at("d").get<double>(), apf(c))}};
  }
  if (fn == "apf_repulsion") {
    // (26)-(27) term by term: obstacles first, then bodies within d_max, as listed.
    const cohort::ApfSpec a = apf(c);
    const Vec3 p = vec(c.at("p"));
    const double r = c.at("radius").get<double>();
    Vec3 total;
    int clamped = 0;
    for (std::size_t k = 0; k < c.at("distances").size(); ++k) {
      const double d =
          cohort::obstacle_effective_distance(c["distances"][k].get<double>(), r, a.d_safe);
      const cohort::ApfForce f = cohort::apf_force(d, vec(c["normals"][k]), a);
      total += f.force;
      clamped += f.clamped ? 1 : 0;
    }
    for (std::size_t j = 0; j < c.at("bodies").size(); ++j) {
      const Vec3 diff = p - vec(c["bodies"][j]);
      const double dist = cohort::norm(diff);
      const double d =
          cohort::agent_effective_distance(dist, r, c["radii"][j].get<double>(), a.d_safe);
      if (d > a.d_max) continue;
      const cohort::ApfForce f = cohort::apf_force(d, diff / dist, a);
      total += f.force;
      clamped += f.clamped ? 1 : 0;
    }
    return {{"force", json(total)}, {"clamped", clamped}};
  }
  throw std::runtime_error("unknown case " + fn);
}

}  // namespace

int main() {
  try {
    const Json cases = Json::parse(std::cin);
    Json out = Json::array();
    for (const Json& c : cases) out.push_back(evaluate(c));
    std::cout << out.dump() << '\n';
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "reference_values: " << e.what() << '\n';
    return 2;
  }
}
