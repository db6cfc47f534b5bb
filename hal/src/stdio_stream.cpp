#include "hal/stdio_stream.hpp"

#include <cerrno>

namespace mu::hal {
namespace {

// errno right after the failing call; the caller's own work before it reports may overwrite errno.
int first_error(int kept) {
  if (kept != 0) {
    return kept;
  }
  return errno != 0 ? errno : EIO;
}

}  // namespace

std::size_t StdioByteSource::read(char* buffer, std::size_t capacity) {
  const std::size_t count = std::fread(buffer, 1, capacity, file_);
  if (count < capacity && failed()) {
    error_ = first_error(error_);
  }
  return count;
}

bool StdioByteSource::failed() const { return std::ferror(file_) != 0; }

bool StdioByteSink::write(const char* data, std::size_t length) {
  return noted(std::fwrite(data, 1, length, file_) == length);
}

bool StdioByteSink::flush() { return noted(std::fflush(file_) == 0); }

bool StdioByteSink::noted(bool ok) {
  if (!ok) {
    error_ = first_error(error_);
  }
  return ok;
}

}  // namespace mu::hal
