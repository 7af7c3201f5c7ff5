#pragma once
// What a receiver checks in each sample before it uses it (docs/security.md): that the sender
// could have produced it. Each check returns the reason it fails, or kOk; the caller drops and
// counts what fails (Rejections).

#include <cstdint>

#include "codec.hpp"

namespace cohort::dds {

enum class Verdict { kOk, kWrongSender, kNonFinite, kFutureStep, kInconsistent };

// Counts a failed verdict; true when it is kOk.
struct Rejections;
bool tally(Verdict v, Rejections& r);

// A neighbour's state on topic rt/cohort/<owner>/state, heard by an agent whose newest view is
// of step `view_step`: sender = owner, finite, step in [0, view_step + margin], stamp = step dt
// exactly (Simulation::step sets t = step dt).
Verdict check_state(const AgentStateMsg& m, int owner, std::int64_t view_step, std::int64_t margin,
                    double dt);

// A sensor view on rt/cohort/<owner>/sensors: for its agent, finite, t = step dt.
Verdict check_view(const SensorViewMsg& m, int owner, double dt);

// The views the world sent one agent for one step: the first and last send times (a lockstep
// step's view is sent again when someone dies).
struct SentView {
  std::int64_t step = -1, first_ns = 0, last_ns = 0;
};

// A command on rt/cohort/<owner>/command while the world is at `world_step`: agent = owner,
// finite, not beyond the world's step, |u| <= u_max (28), answering a view the world sent it
// (`sent`: the record of the views of step m.step, or of another step when it has none).
Verdict check_command(const CommandMsg& m, int owner, std::int64_t world_step, double u_max,
                      const SentView& sent);

}  // namespace cohort::dds
