#include "cohort/control/law.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <stdexcept>
#include <utility>

#include "cohort/control/consensus.hpp"
#include "cohort/control/path.hpp"
#include "cohort/mission/explorer.hpp"

namespace cohort {
namespace {

// Adaptive gain law (report §4.1 names it as the fix for its steady tracking error):
// k' = rate |e|^2 - leak (k - k0), kept in [k0, k_max].
double adapt(double k, double k0, const Vec3& error, const ControllerSpec& g, double dt) {
  if (!g.adaptive) return k;
  const double rate = g.adaptation_rate * norm_squared(error) - g.adaptation_leak * (k - k0);
  return std::clamp(k + rate * dt, k0, g.k_max);
}

// The built-in laws. Their gains are the scenario's `controller:` section (the profile), so they
// declare no parameters of their own.

// (7)/(15) then (9).
LawOutput formation(const LawInput& in, AgentMemory& next) {
  const ControllerSpec& g = in.self.profile->gains;
  LawOutput out;
  out.xi = formation_error(in.obs.position, in.offset, in.obs.inbox);
  out.u = consensus_control(out.xi, in.memory.k_f, g.gamma, g.switching, g.boundary_layer);
  next.k_f = adapt(in.memory.k_f, g.k_f, out.xi, g, in.self.profile->dt);
  return out;
}

// (13)/(16) then (14).
LawOutput containment(const LawInput& in, AgentMemory& next) {
  const ControllerSpec& g = in.self.profile->gains;
  LawOutput out;
  out.zeta = containment_error(in.obs.position, in.obs.inbox);
  out.u = consensus_control(out.zeta, in.memory.k_c, g.mu, g.switching, g.boundary_layer);
  next.k_c = adapt(in.memory.k_c, g.k_c, out.zeta, g, in.self.profile->dt);
  return out;
}

// (18): the velocity that lands on the prescribed path at t + dt.
LawOutput path(const LawInput& in, AgentMemory& /*next*/) {
  const LawTrack& tr = in.track;
  const double dt = in.self.profile->dt;
  const Vec3& p = in.obs.position;
  LawOutput out;
  out.u = tr.motion == nullptr
              ? (tr.origin + tr.shift - p) / dt
              : (path_position(*tr.motion, tr.origin, in.obs.t + dt) + tr.shift - p) / dt;
  return out;
}

// Attraction to the goal point; the APF after it steers around what is sensed.
LawOutput goal(const LawInput& in, AgentMemory& /*next*/) {
  LawOutput out;
  if (in.track.has_goal) out.u = (in.track.goal - in.obs.position) * in.self.profile->gains.k_att;
  return out;
}

LawOutput none(const LawInput& /*in*/, AgentMemory& /*next*/) { return {}; }

// The rescue explorer: its plan picks the point; the goal law takes it there (APF after it),
// keeping the lost robots it carries clear of the obstacles it sees.
LawOutput mission(const LawInput& in, AgentMemory& next) {
  const Vec3& p = in.obs.position;
  const Vec3 to = in.self.mission != nullptr ? explorer_goal(in.self, in.memory, in.obs, next) : p;
  LawOutput out;
  out.u = Vec3{to.x - p.x, to.y - p.y, 0.0} * in.self.profile->gains.k_att +
          carried_clearance(in.self, in.memory, in.obs);
  return out;
}

bool valid_name(std::string_view name) {
  if (name.empty() || name.size() > 64) return false;
  const auto head = [](char c) { return std::isalpha(static_cast<unsigned char>(c)) || c == '_'; };
  if (!head(name.front())) return false;
  return std::all_of(name.begin(), name.end(), [&](char c) {
    return head(c) || std::isdigit(static_cast<unsigned char>(c));
  });
}

Law builtin_law(ControlLaw which, LawDecide decide, std::string doc, bool apf, bool filter) {
  Law law;
  law.name = to_string(which);
  law.doc = std::move(doc);
  law.decide = decide;
  law.apf = apf;
  law.filter = filter;
  law.builtin = which;
  return law;
}

}  // namespace

LawRegistry::LawRegistry() {
  // Path-driven agents follow their prescription exactly and agents told to hold still hold
  // still: neither avoids, and one that holds still is not filtered either.
  const Law laws[] = {
      builtin_law(ControlLaw::kFormation, formation,
                  "(7)/(15) formation error, (9) u = -k_f xi - gamma sgn(xi); gains controller.*",
                  true, true),
      builtin_law(ControlLaw::kContainment, containment,
                  "(13)/(16) containment error, (14) u = -k_c zeta - mu sgn(zeta); gains "
                  "controller.*",
                  true, true),
      builtin_law(ControlLaw::kPath, path, "(18) follows the prescribed motion exactly", false,
                  true),
      builtin_law(ControlLaw::kGoal, goal, "attracted to its goal, u = k_att (goal - p)", true,
                  true),
      builtin_law(ControlLaw::kNone, none, "holds still", false, false),
      builtin_law(ControlLaw::kMission, mission,
                  "the rescue explorer: allocation, search, rescue, return (mission:)", true, true),
  };
  for (const Law& law : laws) {
    const Law& added = add(law);
    builtins_[static_cast<std::size_t>(law.builtin)] = &added;
  }
}

const Law& LawRegistry::add(Law law) {
  const auto fail = [&](const std::string& what) {
    throw std::invalid_argument("control law '" + law.name + "': " + what);
  };
  if (!valid_name(law.name)) fail("a name is [A-Za-z_][A-Za-z0-9_]*, at most 64 characters");
  if (find(law.name) != nullptr) fail("a law of that name is registered already");
  if (law.decide == nullptr) fail("it has no decide function");
  if (law.parameters.size() > kMaxLawParameters) {
    fail("at most " + std::to_string(kMaxLawParameters) + " parameters");
  }
  for (std::size_t i = 0; i < law.parameters.size(); ++i) {
    const LawParameter& p = law.parameters[i];
    if (!valid_name(p.name)) fail("parameter '" + p.name + "': not a valid name");
    for (std::size_t j = 0; j < i; ++j) {
      if (law.parameters[j].name == p.name) fail("parameter '" + p.name + "' appears twice");
    }
    if (!std::isfinite(p.min) || !std::isfinite(p.max) || p.min > p.max) {
      fail("parameter '" + p.name + "': needs finite min <= max");
    }
    if (!(p.default_value >= p.min && p.default_value <= p.max)) {
      fail("parameter '" + p.name + "': its default is outside [min, max]");
    }
  }
  if (law.builtin != ControlLaw::kCustom && builtins_[static_cast<std::size_t>(law.builtin)]) {
    fail("a built-in law is registered once");
  }
  laws_.push_back(std::move(law));
  return laws_.back();
}

const Law* LawRegistry::find(std::string_view name) const {
  for (const Law& law : laws_) {
    if (law.name == name) return &law;
  }
  return nullptr;
}

const Law& LawRegistry::builtin(ControlLaw law) const {
  const auto i = static_cast<std::size_t>(law);
  if (i >= builtins_.size() || builtins_[i] == nullptr) {
    throw std::logic_error("LawRegistry::builtin: not a built-in law");
  }
  return *builtins_[i];
}

std::vector<std::string> LawRegistry::names() const {
  std::vector<std::string> out;
  out.reserve(laws_.size());
  for (const Law& law : laws_) out.push_back(law.name);
  return out;
}

LawRegistry& law_registry() {
  static LawRegistry registry;
  return registry;
}

const Law& register_law(Law law) { return law_registry().add(std::move(law)); }

LawParamCheck bind_law(const Law& law, std::span<const std::string> names,
                       std::span<const double> values, LawBinding& out) {
  LawParamCheck check;
  out.law = &law;
  out.params.fill(0.0);
  for (std::size_t k = 0; k < law.parameters.size(); ++k) {
    out.params[k] = law.parameters[k].default_value;
  }
  for (std::size_t i = 0; i < names.size() && i < values.size(); ++i) {
    const auto it = std::find_if(law.parameters.begin(), law.parameters.end(),
                                 [&](const LawParameter& p) { return p.name == names[i]; });
    if (it == law.parameters.end()) {
      if (check.unknown < 0) check.unknown = static_cast<int>(i);
      continue;
    }
    const double v = values[i];
    if (!(v >= it->min && v <= it->max) && check.out_of_range < 0) {
      check.out_of_range = static_cast<int>(i);
    }
    out.params[static_cast<std::size_t>(it - law.parameters.begin())] = v;
  }
  return check;
}

}  // namespace cohort
