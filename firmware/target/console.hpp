#pragma once
// Messages for the semihosting console without printf: newlib's formatted output would bring in the
// floating-point printer and its heap paths. A line is assembled in a fixed buffer and written at once.

#include <array>
#include <cstddef>
#include <cstdint>

#include "board/semihosting.hpp"

namespace mu::target {

class ConsoleLine {
 public:
  static constexpr std::size_t kCapacity = 192;

  ConsoleLine& operator<<(const char* text) {
    while (text != nullptr && *text != '\0' && used_ + 1U < kCapacity) {
      text_[used_++] = *text++;
    }
    text_[used_] = '\0';
    return *this;
  }

  ConsoleLine& operator<<(std::uint64_t value) {
    std::array<char, 21> digits{};
    std::size_t count = 0;
    do {
      digits[count++] = static_cast<char>('0' + value % 10U);
      value /= 10U;
    } while (value != 0U);
    while (count > 0U && used_ + 1U < kCapacity) {
      text_[used_++] = digits[--count];
    }
    text_[used_] = '\0';
    return *this;
  }

  const char* c_str() const { return text_.data(); }
  // Writes the line and a newline to the semihosting console.
  void print() {
    *this << "\n";
    board::semihosting_write(text_.data());
  }

 private:
  std::array<char, kCapacity> text_{};
  std::size_t used_ = 0;
};

}  // namespace mu::target
