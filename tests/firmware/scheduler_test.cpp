// The cyclic executive on a simulated clock: releases by period and offset, no catch-up after a stall,
// overruns and deadline misses from a cycle counter that the tasks make jump, the CPU load window.

#include "app/scheduler.hpp"

#include <gtest/gtest.h>

#include <array>
#include <random>
#include <vector>

#include "fakes.hpp"

namespace mu::fw {
namespace {

using test::FakeCycleCounter;

struct TaskRun {
  std::int64_t tick;
  std::size_t task;
  bool operator==(const TaskRun& other) const { return tick == other.tick && task == other.task; }
};

// Records every run; a task can be given an execution time (a cycle-counter jump) for one tick or all.
class RecordingRunner final : public TaskRunner {
 public:
  RecordingRunner(const Scheduler& scheduler, FakeCycleCounter& cycles)
      : scheduler_(scheduler), cycles_(cycles) {}

  void run_task(std::size_t index, std::int64_t grid_us) override {
    runs.push_back({scheduler_.current_tick(), index});
    grid_times.push_back(grid_us);
    for (const Cost& cost : costs_) {
      if (cost.task == index && (cost.tick < 0 || cost.tick == scheduler_.current_tick())) {
        cycles_.jump(cost.us);
      }
    }
  }

  void cost(std::size_t task, std::uint32_t us, std::int64_t tick = -1) {
    costs_.push_back({task, us, tick});
  }
  void clear_costs() { costs_.clear(); }

  std::vector<TaskRun> runs;
  std::vector<std::int64_t> grid_times;

 private:
  struct Cost {
    std::size_t task;
    std::uint32_t us;
    std::int64_t tick;
  };
  const Scheduler& scheduler_;
  FakeCycleCounter& cycles_;
  std::vector<Cost> costs_;
};

constexpr std::array<TaskConfig, 3> kTable = {{
    {1, 0, 1000},    // every tick
    {10, 3, 10000},  // ticks 3, 13, 23, ...
    {20, 7, 20000},  // ticks 7, 27, 47, ...
}};

class SchedulerTest : public ::testing::Test {
 protected:
  // The tick at clock time start + tick * 1 ms.
  void run_tick(std::int64_t tick, std::int64_t late_us = 0) {
    scheduler.tick(kStartUs + tick * 1000 + late_us, runner);
  }
  void run_ticks(std::int64_t first, std::int64_t last) {
    for (std::int64_t t = first; t <= last; ++t) {
      run_tick(t);
    }
  }
  std::vector<std::int64_t> ticks_of(std::size_t task) const {
    std::vector<std::int64_t> ticks;
    for (const TaskRun& run : runner.runs) {
      if (run.task == task) {
        ticks.push_back(run.tick);
      }
    }
    return ticks;
  }

