#pragma once
// Content faults applied to a generated codec's Raw struct, signal by signal, from the DBC attributes the
// code generator emits (kHasSna, kSna, kRawMin, kRawMax, kBitLength, kIsSigned).

#include <cstdint>
#include <optional>

namespace mu::sim {

// A raw code the signal's bits can hold that lies outside the DBC range [kRawMin, kRawMax] and is not the
// SNA code; the one nearest the range, above it first. None when the range and SNA use every code.
template <typename Signal>
constexpr std::optional<typename Signal::raw_type> out_of_range_code() {
  using Raw = typename Signal::raw_type;
  if constexpr (Signal::kIsFloat || Signal::kBitLength >= 63U) {
    return std::nullopt;
  } else {
    const std::int64_t span = std::int64_t{1} << Signal::kBitLength;
    const std::int64_t lowest = Signal::kIsSigned ? -span / 2 : 0;
    const std::int64_t highest = Signal::kIsSigned ? span / 2 - 1 : span - 1;
    const auto usable = [](std::int64_t code) {
      return !Signal::kHasSna || code != static_cast<std::int64_t>(Signal::kSna);
    };
    for (std::int64_t code = static_cast<std::int64_t>(Signal::kRawMax) + 1; code <= highest; ++code) {
      if (usable(code)) {
        return static_cast<Raw>(code);
      }
    }
    for (std::int64_t code = static_cast<std::int64_t>(Signal::kRawMin) - 1; code >= lowest; --code) {
      if (usable(code)) {
        return static_cast<Raw>(code);
      }
    }
    return std::nullopt;
  }
}

template <typename Message>
void set_signals_sna(typename Message::Raw& raw) {
  Message::for_each_signal(raw, [](auto signal, auto& field) {
    using Signal = decltype(signal);
    if constexpr (Signal::kHasSna) {
      field = Signal::kSna;
    }
  });
}

template <typename Message>
void set_signals_out_of_range(typename Message::Raw& raw) {
  Message::for_each_signal(raw, [](auto signal, auto& field) {
    using Signal = decltype(signal);
    constexpr auto code = out_of_range_code<Signal>();
    if constexpr (code.has_value()) {
      field = *code;
    }
  });
}

}  // namespace mu::sim
