#include "cohort/network/asynchrony.hpp"

#include <algorithm>
#include <cmath>

namespace cohort {
namespace {

// The draw streams: one per quantity, so an agent's period does not correlate with its offset.
constexpr std::uint64_t kPeriodStream = 1;
constexpr std::uint64_t kOffsetStream = 2;
constexpr std::uint64_t kJitterStream = 3;
constexpr std::uint64_t kAgeStream = 4;

}  // namespace

std::uint64_t splitmix64(std::uint64_t x) {
  std::uint64_t z = x + 0x9E3779B97F4A7C15ULL;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

std::int64_t async_draw(std::uint64_t seed, std::uint64_t stream, std::int64_t agent,
                        std::int64_t index, std::int64_t n) {
  // Chained, so each input passes through a full finaliser before the next is mixed in.
  std::uint64_t x = splitmix64(seed ^ (stream << 56));
  x = splitmix64(x ^ static_cast<std::uint64_t>(agent));
  x = splitmix64(x ^ static_cast<std::uint64_t>(index));
  // n + 1 is at most 1e4 + 1: the modulo's bias is below 1e-15.
  return static_cast<std::int64_t>(x % (static_cast<std::uint64_t>(n) + 1));
}

Asynchrony::Asynchrony(const Model& model) {
  const AsynchronySpec& a = model.spec.asynchrony;
  const bool off = a.period_max <= 1 && a.offset == 0 && a.jitter == 0 && a.max_delay <= 0.0;
  if (off) return;
  model_ = &model;
  max_delay_ = std::llround(a.max_delay / model.spec.dt);
  jitter_ = a.jitter;
  const std::uint64_t seed = model.spec.seed;
  clocks_.resize(static_cast<std::size_t>(model.agent_count));
  for (int i = 0; i < model.agent_count; ++i) {
    AgentClock& c = clocks_[static_cast<std::size_t>(i)];
    c.period = a.period + static_cast<std::int32_t>(
                              async_draw(seed, kPeriodStream, i, 0, a.period_max - a.period));
    c.offset = static_cast<std::int32_t>(async_draw(seed, kOffsetStream, i, 0, a.offset));
    // The loader keeps D >= period_max + jitter - 1, so the budget is never negative.
    c.age =
        static_cast<std::int32_t>(std::max<std::int64_t>(0, max_delay_ - (c.period + jitter_ - 1)));
  }
}

bool Asynchrony::ticks(int i, std::int64_t step, std::int64_t* tick) const {
  const AgentClock& c = clocks_[static_cast<std::size_t>(i)];
  const std::int64_t since = step - c.offset;
  if (since < 0) return false;
  // Tick n fires at offset + n P + j_n with j_n < P: the one due in this period, if any.
  const std::int64_t n = since / c.period;
  const std::int64_t late = since % c.period;
  if (late > jitter_ || async_draw(model_->spec.seed, kJitterStream, i, n, jitter_) != late) {
    return false;
  }
  if (tick != nullptr) *tick = n;
  return true;
}

std::int64_t Asynchrony::latency(int i, std::int64_t tick) const {
  const AgentClock& c = clocks_[static_cast<std::size_t>(i)];
  return async_draw(model_->spec.seed, kAgeStream, i, tick, c.age);
}

}  // namespace cohort
