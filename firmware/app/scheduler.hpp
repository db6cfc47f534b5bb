#pragma once
// Time-triggered cyclic executive on a 1 ms tick (docs/background.md 5.3).
//
// The tick number comes from the release time the caller gives, not from the number of calls: tick n is
// released n whole milliseconds after the first call's release. A call that finds the release several
// ticks further runs only the releases due at the current tick; the releases of the ticks in between are
// skipped and counted, so a stall never turns into a catch-up burst. A call within a tick that already
// ran does nothing.
//
// The tasks run on the tick's grid time (first release + n ms), not on the clock: how late a wake-up came
// changes the timing statistics only, never what the tasks compute. A caller that knows its release grid
// (the real-time loops, the replay driver) passes it with the clock time; then a tick up to one whole
// period late still runs as its own tick.
//
// Timing faults, each counted (docs/background.md 8.4):
//   tick overrun   the tick's tasks took longer than one tick (the next tick would have fired while busy);
//   deadline miss  a task completed later than its deadline after its nominal release (release lateness
//                  from the clock plus execution time from the cycle counter);
//   stall          ticks were skipped while the previous tick had not overrun (the caller was late).
// A tick with any of them counts once in timing_fault_ticks, the value MUE_TaskOverruns reports.

#include <array>
#include <cstddef>
#include <cstdint>

#include "hal/can_port.hpp"

namespace mu::fw {

struct TaskConfig {
  std::uint32_t period_ticks;  // >= 1
  std::uint32_t offset_ticks;  // first release; < period_ticks, spreads the load over the ticks
  std::uint32_t deadline_us;   // latest completion after the nominal release
};

struct TaskStats {
  std::uint32_t runs = 0;
  std::uint32_t last_us = 0;  // execution time of the latest run
  std::uint32_t max_us = 0;
  std::uint32_t deadline_misses = 0;
  std::uint32_t skipped_releases = 0;
};

struct SchedulerStats {
  std::uint32_t ticks = 0;          // ticks executed
  std::uint32_t skipped_ticks = 0;  // ticks the clock passed without a call
  std::uint32_t tick_overruns = 0;
  std::uint32_t deadline_misses = 0;
  std::uint32_t stalls = 0;
  std::uint32_t timing_fault_ticks = 0;
  std::uint32_t repeated_calls = 0;  // calls within a tick that already ran
  std::uint32_t clock_faults = 0;    // calls with the clock behind the last tick
  std::uint32_t tick_last_us = 0;    // execution time of all tasks of the latest tick
  std::uint32_t tick_max_us = 0;
  std::uint16_t cpu_load_last_permille = 0;  // busy share of the latest completed load window
  std::uint16_t cpu_load_max_permille = 0;
};

// A cycle-counter difference in microseconds (0 for a counter without a rate), saturated to 32 bits.
std::uint32_t cycles_to_us(std::uint32_t cycles, std::uint32_t ticks_per_second);

// What the scheduler calls for a released task; `index` is the task's row in the table, `grid_us` the
// tick's grid time.
class TaskRunner {
 public:
  virtual void run_task(std::size_t index, std::int64_t grid_us) = 0;

 protected:
  ~TaskRunner() = default;
};

class Scheduler {
 public:
  static constexpr std::int64_t kTickUs = 1000;
  static constexpr std::size_t kMaxTasks = 16;
  // The load is measured over the hyperperiod of the ECU's task table (LCM of 1, 10, 20 and 100 ms), the
  // shortest window over which every tick pattern has occurred once.
  static constexpr std::uint32_t kLoadWindowTicks = 100;

  // `tasks` must outlive the scheduler; rows beyond kMaxTasks are ignored.
  Scheduler(const TaskConfig* tasks, std::size_t count, const hal::CycleCounter& cycles);

  // `release_us`: when the caller meant this tick to run (its grid point); `now_us`: the clock when it
  // does, for the lateness that the deadlines count. A release between grid points is taken to the
  // nearest one, so a caller without a grid of its own may pass the clock for both.
  void tick(std::int64_t release_us, std::int64_t now_us, TaskRunner& runner);
  void tick(std::int64_t now_us, TaskRunner& runner) { tick(now_us, now_us, runner); }

  std::size_t task_count() const { return count_; }
  const TaskStats& task(std::size_t index) const { return task_stats_[index]; }
  const SchedulerStats& stats() const { return stats_; }
  // Ticks since the first call (the tick that ran last).
  std::int64_t current_tick() const { return current_tick_; }

 private:
  // Releases of one task in the ticks from its pending release up to `tick`: the ones before `tick` are
  // skipped; returns whether one falls on `tick`.
  bool take_release(std::size_t index, std::int64_t tick);
  void run_released(std::int64_t grid_us, std::int64_t lateness_us, std::uint32_t tick_start,
                    TaskRunner& runner, bool& fault);
  void account_skip(std::int64_t skipped, bool& fault);
  void account_load(std::int64_t tick);
  std::uint32_t elapsed_us(std::uint32_t since) const;

  const TaskConfig* tasks_;
  std::size_t count_;
  const hal::CycleCounter& cycles_;
  std::array<TaskStats, kMaxTasks> task_stats_{};
  std::array<std::int64_t, kMaxTasks> next_release_{};
  SchedulerStats stats_{};
  std::int64_t start_us_ = 0;
  std::int64_t current_tick_ = -1;
  bool started_ = false;
  bool last_tick_overran_ = false;
  std::int64_t load_window_start_ = 0;
  std::uint64_t load_window_busy_us_ = 0;
};

}  // namespace mu::fw
