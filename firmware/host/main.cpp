// mu_ecu: the ECU application on a Linux host.
//   mu_ecu --can vcan0                           live on SocketCAN, 1 ms tick on CLOCK_MONOTONIC
//   mu_ecu --replay in.log --out out.log         offline on a candump log, on the log's time
// Exit status: 0 done, 1 a file, interface or calibration could not be used (or --strict stopped the
// replay), 2 bad command line (an output that is also an input or another output included).

#include <cstdio>
#include <exception>
#include <string>

#include "command_line.hpp"
#include "estimator/calibration.hpp"
#include "hal/calibration_json.hpp"
#include "live_session.hpp"
#include "replay_session.hpp"

namespace {

constexpr int kExitUnusable = 1;
constexpr int kExitUsage = 2;

bool load_calibration(const mu::host::Options& options, mu::est::Calibration<float>& calibration) {
  if (options.calibration_path.empty()) {
    mu::hal::CompiledInCalibration compiled_in;
    return compiled_in.load(calibration);
  }
  mu::hal::JsonCalibrationFile file(options.calibration_path);
  if (!file.load(calibration)) {
    std::fprintf(stderr, "mu_ecu: calibration refused: %s\n", file.error().message.c_str());
    return false;
  }
  return true;
}

int run(int argc, char** argv) {
  mu::host::Options options;
  std::string error;
  if (!mu::host::parse_command_line(argc, argv, options, error)) {
    std::fprintf(stderr, "mu_ecu: %s\n%s", error.c_str(), mu::host::kUsage);
    return kExitUsage;
  }
  if (options.mode == mu::host::Mode::kHelp) {
    std::fputs(mu::host::kUsage, stdout);
    return 0;
  }
  error = mu::host::find_overwritten_file(mu::host::named_files(options));
  if (!error.empty()) {
    std::fprintf(stderr, "mu_ecu: %s\n%s", error.c_str(), mu::host::kUsage);
    return kExitUsage;
  }
  mu::est::Calibration<float> calibration{};
  if (!load_calibration(options, calibration)) {
    return kExitUnusable;
  }
  return options.mode == mu::host::Mode::kLive ? mu::host::run_live_session(options, calibration)
                                               : mu::host::run_replay_session(options, calibration);
}

}  // namespace

int main(int argc, char** argv) {
  // The shell around the ECU allocates (arguments, the JSON loader); running out of memory there ends
  // the program with a message, not an abort.
  try {
    return run(argc, argv);
  } catch (const std::exception& exception) {
    std::fprintf(stderr, "mu_ecu: %s\n", exception.what());
  }
  return kExitUnusable;
}