  static constexpr std::int64_t kStartUs = 123456789;  // the clock does not start at 0
  FakeCycleCounter cycles;
  Scheduler scheduler{kTable.data(), kTable.size(), cycles};
  RecordingRunner runner{scheduler, cycles};
};

TEST_F(SchedulerTest, ReleasesFollowPeriodAndOffset) {
  run_ticks(0, 99);
  std::vector<std::int64_t> every_tick(100);
  for (std::int64_t t = 0; t < 100; ++t) {
    every_tick[static_cast<std::size_t>(t)] = t;
  }
  EXPECT_EQ(ticks_of(0), every_tick);
  EXPECT_EQ(ticks_of(1), (std::vector<std::int64_t>{3, 13, 23, 33, 43, 53, 63, 73, 83, 93}));
  EXPECT_EQ(ticks_of(2), (std::vector<std::int64_t>{7, 27, 47, 67, 87}));
  EXPECT_EQ(scheduler.stats().ticks, 100u);
  EXPECT_EQ(scheduler.task(1).runs, 10u);
  EXPECT_EQ(scheduler.stats().timing_fault_ticks, 0u);
}

TEST_F(SchedulerTest, TasksOfOneTickRunInTableOrder) {
  run_ticks(0, 7);
  const std::vector<TaskRun> tick7(runner.runs.end() - 2, runner.runs.end());
  EXPECT_EQ(tick7, (std::vector<TaskRun>{{7, 0}, {7, 2}}));
}

TEST_F(SchedulerTest, SecondCallWithinATickRunsNothing) {
  run_tick(0);
  run_tick(0, 499);  // still nearer to tick 0 than to tick 1
  EXPECT_EQ(runner.runs.size(), 1u);
  EXPECT_EQ(scheduler.stats().repeated_calls, 1u);
  run_tick(1);
  EXPECT_EQ(runner.runs.size(), 2u);
}

// A real-time loop's ticks jitter around their grid points on both sides of the first call's phase: each
// must still run exactly once (with the tick number rounded down, every tick that came earlier in its
// period than the first one read as a repeat and was lost).
TEST_F(SchedulerTest, TicksJitteringAroundTheFirstPhaseAreAllRun) {
  std::mt19937 rng(11u);
  std::uniform_int_distribution<std::int64_t> jitter(-450, 450);
  run_tick(0);
  for (std::int64_t t = 1; t <= 2000; ++t) {
    run_tick(t, jitter(rng));
  }
  EXPECT_EQ(scheduler.stats().repeated_calls, 0u);
  EXPECT_EQ(scheduler.stats().skipped_ticks, 0u);
  EXPECT_EQ(scheduler.current_tick(), 2000);
  EXPECT_EQ(ticks_of(0).size(), 2001u);
}

// A caller that passes its release grid (the real-time loops, the replay driver) may come up to a whole
// period late: every tick still runs once, its tasks see the grid time and not the clock, and only the
// deadlines see the lateness.
TEST_F(SchedulerTest, LateCallsWithTheirReleaseRunOnTheirGridPoint) {
  std::mt19937 rng(5u);
  std::uniform_int_distribution<std::int64_t> lateness(0, 999);
  for (std::int64_t t = 0; t <= 2000; ++t) {
    const std::int64_t release_us = kStartUs + t * 1000;
    scheduler.tick(release_us, release_us + (t == 0 ? 0 : lateness(rng)), runner);
  }
  EXPECT_EQ(scheduler.stats().repeated_calls, 0u);
  EXPECT_EQ(scheduler.stats().skipped_ticks, 0u);
  EXPECT_EQ(ticks_of(0).size(), 2001u);
  for (std::size_t i = 0; i < runner.runs.size(); ++i) {
    EXPECT_EQ(runner.grid_times[i], kStartUs + runner.runs[i].tick * 1000) << i;
  }
  EXPECT_EQ(scheduler.task(0).deadline_misses, 0u);  // 1000 us deadline, lateness under it
}

TEST_F(SchedulerTest, ClockGoingBackwardsIsCountedAndIgnored) {
  run_ticks(0, 5);
  const std::size_t runs = runner.runs.size();
  run_tick(3);
  EXPECT_EQ(scheduler.stats().clock_faults, 1u);
  EXPECT_EQ(scheduler.current_tick(), 5);
  EXPECT_EQ(runner.runs.size(), runs);
}

TEST_F(SchedulerTest, StallSkipsMissedReleasesWithoutCatchUpBurst) {
  run_ticks(0, 9);
  runner.runs.clear();
  run_tick(35);  // the caller was away for ticks 10..34
  // One run of the every-tick task, none of the others (13, 23, 33 and 27 have passed; none is due at 35).
  EXPECT_EQ(runner.runs, (std::vector<TaskRun>{{35, 0}}));
  EXPECT_EQ(scheduler.task(0).skipped_releases, 25u);
  EXPECT_EQ(scheduler.task(1).skipped_releases, 3u);
  EXPECT_EQ(scheduler.task(2).skipped_releases, 1u);
  EXPECT_EQ(scheduler.stats().skipped_ticks, 25u);
  EXPECT_EQ(scheduler.stats().stalls, 1u);
  EXPECT_EQ(scheduler.stats().timing_fault_ticks, 1u);
  // The schedule continues on its grid, not shifted by the stall.
  runner.runs.clear();
  run_ticks(36, 50);
  EXPECT_EQ(ticks_of(1), (std::vector<std::int64_t>{43}));
  EXPECT_EQ(ticks_of(2), (std::vector<std::int64_t>{47}));
  EXPECT_EQ(scheduler.stats().timing_fault_ticks, 1u);
}

TEST_F(SchedulerTest, StallEndingOnAReleaseRunsItOnce) {
  run_ticks(0, 9);
  runner.runs.clear();
  run_tick(43);
  EXPECT_EQ(runner.runs, (std::vector<TaskRun>{{43, 0}, {43, 1}}));
  EXPECT_EQ(scheduler.task(1).skipped_releases, 3u);  // 13, 23, 33
  EXPECT_EQ(scheduler.task(1).runs, 2u);              // 3 and 43
}

TEST_F(SchedulerTest, TickLongerThanOneMillisecondIsAnOverrun) {
  runner.cost(1, 1500, 3);
  run_ticks(0, 3);
  EXPECT_EQ(scheduler.stats().tick_overruns, 1u);
  EXPECT_EQ(scheduler.stats().timing_fault_ticks, 1u);
  EXPECT_EQ(scheduler.stats().tick_last_us, 1500u);
  EXPECT_EQ(scheduler.task(1).last_us, 1500u);
  EXPECT_EQ(scheduler.task(1).max_us, 1500u);
  // Task 1's deadline is 10 ms; task 0 had finished before task 1 started.
  EXPECT_EQ(scheduler.stats().deadline_misses, 0u);
  // The late call that follows is the overrun's consequence: skipped, but not a second fault.
  run_tick(5);
  EXPECT_EQ(scheduler.stats().skipped_ticks, 1u);
  EXPECT_EQ(scheduler.stats().stalls, 0u);
  EXPECT_EQ(scheduler.task(0).skipped_releases, 1u);
  EXPECT_EQ(scheduler.stats().timing_fault_ticks, 1u);
}

TEST_F(SchedulerTest, ExactlyOneMillisecondIsNoOverrun) {
  runner.cost(0, 1000, 2);
  run_ticks(0, 2);
  EXPECT_EQ(scheduler.stats().tick_overruns, 0u);
}

TEST(SchedulerDeadline, TaskCompletingAfterItsDeadlineIsCounted) {
  constexpr std::array<TaskConfig, 2> table = {{{1, 0, 300}, {1, 0, 1000}}};
  FakeCycleCounter cycles;
  Scheduler scheduler{table.data(), table.size(), cycles};
  RecordingRunner runner{scheduler, cycles};
  runner.cost(0, 400, 1);
  for (std::int64_t t = 0; t <= 2; ++t) {
    scheduler.tick(t * 1000, runner);
  }
  EXPECT_EQ(scheduler.task(0).deadline_misses, 1u);
  EXPECT_EQ(scheduler.task(1).deadline_misses, 0u);  // 400 us after release, inside its 1000 us
  EXPECT_EQ(scheduler.stats().deadline_misses, 1u);
  EXPECT_EQ(scheduler.stats().tick_overruns, 0u);
  EXPECT_EQ(scheduler.stats().timing_fault_ticks, 1u);
}

TEST(SchedulerDeadline, LateReleaseCountsTowardsTheDeadline) {
  constexpr std::array<TaskConfig, 1> table = {{{1, 0, 1000}}};
  FakeCycleCounter cycles;
  Scheduler scheduler{table.data(), table.size(), cycles};
  RecordingRunner runner{scheduler, cycles};
  runner.cost(0, 300);
  scheduler.tick(0, runner);
  scheduler.tick(1000 + 450, runner);  // 450 us late + 300 us: 750 us, in time
  EXPECT_EQ(scheduler.task(0).deadline_misses, 0u);
  runner.clear_costs();
  runner.cost(0, 600);
  scheduler.tick(2000 + 450, runner);  // 450 us late + 600 us: 1050 us
  EXPECT_EQ(scheduler.task(0).deadline_misses, 1u);
  EXPECT_EQ(scheduler.stats().tick_overruns, 0u);  // the tick itself took 300 us
}

TEST_F(SchedulerTest, ExecutionTimeKeepsLastAndMax) {
  runner.cost(1, 100, 3);
  runner.cost(1, 300, 13);
  runner.cost(1, 200, 23);
  run_ticks(0, 23);
  EXPECT_EQ(scheduler.task(1).last_us, 200u);
  EXPECT_EQ(scheduler.task(1).max_us, 300u);
  EXPECT_EQ(scheduler.stats().tick_max_us, 300u);
}

TEST_F(SchedulerTest, CpuLoadIsTheBusyShareOfEachHundredTickWindow) {
  runner.cost(0, 250);  // 250 us of every 1000 us tick
  run_ticks(0, 99);
  runner.clear_costs();
  runner.cost(0, 500);
  run_ticks(100, 199);  // tick 100 closes the window of ticks 0..99
  EXPECT_EQ(scheduler.stats().cpu_load_last_permille, 250u);
  runner.clear_costs();
  runner.cost(0, 100);
  run_ticks(200, 299);
  EXPECT_EQ(scheduler.stats().cpu_load_last_permille, 500u);
  run_tick(300);
  EXPECT_EQ(scheduler.stats().cpu_load_last_permille, 100u);
  EXPECT_EQ(scheduler.stats().cpu_load_max_permille, 500u);
}

TEST_F(SchedulerTest, CpuLoadWindowSpanningAStallUsesElapsedTicks) {
  runner.cost(0, 400);
  run_ticks(0, 49);  // 50 ticks of 400 us = 20 ms busy
  run_tick(200);     // window [0, 200): 20000 us / 200 ticks = 100 per mille
  EXPECT_EQ(scheduler.stats().cpu_load_last_permille, 100u);
}

TEST(SchedulerCycles, ExecutionTimeIsWrapSafe) {
  constexpr std::array<TaskConfig, 1> table = {{{1, 0, 1000}}};
  FakeCycleCounter cycles;
  cycles.jump(0xFFFFFF00u);  // 256 counts before the 32-bit wrap
  Scheduler scheduler{table.data(), table.size(), cycles};
  RecordingRunner runner{scheduler, cycles};
  runner.cost(0, 512);
  scheduler.tick(0, runner);
  EXPECT_EQ(scheduler.task(0).last_us, 512u);
}

TEST(SchedulerCycles, MicrosecondsFromAnyCounterRate) {
  EXPECT_EQ(cycles_to_us(168000u, 168000000u), 1000u);  // 168 MHz Cortex-M4 DWT
  EXPECT_EQ(cycles_to_us(25u, 25000000u), 1u);
  EXPECT_EQ(cycles_to_us(1000u, 1000000000u), 1u);  // ns host counter
  EXPECT_EQ(cycles_to_us(1000u, 0u), 0u);
}

}  // namespace
}  // namespace mu::fw
