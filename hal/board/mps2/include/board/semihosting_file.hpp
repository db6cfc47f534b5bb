#pragma once
// Host files over semihosting as the HAL's byte streams, and the command line split into arguments: what
// the target replay image needs to read a candump log from the host and write its output log back.

#include <array>
#include <cstddef>

#include "board/semihosting.hpp"
#include "hal/byte_stream.hpp"

namespace mu::board {

// Reads a host file straight into the caller's buffer (the log reader already reads in large chunks).
class SemihostingFileSource final : public hal::ByteSource {
 public:
  explicit SemihostingFileSource(const char* path);
  ~SemihostingFileSource();
  SemihostingFileSource(const SemihostingFileSource&) = delete;
  SemihostingFileSource& operator=(const SemihostingFileSource&) = delete;

  bool is_open() const { return handle_ >= 0; }
  // True once a read failed (as opposed to reaching the end of the file).
  bool failed() const { return failed_; }
  std::size_t read(char* buffer, std::size_t capacity) override;

 private:
  SemihostingHandle handle_;
  bool failed_ = false;
};

// Writes a host file through a buffer: every semihosting call stops the core, so lines are batched.
class SemihostingFileSink final : public hal::ByteSink {
 public:
  static constexpr std::size_t kBufferSize = 1024;

  explicit SemihostingFileSink(const char* path);
  ~SemihostingFileSink();
  SemihostingFileSink(const SemihostingFileSink&) = delete;
  SemihostingFileSink& operator=(const SemihostingFileSink&) = delete;

  bool is_open() const { return handle_ >= 0; }
  bool write(const char* data, std::size_t length) override;
  // Writes out the buffer; false if the host refused (then every later write fails too).
  bool flush();
  // Flushes and closes; false if anything written since opening was lost.
  bool close();

 private:
  SemihostingHandle handle_;
  bool failed_ = false;
  std::size_t used_ = 0;
  std::array<char, kBufferSize> buffer_{};
};

// The semihosting command line split at spaces (no quoting: paths must not contain spaces).
class CommandLine {
 public:
  static constexpr std::size_t kMaxArguments = 8;
  static constexpr std::size_t kMaxLength = 512;

  // Empty (count() == 0) when the host gave no command line or it was too long.
  CommandLine();

  std::size_t count() const { return count_; }
  // Argument `index`, or nullptr past the end. Argument 0 is the program name.
  const char* argument(std::size_t index) const { return index < count_ ? arguments_[index] : nullptr; }

 private:
  std::array<char, kMaxLength> text_{};
  std::array<const char*, kMaxArguments> arguments_{};
  std::size_t count_ = 0;
};

}  // namespace mu::board
