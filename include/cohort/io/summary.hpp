#pragma once
// summary.json (a contract: extend, never rename) and the `expect:` checks evaluated against it.

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "cohort/export.hpp"
#include "cohort/simulation.hpp"

namespace cohort {

using Json = nlohmann::ordered_json;

// The summary of a finished (or stopped) run, with "expect" filled in by check_expectations.
// Keys that do not apply are null, not absent. How the run ended:
//   "status": "completed" (ran to its end: sim.finished()), "interrupted" (stopped before its
//             end from outside: a signal, a caller that stopped stepping), "failed" (the
//             simulation stopped itself: sim.failed(), sim.error())
//   "reason": null when completed, else why it did not complete
//   "stopped": what ended it: "duration", "goals_reached", "mission_done" (stop:), "signal"
//              (interrupted), "error" (failed); "stopped_at": the simulated time it ended at, s
// `interrupted_by` names what stopped an unfinished run ("SIGINT"), for "reason"; it is ignored
// once the simulation is finished.
COHORT_API Json summarize(const Simulation& sim, double wall_time_s,
                          const std::string& interrupted_by = {});

// Evaluates the scenario's `expect:` block against `summary`, writes summary["expect"] =
// {"passed", "failed": [...]} and returns the failures, one readable line each.
COHORT_API std::vector<std::string> check_expectations(const ScenarioSpec& spec, Json& summary);

}  // namespace cohort
