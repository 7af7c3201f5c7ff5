#pragma once
// The asynchrony model (the scenario's `asynchrony:`, docs/network.md "Asynchrony"): what
// free-running robots do to when each one decides and how old its view is when its command acts,
// in the in-process simulator, so the same conditions run deterministically over many seeds.
//
// Agent i has its own control period P_i (drawn in [period, period_max]) and clock offset phi_i
// (drawn in [0, offset]). Its tick n is due at step phi_i + n P_i and fires j_n steps late
// (j_n in [0, jitter], jitter < P_i, so ticks keep their order). At a tick it decides from the
// view of that step; the command acts from a_n steps later (the view's age when it is used:
// a_n in [0, A_i], A_i = D - (P_i + jitter - 1), D = max_delay / dt) until a later tick's command
// acts, as a free-running robot samples, decides and holds. A command that a later one overtakes
// never acts. The command applied at step k was decided at step s <= k with
//     k - s <= (P_i + jitter) + A_i - 1 = D
// (the next tick comes at most P_i + jitter steps later and acts at most A_i after that), the
// bound the safety filter's margins are written for (safety/barrier.hpp). Before its first
// command acts an agent holds still (command 0).
//
// Every draw depends on (seed, agent, tick) alone, so neither visiting order nor thread count
// changes a run. With the defaults (period 1, offset 0, jitter 0, max_delay 0) every step is a
// tick whose command acts at once: the model is off and the step is what it was without it.

#include <cstdint>
#include <vector>

#include "cohort/export.hpp"
#include "cohort/model.hpp"

namespace cohort {

// Agent i's clock: its period and offset, drawn once.
struct AgentClock {
  std::int32_t period = 1;  // steps between due ticks
  std::int32_t offset = 0;  // steps before its first due tick
  std::int32_t age = 0;     // A_i: the largest a_n, steps
};

// The uniform integer in [0, n] for (seed, stream, agent, index): splitmix64 of the four mixed
// (stream tells the period, offset, jitter and age draws apart). n >= 0.
COHORT_API std::int64_t async_draw(std::uint64_t seed, std::uint64_t stream, std::int64_t agent,
                                   std::int64_t index, std::int64_t n);
// Steele, Lea and Flood's splitmix64 finaliser of x + 0x9E3779B97F4A7C15 (its first output from
// state x): a published generator, so its values can be checked by hand.
COHORT_API std::uint64_t splitmix64(std::uint64_t x);

class COHORT_API Asynchrony {
 public:
  Asynchrony() = default;
  // `model` must outlive this. Enabled unless the section is absent or all defaults.
  explicit Asynchrony(const Model& model);

  bool enabled() const { return model_ != nullptr; }
  std::int64_t max_delay_steps() const { return max_delay_; }
  const AgentClock& clock(int i) const { return clocks_[static_cast<std::size_t>(i)]; }

  // Whether agent i decides at `step`; if so, its tick number in `tick`.
  bool ticks(int i, std::int64_t step, std::int64_t* tick = nullptr) const;
  // Steps after tick `tick` (decided at its step) that its command starts to act: a_n.
  std::int64_t latency(int i, std::int64_t tick) const;

 private:
  const Model* model_ = nullptr;
  std::int64_t max_delay_ = 0;      // D, steps
  std::int32_t jitter_ = 0;         // steps
  std::vector<AgentClock> clocks_;  // [agents]
};

// The commands decided and not yet acting, per agent, and the one acting: a fixed ring of
// max_delay + 1 entries an agent (no allocation after construction). Command is the step's
// record of a decision (Simulation::Commitment).
template <class Command>
class CommandHold {
 public:
  CommandHold() = default;
  CommandHold(int agents, std::int64_t max_delay)
      : capacity_(static_cast<std::size_t>(max_delay) + 1),
        pending_(static_cast<std::size_t>(agents) * capacity_),
        head_(static_cast<std::size_t>(agents), 0),
        count_(static_cast<std::size_t>(agents), 0),
        acting_(static_cast<std::size_t>(agents)),
        decided_at_(static_cast<std::size_t>(agents), -1) {}

  // Agent i decided `c` at step `decided`; it acts from step `acts`.
  void push(int i, std::int64_t decided, std::int64_t acts, const Command& c) {
    const auto ui = static_cast<std::size_t>(i);
    // At most max_delay + 1 are pending (docs/network.md); a full ring drops its oldest, which
    // the newer ones overtake anyway.
    if (count_[ui] == capacity_) pop_front(ui);
    pending_[ui * capacity_ + (head_[ui] + count_[ui]) % capacity_] = {decided, acts, c};
    ++count_[ui];
  }

  // The command agent i applies at `step`: the newest decided of those that act by then (older
  // ones it overtook are dropped), or the one acting before.
  const Command& acting(int i, std::int64_t step) {
    const auto ui = static_cast<std::size_t>(i);
    std::size_t last = count_[ui];
    for (std::size_t k = 0; k < count_[ui]; ++k) {
      if (entry(ui, k).acts <= step) last = k;
    }
    if (last != count_[ui]) {
      const Entry& e = entry(ui, last);
      acting_[ui] = e.command;
      decided_at_[ui] = e.decided;
      for (std::size_t k = 0; k <= last; ++k) pop_front(ui);
    }
    return acting_[ui];
  }

  // The step the acting command of agent i was decided at, -1 before its first.
  std::int64_t decided_at(int i) const { return decided_at_[static_cast<std::size_t>(i)]; }

 private:
  struct Entry {
    std::int64_t decided = 0;
    std::int64_t acts = 0;
    Command command{};
  };
  Entry& entry(std::size_t ui, std::size_t k) {
    return pending_[ui * capacity_ + (head_[ui] + k) % capacity_];
  }
  void pop_front(std::size_t ui) {
    head_[ui] = (head_[ui] + 1) % capacity_;
    --count_[ui];
  }

  std::size_t capacity_ = 1;
  std::vector<Entry> pending_;  // [agents * capacity] rings
  std::vector<std::size_t> head_, count_;
  std::vector<Command> acting_;           // [agents] value-initialised: command 0
  std::vector<std::int64_t> decided_at_;  // [agents]
};

}  // namespace cohort
