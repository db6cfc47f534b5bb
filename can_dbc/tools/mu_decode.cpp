// mu_decode: decodes a candump -L log against the ECU's CAN matrix (generated codec + E2E Profile 1)
// and prints one line per frame: time, ID, frame name, E2E verdict and every signal in physical units
// ("SNA" where the raw value is the signal-not-available code). Malformed log lines are reported on
// stderr with their line number and skipped; frames of unknown IDs are counted. A frame with a known ID
// in another format than the contract's classical data frame (CAN FD, remote) is shown as ignored and
// not decoded, because the ECU ignores it too.
//
// Usage: mu_decode [--strict] [LOG]      (LOG defaults to stdin)

#include <cerrno>
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>
#include <string>

#include "can_dbc/e2e_p1.hpp"
#include "hal/candump_log.hpp"
#include "hal/stdio_stream.hpp"
#include "mu_ecu_dbc.hpp"

namespace {

class StderrDiagnostics final : public mu::canlog::DiagnosticSink {
 public:
  explicit StderrDiagnostics(const char* source) : source_(source) {}
  void report(const mu::canlog::Diagnostic& diagnostic) override {
    if (diagnostic.timestamp_backwards) {
      std::fprintf(stderr, "%s:%zu: warning: timestamp goes backwards\n", source_, diagnostic.line);
    } else {
      std::fprintf(stderr, "%s:%zu: error: %s (line skipped)\n", source_, diagnostic.line,
                   mu::canlog::to_string(diagnostic.error));
    }
  }

 private:
  const char* source_;
};

// Decimal places that show one raw step of a signal with this factor.
int decimals_for(double factor) {
  const double step = std::fabs(factor);
  if (step >= 1.0 || step == 0.0) {
    return 0;
  }
  return static_cast<int>(std::ceil(-std::log10(step) - 1e-9));
}

template <typename Signal>
void print_signal(const typename Signal::raw_type& raw) {
  if (Signal::kHasSna && Signal::is_sna(raw)) {
    std::printf(" %s=SNA", Signal::kName);
    return;
  }
  std::printf(" %s=%.*f%s%s", Signal::kName, decimals_for(Signal::kFactor),
              Signal::template decode<double>(raw), Signal::kUnit[0] != '\0' ? " " : "", Signal::kUnit);
}

const char* format_of(const mu::hal::CanFrame& frame) {
  if (frame.is_fd()) {
    return "CAN FD frame";
  }
  return frame.is_rtr() ? "remote frame" : "error frame";
}

class Decoder {
 public:
  void decode(const mu::canlog::LogRecord& record) {
    const mu::hal::CanFrame& frame = record.frame;
    bool known = false;
    mu::can::for_each_message([&](auto message) {
      using Message = decltype(message);
      if (known || frame.id != Message::kFrameId || frame.is_extended() != Message::kIsExtended) {
        return;
      }
      known = true;
      print(record, message);
    });
    if (!known) {
      ++unknown_frames_;
    }
  }

  std::size_t unknown_frames() const { return unknown_frames_; }
  std::size_t e2e_errors() const { return e2e_errors_; }
  std::size_t ignored_frames() const { return ignored_frames_; }

 private:
  template <typename Message>
  void print(const mu::canlog::LogRecord& record, Message) {
    const mu::hal::CanFrame& frame = record.frame;
    std::printf("%10" PRId64 ".%06" PRId64 "  0x%03" PRIX32 "  %-24s", record.time_us / 1000000,
                record.time_us % 1000000, frame.id, Message::kName);
    if (!mu::hal::is_classical_data_frame(frame)) {
      std::printf("  ignored (%s: the ECU takes classical data frames only)\n", format_of(frame));
      ++ignored_frames_;
      return;
    }
    if (frame.len < Message::kLength) {
      std::printf("  wrong length %u\n", static_cast<unsigned>(frame.len));
      ++e2e_errors_;
      return;
    }
    if constexpr (Message::kHasE2e) {
      auto it = receivers_.try_emplace(Message::kFrameId, Message::kE2eDataId).first;
      const mu::e2e::P1Status status = it->second.check(frame.data.data(), frame.len);
      e2e_errors_ += mu::e2e::p1_accepted(status) ? 0u : 1u;
      std::printf("  %-14s", mu::e2e::to_string(status));
    }
    typename Message::Raw raw = Message::init();
    Message::unpack(raw, frame.data.data(), frame.len);
    Message::for_each_signal(raw, [](auto signal, auto& value) { print_signal<decltype(signal)>(value); });
    std::printf("\n");
  }

  std::map<std::uint32_t, mu::e2e::P1Receiver> receivers_;
  std::size_t unknown_frames_ = 0;
  std::size_t e2e_errors_ = 0;
  std::size_t ignored_frames_ = 0;
};

int usage() {
  std::fprintf(stderr, "usage: mu_decode [--strict] [LOG]\n");
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  bool strict = false;
  const char* path = nullptr;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--strict") == 0) {
      strict = true;
    } else if (argv[i][0] == '-' && argv[i][1] != '\0') {
      return usage();
    } else if (path == nullptr) {
      path = argv[i];
    } else {
      return usage();
    }
  }
  std::FILE* file = path != nullptr ? std::fopen(path, "rb") : stdin;
  if (file == nullptr) {
    std::fprintf(stderr, "mu_decode: cannot open %s: %s\n", path, std::strerror(errno));
    return 1;
  }
  const char* source = path != nullptr ? path : "<stdin>";
  mu::hal::StdioByteSource input(file);
  StderrDiagnostics diagnostics(source);
  mu::canlog::LogReader reader(
      input, strict ? mu::canlog::Strictness::kStopAtMalformed : mu::canlog::Strictness::kSkipMalformed,
      &diagnostics);
  Decoder decoder;
  mu::canlog::LogRecord record;
  mu::canlog::LogReader::Status status;
  while ((status = reader.next(record)) == mu::canlog::LogReader::Status::kRecord) {
    decoder.decode(record);
  }
  const bool read_failed = input.error() != 0;
  if (path != nullptr) {
    std::fclose(file);
  }
  std::fflush(stdout);  // the summary belongs after the table when both go to one terminal
  std::fprintf(
      stderr,
      "mu_decode: %zu frames, %zu malformed lines, %zu unknown IDs, %zu E2E errors, %zu ignored frames\n",
      reader.records(), reader.malformed_lines(), decoder.unknown_frames(), decoder.e2e_errors(),
      decoder.ignored_frames());
  if (read_failed) {
    std::fprintf(stderr, "mu_decode: cannot read %s: %s\n", source, std::strerror(input.error()));
    return 1;
  }
  return status == mu::canlog::LogReader::Status::kStopped ? 1 : 0;
}
