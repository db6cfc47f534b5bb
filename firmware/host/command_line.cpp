#include "command_line.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <set>
#include <vector>

#include "app/scheduler.hpp"

namespace mu::host {

const char* const kUsage =
    "usage: mu_ecu --can IFACE [--duration SECONDS] [--rt-priority N] [--calib FILE] [--quiet]\n"
    "       mu_ecu --replay IN.log --out OUT.log [--tx-interface NAME] [--tick-jitter US]\n"
    "              [--tick-loss PERCENT] [--seed N] [--trace TRACE.csv] [--max-gap SECONDS]\n"
    "              [--strict] [--calib FILE] [--quiet]\n"
    "  --can IFACE        run live on a SocketCAN interface (e.g. vcan0, can0), 1 ms tick\n"
    "  --duration SECONDS live only: stop after this long (default: run until SIGINT/SIGTERM)\n"
    "  --rt-priority N    live only: run under SCHED_FIFO priority N (1..99) with memory locked\n"
    "  --replay IN.log    run offline on a candump log, on the log's time, as fast as the CPU allows;\n"
    "                     - reads standard input\n"
    "  --out OUT.log      replay only: candump log of the ECU's output frames; - writes standard output.\n"
    "                     Outputs appear under their names only when the replay succeeded, and never\n"
    "                     overwrite an input or each other\n"
    "  --tx-interface N   replay only: interface name written on the output lines (default can0)\n"
    "  --tick-jitter US   replay only: run each 1 ms tick up to US microseconds (0..999) late, at random,\n"
    "                     as a loaded real-time target does\n"
    "  --tick-loss PERCENT replay only: leave out this share of the 1 ms ticks (0..50), at random, as a\n"
    "                     target that misses wake-ups does; --seed N (default 1) picks the sequences\n"
    "  --trace TRACE.csv  replay only: one CSV row per estimator step with its internal signals (v_x, v_y,\n"
    "                     slips, loads, filter states and standard deviations) for diagnosis\n"
    "  --max-gap SECONDS  replay only: a step between consecutive log timestamps longer than this, either\n"
    "                     way, is a discontinuity (default 5): the replay jumps it, the ECU's timing\n"
    "                     restarts after it (backwards: the rest of the log goes on from the latest time)\n"
    "  --strict           replay only: stop with an error at the first malformed line or discontinuity\n"
    "  --calib FILE       calibration file (format mu_ecu-calibration-1); default: compiled-in\n"
    "  --quiet            no status line per second on stderr\n"
    "exit status: 0 done, 1 a file, interface or calibration could not be used or --strict stopped the\n"
    "             replay, 2 bad command line (also: an output that is an input or another output)\n";

namespace {

constexpr std::size_t kMaxLinuxInterfaceName = 15;  // IFNAMSIZ - 1
constexpr std::size_t kMaxLogInterfaceName = 16;    // canlog::kMaxInterfaceLength
constexpr double kMaxDurationSeconds = 1.0e6;
constexpr int kMaxRtPriority = 99;  // sched_get_priority_max(SCHED_FIFO) on Linux
// A tick runs on its own grid point when it comes less than one period late (Scheduler::tick); one period
// late it is the next tick.
constexpr std::int64_t kMaxTickJitterUs = fw::Scheduler::kTickUs - 1;
// Beyond half the ticks lost the run measures a stalled target, not a disturbed one.
constexpr std::uint64_t kMaxTickLossPercent = 50;

// A whitespace-delimited token of printable ASCII, as candump writes interface names.
bool is_token(const std::string& text, std::size_t max_length) {
  if (text.empty() || text.size() > max_length) {
    return false;
  }
  for (const char c : text) {
    if (c <= ' ' || c >= '\x7F') {
      return false;
    }
  }
  return true;
}

bool parse_seconds(const std::string& text, std::int64_t& out_us) {
  if (text.empty() || text.find_first_not_of("0123456789.") != std::string::npos) {
    return false;
  }
  char* end = nullptr;
  errno = 0;
  const double seconds = std::strtod(text.c_str(), &end);
  if (errno != 0 || end != text.c_str() + text.size() || !(seconds > 0.0) || seconds > kMaxDurationSeconds) {
    return false;
  }
  out_us = static_cast<std::int64_t>(std::llround(seconds * 1.0e6));
  return out_us > 0;
}

// A decimal number from 0 to `max`, nothing else.
bool parse_bounded(const std::string& text, std::uint64_t max, std::uint64_t& out) {
  if (text.empty() || text.size() > 10U || text.find_first_not_of("0123456789") != std::string::npos) {
    return false;
  }
  out = std::stoull(text);
  return out <= max;
}

bool parse_priority(const std::string& text, int& out) {
  if (text.empty() || text.size() > 2U || text.find_first_not_of("0123456789") != std::string::npos) {
    return false;
  }
  out = std::stoi(text);
  return out >= 1 && out <= kMaxRtPriority;
}

class Parser {
 public:
  Parser(int argc, const char* const* argv) : words_(argv + 1, argv + argc) {}

  bool run(Options& out, std::string& error) {
    for (index_ = 0; index_ < words_.size(); ++index_) {
      if (!take(words_[index_], out)) {
        error = error_;
        return false;
      }
    }
    if (!check(out)) {
      error = error_;
      return false;
    }
    return true;
  }

 private:
  bool fail(const std::string& message) {
    error_ = message;
    return false;
  }

  bool value(const std::string& option, std::string& out) {
    if (index_ + 1U >= words_.size() || words_[index_ + 1U].empty()) {
      return fail(option + " needs a value");
    }
    out = words_[++index_];
    return true;
  }

