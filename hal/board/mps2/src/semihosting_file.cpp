#include "board/semihosting_file.hpp"

#include <cstring>

namespace mu::board {

SemihostingFileSource::SemihostingFileSource(const char* path)
    : handle_(semihosting_open(path, OpenMode::kReadBinary)) {}

SemihostingFileSource::~SemihostingFileSource() {
  if (is_open()) {
    static_cast<void>(semihosting_close(handle_));
  }
}

std::size_t SemihostingFileSource::read(char* buffer, std::size_t capacity) {
  if (!is_open() || failed_ || capacity == 0U) {
    return 0;
  }
  const std::int32_t count = semihosting_read(handle_, buffer, capacity);
  if (count < 0) {
    failed_ = true;
    return 0;
  }
  return static_cast<std::size_t>(count);
}

SemihostingFileSink::SemihostingFileSink(const char* path)
    : handle_(semihosting_open(path, OpenMode::kWriteBinary)) {}

SemihostingFileSink::~SemihostingFileSink() { static_cast<void>(close()); }

bool SemihostingFileSink::write(const char* data, std::size_t length) {
  if (!is_open() || failed_) {
    return false;
  }
  while (length > 0U) {
    if (used_ == buffer_.size() && !flush()) {
      return false;
    }
    const std::size_t room = buffer_.size() - used_;
    const std::size_t count = length < room ? length : room;
    std::memcpy(buffer_.data() + used_, data, count);
    used_ += count;
    data += count;
    length -= count;
  }
  return true;
}

bool SemihostingFileSink::flush() {
  if (!is_open() || failed_) {
    return false;
  }
  if (used_ != 0U && !semihosting_write_file(handle_, buffer_.data(), used_)) {
    failed_ = true;
    return false;
  }
  used_ = 0;
  return true;
}

bool SemihostingFileSink::close() {
  if (!is_open()) {
    return false;
  }
  const bool flushed = flush();
  const bool closed = semihosting_close(handle_);
  handle_ = -1;
  return flushed && closed;
}

CommandLine::CommandLine() {
  if (!semihosting_command_line(text_.data(), text_.size())) {
    return;
  }
  char* cursor = text_.data();
  while (*cursor != '\0' && count_ < kMaxArguments) {
    while (*cursor == ' ') {
      *cursor++ = '\0';
    }
    if (*cursor == '\0') {
      break;
    }
    arguments_[count_++] = cursor;
    while (*cursor != ' ' && *cursor != '\0') {
      ++cursor;
    }
  }
}

}  // namespace mu::board
