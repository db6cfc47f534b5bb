#include "app/scheduler.hpp"

#include "app/saturating.hpp"

namespace mu::fw {

std::uint32_t cycles_to_us(std::uint32_t cycles, std::uint32_t ticks_per_second) {
  if (ticks_per_second == 0u) {
    return 0u;
  }
  const std::uint64_t us = static_cast<std::uint64_t>(cycles) * 1000000u / ticks_per_second;
  return static_cast<std::uint32_t>(us > 0xFFFFFFFFu ? 0xFFFFFFFFu : us);
}

Scheduler::Scheduler(const TaskConfig* tasks, std::size_t count, const hal::CycleCounter& cycles)
    : tasks_(tasks), count_(count < kMaxTasks ? count : kMaxTasks), cycles_(cycles) {
  for (std::size_t i = 0; i < count_; ++i) {
    next_release_[i] = tasks_[i].offset_ticks;
  }
}

void Scheduler::tick(std::int64_t release_us, std::int64_t now_us, TaskRunner& runner) {
  if (!started_) {
    start_us_ = release_us;
    started_ = true;
  }
  const std::int64_t elapsed = release_us - start_us_;
  // The nearest grid point, not the one below: a caller without a grid of its own passes its clock, and
  // its ticks jitter around their grid points on either side of the first call's phase. With the floor, a
  // tick that came earlier in its period than the first one read as a repeat of the previous tick and was
  // dropped (mu_ecu --tick-jitter 300 lost a quarter of the output frames).
  const std::int64_t tick = (elapsed + kTickUs / 2) / kTickUs;
  if (elapsed < 0 || tick < current_tick_) {
    saturating_increment(stats_.clock_faults);
    return;
  }
  if (tick == current_tick_) {
    saturating_increment(stats_.repeated_calls);
    return;
  }
  bool fault = false;
  account_skip(tick - current_tick_ - 1, fault);
  account_load(tick);
  current_tick_ = tick;

  const std::int64_t grid_us = start_us_ + tick * kTickUs;
  const std::int64_t lateness_us = now_us > grid_us ? now_us - grid_us : 0;
  const std::uint32_t tick_start = cycles_.now();
  run_released(grid_us, lateness_us, tick_start, runner, fault);
  const std::uint32_t busy_us = elapsed_us(tick_start);

  stats_.tick_last_us = busy_us;
  stats_.tick_max_us = busy_us > stats_.tick_max_us ? busy_us : stats_.tick_max_us;
  load_window_busy_us_ += busy_us;
  last_tick_overran_ = busy_us > static_cast<std::uint32_t>(kTickUs);
  if (last_tick_overran_) {
    saturating_increment(stats_.tick_overruns);
    fault = true;
  }
  saturating_increment(stats_.ticks);
  if (fault) {
    saturating_increment(stats_.timing_fault_ticks);
  }
}

bool Scheduler::take_release(std::size_t index, std::int64_t tick) {
  const std::int64_t next = next_release_[index];
  const std::int64_t period = tasks_[index].period_ticks;
  if (tick < next) {
    return false;
  }
  if (tick == next) {
    next_release_[index] = next + period;
    return true;
  }
  const std::int64_t behind = tick - next;
  const std::int64_t due = behind / period + 1;  // releases at next, next + period, ... up to tick
  const bool on_tick = behind % period == 0;
  saturating_add(task_stats_[index].skipped_releases, static_cast<std::uint64_t>(due - (on_tick ? 1 : 0)));
  next_release_[index] = next + due * period;
  return on_tick;
}

void Scheduler::run_released(std::int64_t grid_us, std::int64_t lateness_us, std::uint32_t tick_start,
                             TaskRunner& runner, bool& fault) {
  for (std::size_t i = 0; i < count_; ++i) {
    if (!take_release(i, current_tick_)) {
      continue;
    }
    const std::uint32_t task_start = cycles_.now();
    runner.run_task(i, grid_us);
    TaskStats& stats = task_stats_[i];
    stats.last_us = elapsed_us(task_start);
    stats.max_us = stats.last_us > stats.max_us ? stats.last_us : stats.max_us;
    saturating_increment(stats.runs);
    const std::int64_t completion_us = lateness_us + elapsed_us(tick_start);
    if (completion_us > static_cast<std::int64_t>(tasks_[i].deadline_us)) {
      saturating_increment(stats.deadline_misses);
      saturating_increment(stats_.deadline_misses);
      fault = true;
    }
  }
}

void Scheduler::account_skip(std::int64_t skipped, bool& fault) {
  if (skipped <= 0) {
    return;
  }
  saturating_add(stats_.skipped_ticks, static_cast<std::uint64_t>(skipped));
  // After an overrun the caller is late because of it: that fault has been counted already.
  if (!last_tick_overran_) {
    saturating_increment(stats_.stalls);
    fault = true;
  }
}

void Scheduler::account_load(std::int64_t tick) {
  const std::int64_t window_ticks = tick - load_window_start_;
  if (window_ticks < static_cast<std::int64_t>(kLoadWindowTicks)) {
    return;
  }
  // busy / (window_ticks * 1 ms) in per mille is busy [us] / window_ticks.
  const std::uint64_t permille = load_window_busy_us_ / static_cast<std::uint64_t>(window_ticks);
  stats_.cpu_load_last_permille = static_cast<std::uint16_t>(permille > 0xFFFFu ? 0xFFFFu : permille);
  if (stats_.cpu_load_last_permille > stats_.cpu_load_max_permille) {
    stats_.cpu_load_max_permille = stats_.cpu_load_last_permille;
  }
  load_window_start_ = tick;
  load_window_busy_us_ = 0;
}

std::uint32_t Scheduler::elapsed_us(std::uint32_t since) const {
  return cycles_to_us(cycles_.now() - since, cycles_.ticks_per_second());  // wrap-safe difference
}

}  // namespace mu::fw
