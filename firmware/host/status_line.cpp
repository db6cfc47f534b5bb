#include "status_line.hpp"

#include <array>
#include <cstdarg>
#include <cstdio>

#include "estimator/mu_estimator.hpp"

namespace mu::host {
namespace {

// The input frames' short names of MUE_Rx_* (docs/can_interface.md 6.4), in fw::InputFrame order.
constexpr std::array<const char*, fw::kInputFrameCount> kInputNames = {"WhlF", "WhlR", "VDY",
                                                                       "SAS",  "PT",   "INS"};

// Appends printf-style text; a line longer than the buffer is cut, which only shortens the status.
void append(std::string& line, const char* format, ...) __attribute__((format(printf, 2, 3)));
void append(std::string& line, const char* format, ...) {
  std::array<char, 256> buffer{};
  va_list arguments;
  va_start(arguments, format);
  const int length = std::vsnprintf(buffer.data(), buffer.size(), format, arguments);
  va_end(arguments);
  if (length > 0) {
    line.append(buffer.data());
  }
}

void append_estimate(std::string& line, const fw::EcuDiagnostics& d) {
  append(line, " | %s", est::to_string(d.status));
  if (d.estimate_available) {
    append(line, " mu %.3f [%.3f %.3f]", static_cast<double>(d.mu_peak), static_cast<double>(d.mu_lower),
           static_cast<double>(d.mu_upper));
  } else {
    line.append(" mu SNA");
  }
  if (d.excitation_available) {
    append(line, " exc %.0f %%", static_cast<double>(d.excitation * 100.0f));
  }
  if (d.calibration_error != est::CalibrationError::kNone) {
    append(line, " (calibration refused: %s)", est::to_string(d.calibration_error));
  }
}

void append_reception(std::string& line, const fw::EcuDiagnostics& d) {
  line.append(" | rx");
  for (std::size_t i = 0; i < d.rx.size(); ++i) {
    append(line, " %s %s", kInputNames[i], to_string(d.rx[i].code));
  }
  std::uint32_t e2e_rejects = 0;
  for (const fw::RxDiagnostics& rx : d.rx) {
    e2e_rejects += rx.counters.wrong_crc + rx.counters.repeated + rx.counters.wrong_sequence +
                   rx.counters.invalid_counter;
  }
  append(line, " e2e-rej %u", e2e_rejects);
}

void append_transmission(std::string& line, const fw::EcuDiagnostics& d) {
  append(line, " | tx %u ovr %u busoff %u err %u | bus %s", d.tx.sent, d.tx.overruns, d.tx.bus_off,
         d.tx.errors, to_string(d.bus_state));
}

void append_timing(std::string& line, const fw::EcuDiagnostics& d) {
  append(line, " | steps %u input-faults 0x%04X | step max %u us load max %.1f %% overruns %u skipped %u",
         d.estimator_steps, static_cast<unsigned>(d.input_faults), d.step_time_max_us,
         static_cast<double>(d.scheduler.cpu_load_max_permille) / 10.0, d.scheduler.tick_overruns,
         d.scheduler.skipped_ticks);
}

}  // namespace

const char* to_string(hal::BusState state) {
  switch (state) {
    case hal::BusState::kErrorActive:
      return "active";
    case hal::BusState::kErrorWarning:
      return "warning";
    case hal::BusState::kErrorPassive:
      return "passive";
    case hal::BusState::kBusOff:
      return "bus-off";
    case hal::BusState::kUnknown:
      return "unknown";
  }
  return "?";
}

const char* to_string(fw::RxCode code) {
  switch (code) {
    case fw::RxCode::kOk:
      return "ok";
    case fw::RxCode::kTimeout:
      return "timeout";
    case fw::RxCode::kE2eError:
      return "e2e";
    case fw::RxCode::kInvalidContent:
      return "invalid";
  }
  return "?";
}

std::string format_status(std::int64_t elapsed_us, const fw::EcuDiagnostics& diagnostics) {
  std::string line;
  append(line, "t %.3f s", static_cast<double>(elapsed_us) / 1.0e6);
  append_estimate(line, diagnostics);
  append_reception(line, diagnostics);
  append_transmission(line, diagnostics);
  append_timing(line, diagnostics);
  return line;
}

}  // namespace mu::host
