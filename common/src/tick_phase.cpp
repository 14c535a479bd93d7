// SPDX-License-Identifier: Apache-2.0
#include "hk/common/tick_phase.hpp"

#include <algorithm>
#include <stdexcept>

namespace hk::common {

TickPhase::TickPhase(std::int64_t period_ns, int robots) : period_ns_(period_ns) {
  if (period_ns <= 0 || robots < 1) throw std::invalid_argument("TickPhase: bad period or robots");
  newest_ns_.assign(static_cast<std::size_t>(robots), 0);
  live_.reserve(static_cast<std::size_t>(robots));
  margin_ns_ = period_ns_ / 2;
}

void TickPhase::arrived(int robot, std::int64_t arrived_ns) {
  if (robot < 0 || robot >= static_cast<int>(newest_ns_.size()) || arrived_ns <= 0) return;
  newest_ns_[static_cast<std::size_t>(robot)] = arrived_ns;
  heard_this_tick_ = true;
}

std::int64_t TickPhase::phase_of(std::int64_t t) const {
  const std::int64_t r = t % period_ns_;
  return r < 0 ? r + period_ns_ : r;
}

std::int64_t TickPhase::distance(std::int64_t phase_a, std::int64_t phase_b) const {
  const std::int64_t d = phase_a > phase_b ? phase_a - phase_b : phase_b - phase_a;
  return std::min(d, period_ns_ - d);
}

std::int64_t TickPhase::widest_gap_middle(std::int64_t& half_gap_ns) {
  // Sorted by phase; the gap after each phase up to the next (the last wraps to the first).
  std::sort(live_.begin(), live_.end(),
            [this](std::int64_t a, std::int64_t b) { return phase_of(a) < phase_of(b); });
  std::int64_t widest = -1, start = live_.front();
  for (std::size_t i = 0; i < live_.size(); ++i) {
    const std::int64_t here = phase_of(live_[i]);
    const std::int64_t next =
        i + 1 < live_.size() ? phase_of(live_[i + 1]) : phase_of(live_.front()) + period_ns_;
    if (next - here > widest) {
      widest = next - here;
      start = live_[i];
    }
  }
  half_gap_ns = widest / 2;
  return start + half_gap_ns;
}

bool TickPhase::rephase(std::int64_t tick_ns, std::int64_t& anchor_ns) {
  const bool heard = heard_this_tick_;
  heard_this_tick_ = false;
  if (!heard) {
    if (++silent_ticks_ >= kSilentTicks) phased_ = false;
  } else {
    silent_ticks_ = 0;
  }
  live_.clear();
  for (const std::int64_t t : newest_ns_) {
    if (t > 0 && tick_ns - t <= kLiveTicks * period_ns_) live_.push_back(t);
  }
  if (live_.empty()) {
    margin_ns_ = period_ns_ / 2;
    close_history_ = 0;
    return false;
  }
  const std::int64_t tick_phase = phase_of(tick_ns);
  margin_ns_ = period_ns_;
  for (const std::int64_t t : live_)
    margin_ns_ = std::min(margin_ns_, distance(phase_of(t), tick_phase));
  if (!phased_) {
    if (!heard) return false;
    std::int64_t half_gap = 0;
    anchor_ns = widest_gap_middle(half_gap);
    phased_ = true;
    close_history_ = 0;
    return true;
  }
  const std::uint32_t window = (1u << kCloseWindow) - 1;
  close_history_ = ((close_history_ << 1) | (margin_ns_ < period_ns_ / 8 ? 1u : 0u)) & window;
  if (__builtin_popcount(close_history_) < kCloseTicks) return false;
  close_history_ = 0;
  std::int64_t half_gap = 0;
  const std::int64_t middle = widest_gap_middle(half_gap);
  if (half_gap < margin_ns_ + period_ns_ / 16) return false;
  anchor_ns = middle;
  return true;
}

}  // namespace hk::common
