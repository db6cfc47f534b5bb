#pragma once
// Doubles shared by the HAL port tests.

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <initializer_list>
#include <string>
#include <vector>

#include "hal/byte_stream.hpp"
#include "hal/can_frame.hpp"
#include "hal/candump_log.hpp"
#include "hal/replay_port.hpp"

namespace mu::hal::test {

// Serves a string in reads whose sizes cycle through `pattern`, so that lines straddle reads differently.
class PatternedSource final : public ByteSource {
 public:
  PatternedSource(const std::string& text, std::vector<std::size_t> pattern)
      : text_(text), pattern_(std::move(pattern)) {}

  std::size_t read(char* buffer, std::size_t capacity) override {
    const std::size_t wanted = pattern_[next_++ % pattern_.size()];
    const std::size_t count = std::min({capacity, wanted, text_.size() - position_});
    std::memcpy(buffer, text_.data() + position_, count);
    position_ += count;
    return count;
  }

 private:
  const std::string& text_;
  std::vector<std::size_t> pattern_;
  std::size_t next_ = 0;
  std::size_t position_ = 0;
};

class StringSink final : public ByteSink {
 public:
  bool write(const char* data, std::size_t length) override {
    text.append(data, length);
    return true;
  }
  std::string text;
};

// Accepts `capacity` writes, then refuses every one.
class FailingSink final : public ByteSink {
 public:
  explicit FailingSink(std::size_t capacity) : remaining_(capacity) {}
  bool write(const char* data, std::size_t length) override {
    ++attempts;
    if (remaining_ == 0U) {
      return false;
    }
    --remaining_;
    text.append(data, length);
    return true;
  }
  std::string text;
  std::size_t attempts = 0;

 private:
  std::size_t remaining_;
};

class RecordingDiagnostics final : public canlog::DiagnosticSink {
 public:
  void report(const canlog::Diagnostic& diagnostic) override { diagnostics.push_back(diagnostic); }
  std::vector<canlog::Diagnostic> diagnostics;
};

class RecordingDiscontinuities final : public DiscontinuitySink {
 public:
  void report(const Discontinuity& discontinuity) override { discontinuities.push_back(discontinuity); }
  std::vector<Discontinuity> discontinuities;
};

inline CanFrame make_frame(std::uint32_t id, std::initializer_list<std::uint8_t> payload,
                           std::uint8_t flags = 0) {
  CanFrame frame{};
  frame.id = id;
  frame.flags = flags;
  frame.len = static_cast<std::uint8_t>(payload.size());
  std::copy(payload.begin(), payload.end(), frame.data.begin());
  return frame;
}

}  // namespace mu::hal::test
