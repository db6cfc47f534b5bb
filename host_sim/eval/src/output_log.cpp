#include "eval/output_log.hpp"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <memory>

#include "can_dbc/e2e_p1.hpp"
#include "hal/candump_log.hpp"
#include "hal/stdio_stream.hpp"
#include "mu_ecu_dbc.hpp"

namespace mu::eval {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

template <typename Signal>
double physical(typename Signal::raw_type raw) {
  if (Signal::kHasSna && Signal::is_sna(raw)) {
    return kNaN;
  }
  return Signal::template decode<double>(raw);
}

class WarningDiagnostics final : public canlog::DiagnosticSink {
 public:
  WarningDiagnostics(const std::string& source, const WarningSink& warn) : source_(source), warn_(warn) {}

  void report(const canlog::Diagnostic& diagnostic) override {
    if (!warn_) {
      return;
    }
    const std::string where = source_ + ":" + std::to_string(diagnostic.line) + ": ";
    if (diagnostic.timestamp_backwards) {
      warn_(where + "timestamp goes backwards");
    } else {
      warn_(where + canlog::to_string(diagnostic.error) + " (line skipped)");
    }
  }

 private:
  const std::string& source_;
  const WarningSink& warn_;
};

// Counts the bytes that pass, for progress reports.
class CountingSource final : public hal::ByteSource {
 public:
  CountingSource(hal::ByteSource& inner, const std::function<void(std::size_t)>& progress)
      : inner_(inner), progress_(progress) {}

  std::size_t read(char* buffer, std::size_t capacity) override {
    const std::size_t count = inner_.read(buffer, capacity);
    consumed_ += count;
    if (progress_) {
      progress_(consumed_);
    }
    return count;
  }

 private:
  hal::ByteSource& inner_;
  const std::function<void(std::size_t)>& progress_;
  std::size_t consumed_ = 0;
};

class OutputDecoder {
 public:
  explicit OutputDecoder(double time_offset) : time_offset_(time_offset) {}

  void decode(const canlog::LogRecord& record, OutputLog& out) {
    const hal::CanFrame& frame = record.frame;
    ++out.frames_per_id[frame.id];
    if (frame.is_extended() || frame.is_error() || frame.is_rtr()) {
      return;
    }
    const double time = static_cast<double>(record.time_us) * 1e-6 - time_offset_;
    switch (frame.id) {
      case can::MUE_RoadFriction::kFrameId:
        accept<can::MUE_RoadFriction>(frame, out, [&](const can::MUE_RoadFriction::Raw& raw) {
          out.road_friction.push_back(road_friction(raw, time));
        });
        break;
      case can::MUE_WheelMuLong::kFrameId:
        accept<can::MUE_WheelMuLong>(frame, out, [&](const can::MUE_WheelMuLong::Raw& raw) {
          out.wheel_mu.push_back(wheel_mu_long(raw, time));
        });
        break;
      case can::MUE_WheelMuLat::kFrameId:
        accept<can::MUE_WheelMuLat>(frame, out, [&](const can::MUE_WheelMuLat::Raw& raw) {
          out.wheel_mu.push_back(wheel_mu_lat(raw, time));
        });
        break;
      case can::MUE_OptimalUtilization::kFrameId:
        accept<can::MUE_OptimalUtilization>(frame, out, [](const can::MUE_OptimalUtilization::Raw&) {});
        break;
      case can::MUE_Diagnostics::kFrameId:
        accept<can::MUE_Diagnostics>(frame, out, [](const can::MUE_Diagnostics::Raw&) {});
        break;
      default:
        break;
    }
  }

 private:
  template <typename Message, typename Use>
  void accept(const hal::CanFrame& frame, OutputLog& out, Use&& use) {
    auto receiver = receivers_.try_emplace(Message::kFrameId, Message::kE2eDataId).first;
    const e2e::P1Status status = receiver->second.check(frame.data.data(), frame.len);
    if (!e2e::p1_accepted(status)) {
      ++out.e2e_errors;
      return;
    }
    typename Message::Raw raw = Message::init();
    Message::unpack(raw, frame.data.data(), frame.len);
    use(raw);
  }

