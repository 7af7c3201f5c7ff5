#pragma once
// The controller interface (docs/controllers.md). A control law decides agent i's nominal command
// from exactly what the built-in laws see: its Observation (own state, this step's messages from
// its in-neighbours, the obstacles and bodies its own sensor sees), its own configuration and
// named parameters, and its own memory. What comes after the law is the same for every law: the
// APF terms (26)-(27) when the scenario keeps them, (28), the bound of (1), the safety filter, the
// dynamics and every metric.
//
// The built-in laws -- formation (7)/(15)+(9), containment (13)/(16)+(14), path (18), goal, none,
// mission -- are registered through this same interface. A user's law is registered by name
// before a scenario is loaded and selected per agent or per kind:
//
//   control: {law: distance_formation, params: {k: 1.5}}

#include <array>
#include <cstddef>
#include <deque>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "cohort/agent/params.hpp"
#include "cohort/agent/vocabulary.hpp"
#include "cohort/export.hpp"
#include "cohort/spec.hpp"
#include "cohort/vec3.hpp"

namespace cohort {

// Parameters a law may declare (their values travel with each agent's configuration).
inline constexpr std::size_t kMaxLawParameters = 8;

// One named parameter of a law: the row of the table a scenario's `params:` is validated against.
struct LawParameter {
  std::string name;            // key in `params:`, [A-Za-z_][A-Za-z0-9_]*
  double default_value = 0.0;  // used when `params:` does not name it; within [min, max]
  double min = 0.0;            // finite, min <= max
  double max = 0.0;
  std::string unit;  // SI unit as written in docs ("1/s", "m", "" for a pure number)
  std::string doc;   // one line: what it does
};

// The prescription a path or goal law follows: the agent's own, or, for an agent elected to lead
// its formation, its failed leader's, shifted by its own slot (resilience/formation_group.hpp).
struct LawTrack {
  const PathSpec* motion = nullptr;  // (18); null = hold `origin`
  Vec3 origin;                       // start of `motion`, m
  Vec3 goal;                         // m
  bool has_goal = false;
  Vec3 shift;  // m
};

// What a law reads. Every reference is valid for the duration of the call only.
struct LawInput {
  const AgentParams& self;         // own configuration: index, role, h_i, radius, u_max, profile
  const Observation& obs;          // own p_i and velocity, inbox, sensed obstacles and bodies
  const AgentMemory& memory;       // own memory at t; `memory.law` is a law's own state
  std::span<const double> params;  // own parameters, in the order of the law's table
  Vec3 offset;                     // h_i in use, after reconfiguration and scaling (10)-(11), m
  LawTrack track;                  // what path and goal follow
};

// What a law returns: its nominal command and, for the metrics, the error it drives to zero.
struct LawOutput {
  Vec3 u;     // nominal command before the APF terms, (28) and (1), m/s
  Vec3 xi;    // a formation-type error (7)/(15): summed into the metrics' xi_norm, m
  Vec3 zeta;  // a containment-type error (13)/(16): summed into zeta_norm, m
};

// The decision: pure (the same inputs give the same bits) and heap-free. `next` starts as a copy
// of the memory at t and is the memory for t + dt: a user's law writes only `next.law`.
using LawDecide = LawOutput (*)(const LawInput& in, AgentMemory& next);
// The memory at t = 0 (optional): `memory.law` is zero otherwise.
using LawInitial = void (*)(const AgentParams& self, std::span<const double> params,
                            AgentMemory& memory);

// A control law as the registry keeps it.
struct Law {
  std::string name;                      // `control: {law: NAME}`, [A-Za-z_][A-Za-z0-9_]*; unique
  std::string doc;                       // one line for `cohort laws`
  std::vector<LawParameter> parameters;  // at most kMaxLawParameters
  LawDecide decide = nullptr;            // required
  LawInitial initial = nullptr;
  bool apf = true;     // the APF terms (26)-(27) apply after it when the scenario enables them
  bool filter = true;  // the safety filter applies after it when the agent runs one
  // Built-ins only: which ControlLaw it is (user laws: ControlLaw::kCustom).
  ControlLaw builtin = ControlLaw::kCustom;
};

// A law and one agent's (or kind's) parameter values, resolved when the scenario is compiled.
struct LawBinding {
  const Law* law = nullptr;
  std::array<double, kMaxLawParameters> params{};  // in the law's table order; the rest 0
  std::span<const double> values() const { return {params.data(), law->parameters.size()}; }
};

// The laws a process knows. Register every law before loading a scenario that names it; the
// registry is read, never changed, while runs are in progress.
class COHORT_API LawRegistry {
 public:
  LawRegistry();  // holds the built-in laws
  // Adds a law; throws std::invalid_argument when its name is taken or malformed, it has no
  // decide, more than kMaxLawParameters parameters, a repeated parameter name, or a default
  // outside [min, max]. The reference stays valid for the registry's lifetime.
  const Law& add(Law law);
  // The law of that name, or null.
  const Law* find(std::string_view name) const;
  // A built-in law (never kCustom).
  const Law& builtin(ControlLaw law) const;
  // Every name, in registration order (built-ins first).
  std::vector<std::string> names() const;
  const std::deque<Law>& laws() const { return laws_; }

 private:
  std::deque<Law> laws_;  // a deque: references stay valid as laws are added
  std::array<const Law*, 6> builtins_{};
};

// The process's registry (made, with the built-ins, on first use; no static initialisation
// order to depend on).
COHORT_API LawRegistry& law_registry();
// law_registry().add(law).
COHORT_API const Law& register_law(Law law);

// The parameter values for `law` from `names`/`values` (the scenario's `params:`): defaults for
// what is not named. Returns the index of the first unknown name, or -1; the first value outside
// its [min, max] sets `out_of_range` to its index (else -1).
struct LawParamCheck {
  int unknown = -1;
  int out_of_range = -1;
};
COHORT_API LawParamCheck bind_law(const Law& law, std::span<const std::string> names,
                                  std::span<const double> values, LawBinding& out);

// What comes after a law, the same for every law: the APF terms (26)-(27) when the scenario
// enables them and `law.apf`, (28), the bound of (1), and the safety filter when the agent runs
// one and `law.filter`. `next` is the memory the law wrote (the escape watch writes it too).
// decide_into (agent/decision.hpp) is the group's bookkeeping, the law, then this; a law decided
// elsewhere (Python) goes through this alone.
COHORT_API Command after_law(const AgentParams& self, const AgentMemory& memory,
                             const Observation& obs, const Law& law, const LawOutput& out,
                             AgentMemory& next);

}  // namespace cohort
