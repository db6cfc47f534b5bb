#pragma once
// Byte-stream interfaces, so that parsers run unchanged over stdio (host), semihosting (target) or memory.
//
// The destructors are protected and non-virtual: nothing is ever deleted through these interfaces, and a
// virtual destructor would drag operator delete into heap-free target images. Implementations are `final`.

#include <algorithm>
#include <cstddef>
#include <cstring>

namespace mu::hal {

class ByteSource {
 public:
  // Copies up to `capacity` bytes into `buffer` and returns how many; 0 means the end of the stream (or an
  // error the implementation reports its own way). Never returns more than `capacity`.
  virtual std::size_t read(char* buffer, std::size_t capacity) = 0;

 protected:
  ByteSource() = default;
  ByteSource(const ByteSource&) = default;
  ByteSource& operator=(const ByteSource&) = default;
  ~ByteSource() = default;
};

class ByteSink {
 public:
  // Writes all `length` bytes or returns false.
  virtual bool write(const char* data, std::size_t length) = 0;

 protected:
  ByteSink() = default;
  ByteSink(const ByteSink&) = default;
  ByteSink& operator=(const ByteSink&) = default;
  ~ByteSink() = default;
};

// Reads a caller-owned buffer, e.g. a log image linked into a target test or handed to a fuzzer.
class MemoryByteSource final : public ByteSource {
 public:
  MemoryByteSource(const char* data, std::size_t size) : data_(data), size_(size) {}

  std::size_t read(char* buffer, std::size_t capacity) override {
    const std::size_t count = std::min(capacity, size_ - position_);
    if (count != 0U) {
      std::memcpy(buffer, data_ + position_, count);
    }
    position_ += count;
    return count;
  }

 private:
  const char* data_;
  std::size_t size_;
  std::size_t position_ = 0;
};

}  // namespace mu::hal
