#include "hal/stdio_stream.hpp"

namespace mu::hal {

std::size_t StdioByteSource::read(char* buffer, std::size_t capacity) {
  return std::fread(buffer, 1, capacity, file_);
}

bool StdioByteSource::failed() const { return std::ferror(file_) != 0; }

bool StdioByteSink::write(const char* data, std::size_t length) {
  return std::fwrite(data, 1, length, file_) == length;
}

bool StdioByteSink::flush() { return std::fflush(file_) == 0; }

}  // namespace mu::hal
