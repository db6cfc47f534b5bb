#pragma once
// ByteSource/ByteSink over C stdio, for host tools and tests. Not built for the target.

#include <cstdio>

#include "hal/byte_stream.hpp"

namespace mu::hal {

// Reads an open FILE*; the caller keeps ownership and closes it.
class StdioByteSource final : public ByteSource {
 public:
  explicit StdioByteSource(std::FILE* file) : file_(file) {}

  std::size_t read(char* buffer, std::size_t capacity) override;
  // Distinguishes a read error from the end of the file after read() returned 0.
  bool failed() const;
  // The errno of the first failed read, 0 while none failed.
  int error() const { return error_; }

 private:
  std::FILE* file_;
  int error_ = 0;
};

// Writes to an open FILE*; the caller keeps ownership and closes it.
class StdioByteSink final : public ByteSink {
 public:
  explicit StdioByteSink(std::FILE* file) : file_(file) {}

  bool write(const char* data, std::size_t length) override;
  [[nodiscard]] bool flush();
  // The errno of the first failed write or flush, 0 while none failed.
  int error() const { return error_; }

 private:
  bool noted(bool ok);

  std::FILE* file_;
  int error_ = 0;
};

}  // namespace mu::hal