  bool seconds_value(const std::string& option, std::int64_t& out_us) {
    std::string text;
    return value(option, text) && (parse_seconds(text, out_us) ||
                                   fail(option + ": \"" + text + "\" is not a positive number of seconds"));
  }

  bool take(const std::string& word, Options& out) {
    if (word == "--help" || word == "-h") {
      help_ = true;
      return true;
    }
    if (word.rfind("--", 0) != 0) {
      return fail("unexpected argument \"" + word + "\"");
    }
    if (!seen_.insert(word).second) {
      return fail(word + " given twice");
    }
    if (word == "--quiet") {
      out.quiet = true;
      return true;
    }
    if (word == "--strict") {
      out.strict = true;
      return true;
    }
    if (word == "--can") {
      return value(word, out.can_interface);
    }
    if (word == "--replay") {
      return value(word, out.replay_path);
    }
    if (word == "--out") {
      return value(word, out.out_path);
    }
    if (word == "--calib") {
      return value(word, out.calibration_path);
    }
    if (word == "--trace") {
      return value(word, out.trace_path);
    }
    if (word == "--tx-interface") {
      return value(word, out.tx_interface);
    }
    if (word == "--duration") {
      return seconds_value(word, out.duration_us);
    }
    if (word == "--max-gap") {
      return seconds_value(word, out.max_gap_us);
    }
    if (word == "--rt-priority") {
      std::string text;
      if (!value(word, text)) {
        return false;
      }
      return parse_priority(text, out.rt_priority) ||
             fail("--rt-priority: \"" + text + "\" is not a priority from 1 to 99");
    }
    if (word == "--tick-jitter" || word == "--tick-loss" || word == "--seed") {
      std::string text;
      if (!value(word, text)) {
        return false;
      }
      return numeric(word, text, out);
    }
    return fail("unknown option " + word);
  }

  bool numeric(const std::string& word, const std::string& text, Options& out) {
    std::uint64_t number = 0;
    if (word == "--tick-jitter") {
      if (!parse_bounded(text, kMaxTickJitterUs, number)) {
        return fail("--tick-jitter: \"" + text + "\" is not a number of microseconds from 0 to " +
                    std::to_string(kMaxTickJitterUs) +
                    " (under one tick: a tick one period late is the next one)");
      }
      out.tick_jitter_us = static_cast<std::int64_t>(number);
      return true;
    }
    if (word == "--tick-loss") {
      if (!parse_bounded(text, kMaxTickLossPercent, number)) {
        return fail("--tick-loss: \"" + text + "\" is not a whole percentage from 0 to " +
                    std::to_string(kMaxTickLossPercent));
      }
      out.tick_loss_percent = static_cast<std::uint32_t>(number);
      return true;
    }
    if (!parse_bounded(text, 0xFFFFFFFFU, number)) {
      return fail("--seed: \"" + text + "\" is not a number from 0 to 4294967295");
    }
    out.seed = static_cast<std::uint32_t>(number);
    return true;
  }

  bool given(const char* option) const { return seen_.count(option) != 0U; }

  bool check(Options& out) {
    if (help_) {
      out.mode = Mode::kHelp;
      return true;
    }
    const bool live = given("--can");
    const bool replay = given("--replay");
    if (live == replay) {
      return fail(live ? "--can and --replay exclude each other"
                       : "give either --can IFACE or --replay IN.log");
    }
    if (live) {
      out.mode = Mode::kLive;
      for (const char* option : {"--out", "--tx-interface", "--tick-jitter", "--tick-loss", "--seed",
                                 "--trace", "--max-gap", "--strict"}) {
        if (given(option)) {
          return fail(std::string(option) + " is for --replay only");
        }
      }
      return is_token(out.can_interface, kMaxLinuxInterfaceName) ||
             fail("--can: \"" + out.can_interface + "\" is not an interface name (1 to 15 characters)");
    }
    out.mode = Mode::kReplay;
    if (given("--duration")) {
      return fail("--duration is for --can only: a replay ends one second after the log's last frame");
    }
    if (given("--rt-priority")) {
      return fail("--rt-priority is for --can only: a replay does not run on real time");
    }
    if (!given("--out")) {
      return fail("--replay needs --out OUT.log");
    }
    if (given("--seed") && !given("--tick-jitter") && !given("--tick-loss")) {
      return fail("--seed picks the --tick-jitter and --tick-loss sequences: give one of them too");
    }
    return is_token(out.tx_interface, kMaxLogInterfaceName) ||
           fail("--tx-interface: \"" + out.tx_interface + "\" is not an interface name (1 to 16 characters)");
  }

  std::vector<std::string> words_;
  std::size_t index_ = 0;
  std::set<std::string> seen_;
  bool help_ = false;
  std::string error_;
};

}  // namespace

std::vector<NamedFile> named_files(const Options& options) {
  std::vector<NamedFile> files;
  const auto add = [&](const char* option, const std::string& path, bool output) {
    if (!path.empty()) {
      files.push_back(NamedFile{option, path, output});
    }
  };
  add("--replay", options.replay_path, false);
  add("--calib", options.calibration_path, false);
  add("--out", options.out_path, true);
  add("--trace", options.trace_path, true);
  return files;
}

bool parse_command_line(int argc, const char* const* argv, Options& out, std::string& error) {
  Options options;
  Parser parser(argc, argv);
  if (!parser.run(options, error)) {
    return false;
  }
  out = options;
  return true;
}

}  // namespace mu::host
