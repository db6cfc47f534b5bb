// mu_ecu's shell: the command line, the live tick's release schedule, the status line.

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "app/tick_schedule.hpp"
#include "command_line.hpp"
#include "status_line.hpp"

namespace mu::host {
namespace {

struct Parsed {
  bool ok;
  Options options;
  std::string error;
};

Parsed parse(std::vector<const char*> words) {
  words.insert(words.begin(), "mu_ecu");
  Parsed parsed{false, Options{}, ""};
  parsed.ok = parse_command_line(static_cast<int>(words.size()), words.data(), parsed.options, parsed.error);
  return parsed;
}

TEST(hal, CommandLineLiveMode) {
  const Parsed p =
      parse({"--can", "vcan0", "--calib", "c.json", "--duration", "2.5", "--rt-priority", "40", "--quiet"});
  ASSERT_TRUE(p.ok) << p.error;
  EXPECT_EQ(p.options.mode, Mode::kLive);
  EXPECT_EQ(p.options.can_interface, "vcan0");
  EXPECT_EQ(p.options.calibration_path, "c.json");
  EXPECT_EQ(p.options.duration_us, 2500000);
  EXPECT_EQ(p.options.rt_priority, 40);
  EXPECT_TRUE(p.options.quiet);
}

TEST(hal, CommandLineReplayMode) {
  const Parsed p = parse({"--replay", "in.log", "--out", "out.log"});
  ASSERT_TRUE(p.ok) << p.error;
  EXPECT_EQ(p.options.mode, Mode::kReplay);
  EXPECT_EQ(p.options.replay_path, "in.log");
  EXPECT_EQ(p.options.out_path, "out.log");
  EXPECT_EQ(p.options.tx_interface, "can0");
  EXPECT_TRUE(p.options.calibration_path.empty());
  EXPECT_FALSE(p.options.quiet);
  EXPECT_EQ(p.options.rt_priority, 0);
  EXPECT_EQ(parse({"--replay", "a", "--out", "b", "--tx-interface", "vcan0"}).options.tx_interface, "vcan0");
  EXPECT_TRUE(p.options.trace_path.empty());
  EXPECT_EQ(parse({"--replay", "a", "--out", "b", "--trace", "t.csv"}).options.trace_path, "t.csv");
}

TEST(hal, CommandLineReplayDiscontinuityOptions) {
  const Parsed defaults = parse({"--replay", "-", "--out", "-"});
  ASSERT_TRUE(defaults.ok) << defaults.error;
  EXPECT_EQ(defaults.options.replay_path, "-");
  EXPECT_EQ(defaults.options.out_path, "-");
  EXPECT_EQ(defaults.options.max_gap_us, 5000000);
  EXPECT_FALSE(defaults.options.strict);
  const Parsed p = parse({"--replay", "a", "--out", "b", "--max-gap", "0.25", "--strict"});
  ASSERT_TRUE(p.ok) << p.error;
  EXPECT_EQ(p.options.max_gap_us, 250000);
  EXPECT_TRUE(p.options.strict);
}

TEST(hal, CommandLineHelp) {
  EXPECT_EQ(parse({"--help"}).options.mode, Mode::kHelp);
  EXPECT_EQ(parse({"-h"}).options.mode, Mode::kHelp);
}

TEST(hal, CommandLineRefusals) {
  const std::vector<std::pair<std::vector<const char*>, std::string>> cases = {
      {{}, "give either --can IFACE or --replay IN.log"},
      {{"--can", "vcan0", "--replay", "x.log", "--out", "y"}, "--can and --replay exclude each other"},
      {{"--replay", "x.log"}, "--replay needs --out OUT.log"},
      {{"--can"}, "--can needs a value"},
      {{"--can", ""}, "--can needs a value"},
      {{"--can", "a_name_of_16_chr"},
       "--can: \"a_name_of_16_chr\" is not an interface name (1 to 15 characters)"},
      {{"--can", "vcan0", "--out", "y"}, "--out is for --replay only"},
      {{"--can", "vcan0", "--trace", "t.csv"}, "--trace is for --replay only"},
      {{"--replay", "x", "--out", "y", "--duration", "3"}, "--duration is for --can only"},
      {{"--can", "vcan0", "--duration", "0"}, "--duration: \"0\" is not a positive number of seconds"},
      {{"--can", "vcan0", "--duration", "-1"}, "--duration: \"-1\" is not a positive number of seconds"},
      {{"--can", "vcan0", "--duration", "1e3"}, "--duration: \"1e3\" is not a positive number of seconds"},
      {{"--can", "vcan0", "--can", "vcan1"}, "--can given twice"},
      {{"--can", "vcan0", "--rt-priority", "0"}, "--rt-priority: \"0\" is not a priority from 1 to 99"},
      {{"--can", "vcan0", "--rt-priority", "100"}, "--rt-priority: \"100\" is not a priority from 1 to 99"},
      {{"--replay", "x", "--out", "y", "--rt-priority", "5"}, "--rt-priority is for --can only"},
      {{"--can", "vcan0", "--speed", "5"}, "unknown option --speed"},
      {{"vcan0"}, "unexpected argument \"vcan0\""},
      {{"--replay", "x", "--out", "y", "--tx-interface", "a b"},
       "--tx-interface: \"a b\" is not an interface name"},
      {{"--replay", "x", "--out", "y", "--max-gap", "0"},
       "--max-gap: \"0\" is not a positive number of seconds"},
      {{"--can", "vcan0", "--max-gap", "3"}, "--max-gap is for --replay only"},
      {{"--can", "vcan0", "--strict"}, "--strict is for --replay only"},
      {{"--replay", "x", "--out", "y", "--tick-jitter", "1000"}, "--tick-jitter: \"1000\" is not a number"},
      {{"--replay", "x", "--out", "y", "--tick-loss", "51"}, "--tick-loss: \"51\" is not a whole percentage"},
      {{"--replay", "x", "--out", "y", "--tick-loss", "0.5"}, "--tick-loss: \"0.5\" is not a whole"},
      {{"--can", "vcan0", "--tick-loss", "1"}, "--tick-loss is for --replay only"},
  };
  for (const auto& [words, message] : cases) {
    const Parsed p = parse(words);
    EXPECT_FALSE(p.ok) << message;
    EXPECT_EQ(p.error.rfind(message, 0), 0U) << "got: " << p.error;
  }
}

TEST(hal, ReleaseFollowsTheGridWhenOnTime) {
  EXPECT_EQ(fw::next_release(5000, 5400, 1000).at_us, 6000);
  EXPECT_EQ(fw::next_release(5000, 5400, 1000).dropped, 0U);
  // Late by less than one period: the next tick runs at once, still on its grid point.
  EXPECT_EQ(fw::next_release(5000, 6999, 1000).at_us, 6000);
  EXPECT_EQ(fw::next_release(5000, 6999, 1000).dropped, 0U);
}

TEST(hal, ReleaseAfterAStallDropsTheMissedTicksInsteadOfBursting) {
  // Woke at 9.5 ms after the 5 ms tick: grid points 6, 7, 8 are gone, 9 runs now, 10 is next.
  const fw::Release late = fw::next_release(5000, 9500, 1000);
  EXPECT_EQ(late.at_us, 9000);
  EXPECT_EQ(late.dropped, 3U);
  const fw::Release after = fw::next_release(late.at_us, 9600, 1000);
  EXPECT_EQ(after.at_us, 10000);
  EXPECT_EQ(after.dropped, 0U);
  // Simulate a loop whose every 7th tick takes 3.4 ms: never two releases at or before the same instant.
  std::int64_t release = 0;
  std::int64_t now = 0;
  std::uint32_t dropped = 0;
  for (int tick = 1; tick <= 700; ++tick) {
    now = std::max(now, release) + (tick % 7 == 0 ? 3400 : 200);
    const fw::Release next = fw::next_release(release, now, 1000);
    EXPECT_EQ(next.at_us % 1000, 0);
    EXPECT_GT(next.at_us, release);
    EXPECT_GT(next.at_us + 1000, now);  // at most one release already due: no burst
    dropped += next.dropped;
    release = next.at_us;
  }
  EXPECT_EQ(dropped, 200U);  // each stall of 3.4 ms (plus 0.2 ms) passes two grid points
}

TEST(hal, StatusLineShowsEstimateReceptionAndTransmission) {
  fw::EcuDiagnostics d{};
  d.status = est::EstimatorStatus::kValid;
  d.estimate_available = true;
  d.mu_peak = 0.8125f;
  d.mu_lower = 0.75f;
  d.mu_upper = 0.875f;
  d.excitation_available = true;
  d.excitation = 0.34f;
  d.rx[4].code = fw::RxCode::kTimeout;
  d.rx[1].code = fw::RxCode::kE2eError;
  d.rx[1].counters.wrong_crc = 2;
  d.rx[2].counters.repeated = 1;
  d.tx.sent = 2300;
  d.tx.overruns = 4;
  d.bus_state = hal::BusState::kErrorPassive;
  d.estimator_steps = 118;
  d.input_faults = 0x12;
  d.step_time_max_us = 45;
  d.scheduler.cpu_load_max_permille = 15;
  d.scheduler.tick_overruns = 2;
  d.scheduler.skipped_ticks = 7;
  const std::string line = format_status(12000000, d);
  EXPECT_EQ(line,
            "t 12.000 s | Valid mu 0.812 [0.750 0.875] exc 34 % | rx WhlF ok WhlR e2e VDY ok SAS ok PT "
            "timeout INS ok "
            "e2e-rej 3 | tx 2300 ovr 4 busoff 0 err 0 | bus passive | steps 118 input-faults 0x0012 | step "
            "max 45 us "
            "load max 1.5 % overruns 2 skipped 7");
  d.estimate_available = false;
  EXPECT_NE(format_status(0, d).find("Valid mu SNA"), std::string::npos);
}

}  // namespace
}  // namespace mu::host
