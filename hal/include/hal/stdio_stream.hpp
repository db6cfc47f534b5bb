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

 private:
  std::FILE* file_;
};

// Writes to an open FILE*; the caller keeps ownership and closes it.
class StdioByteSink final : public ByteSink {
 public:
  explicit StdioByteSink(std::FILE* file) : file_(file) {}

  bool write(const char* data, std::size_t length) override;
  bool flush();

 private:
  std::FILE* file_;
};

}  // namespace mu::hal
