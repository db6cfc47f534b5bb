#pragma once
// The ECU's output frames (docs/can_interface.md 6, 0x300..0x310) read back from a candump log through the
// generated codec, with the E2E Profile 1 receiver rules applied per frame: a frame the receiver rejects is
// counted and not used, as a real consumer would discard it.

#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "eval/csv_table.hpp"
#include "eval/truth_series.hpp"
#include "hal/byte_stream.hpp"

namespace mu::eval {

// MUE_Status codes.
enum class OutputStatus : std::uint8_t {
  kInit = 0,
  kNotExcited = 1,
  kConverging = 2,
  kValid = 3,
  kDegraded = 4,
  kFault = 5,
  kSna = 15,
};

// One accepted MUE_RoadFriction frame in physical units; NaN where the frame carries the SNA code.
struct RoadFrictionSample {
  double time = 0.0;  // [s], log time minus the run's offset
  std::uint8_t status = static_cast<std::uint8_t>(OutputStatus::kSna);  // raw MUE_Status
  double mu = 0.0;
  double lower = 0.0;
  double upper = 0.0;
  double excitation = 0.0;  // [%]
  std::uint8_t source = 0;
  std::uint8_t road_class = 7;

  bool valid() const { return status == static_cast<std::uint8_t>(OutputStatus::kValid); }
};

// One accepted MUE_WheelMuLong (lateral = false) or MUE_WheelMuLat frame.
struct WheelMuSample {
  double time = 0.0;
  bool lateral = false;
  std::array<double, kWheels> mu{};  // NaN = SNA
};

struct OutputLog {
  std::vector<RoadFrictionSample> road_friction;
  std::vector<WheelMuSample> wheel_mu;
  std::map<std::uint32_t, std::size_t> frames_per_id;  // every frame in the log, accepted or not
  std::size_t e2e_errors = 0;  // output frames the E2E receiver rejected (CRC, counter, length)
  std::size_t malformed_lines = 0;
  std::size_t backwards_timestamps = 0;
};

struct OutputLogOptions {
  double time_offset = 0.0;  // [s] subtracted from every log time, to align the log with the truth
  WarningSink warn;          // malformed lines (with their line number) and other oddities
  // Called now and then with the bytes consumed so far (for progress on long logs).
  std::function<void(std::size_t)> progress;
};

OutputLog read_output_log(hal::ByteSource& source, const std::string& source_name,
                          const OutputLogOptions& options);
// Throws EvalError when the file cannot be opened or read.
OutputLog read_output_log_file(const std::string& path, const OutputLogOptions& options);

const char* status_name(std::uint8_t status);

}  // namespace mu::eval