  static RoadFrictionSample road_friction(const can::MUE_RoadFriction::Raw& raw, double time) {
    using M = can::MUE_RoadFriction;
    RoadFrictionSample sample;
    sample.time = time;
    sample.status = raw.MUE_Status;
    sample.mu = physical<M::MUE_MuPeak>(raw.MUE_MuPeak);
    sample.lower = physical<M::MUE_MuLower>(raw.MUE_MuLower);
    sample.upper = physical<M::MUE_MuUpper>(raw.MUE_MuUpper);
    sample.excitation = physical<M::MUE_Excitation>(raw.MUE_Excitation);
    sample.source = raw.MUE_Source;
    sample.road_class = raw.MUE_RoadClass;
    return sample;
  }

  static WheelMuSample wheel_mu_long(const can::MUE_WheelMuLong::Raw& raw, double time) {
    using M = can::MUE_WheelMuLong;
    return {time,
            false,
            {physical<M::MUE_MuX_FL>(raw.MUE_MuX_FL), physical<M::MUE_MuX_FR>(raw.MUE_MuX_FR),
             physical<M::MUE_MuX_RL>(raw.MUE_MuX_RL), physical<M::MUE_MuX_RR>(raw.MUE_MuX_RR)}};
  }

  static WheelMuSample wheel_mu_lat(const can::MUE_WheelMuLat::Raw& raw, double time) {
    using M = can::MUE_WheelMuLat;
    return {time,
            true,
            {physical<M::MUE_MuY_FL>(raw.MUE_MuY_FL), physical<M::MUE_MuY_FR>(raw.MUE_MuY_FR),
             physical<M::MUE_MuY_RL>(raw.MUE_MuY_RL), physical<M::MUE_MuY_RR>(raw.MUE_MuY_RR)}};
  }

  double time_offset_;
  std::map<std::uint32_t, e2e::P1Receiver> receivers_;
};

struct FileCloser {
  void operator()(std::FILE* file) const { std::fclose(file); }
};

}  // namespace

OutputLog read_output_log(hal::ByteSource& source, const std::string& source_name,
                          const OutputLogOptions& options) {
  CountingSource counted(source, options.progress);
  WarningDiagnostics diagnostics(source_name, options.warn);
  canlog::LogReader reader(counted, canlog::Strictness::kSkipMalformed, &diagnostics);
  OutputDecoder decoder(options.time_offset);
  OutputLog out;
  canlog::LogRecord record;
  while (reader.next(record) == canlog::LogReader::Status::kRecord) {
    decoder.decode(record, out);
  }
  out.malformed_lines = reader.malformed_lines();
  out.backwards_timestamps = reader.backwards_timestamps();
  return out;
}

OutputLog read_output_log_file(const std::string& path, const OutputLogOptions& options) {
  const std::unique_ptr<std::FILE, FileCloser> file(std::fopen(path.c_str(), "rb"));
  if (!file) {
    throw EvalError(path + ": cannot be opened: " + std::strerror(errno));
  }
  hal::StdioByteSource source(file.get());
  OutputLog log = read_output_log(source, path, options);
  if (source.failed()) {
    throw EvalError(path + ": read error");
  }
  return log;
}

const char* status_name(std::uint8_t status) {
  switch (static_cast<OutputStatus>(status)) {
    case OutputStatus::kInit:
      return "Init";
    case OutputStatus::kNotExcited:
      return "NotExcited";
    case OutputStatus::kConverging:
      return "Converging";
    case OutputStatus::kValid:
      return "Valid";
    case OutputStatus::kDegraded:
      return "Degraded";
    case OutputStatus::kFault:
      return "Fault";
    case OutputStatus::kSna:
      return "SNA";
  }
  return "invalid";
}

}  // namespace mu::eval
