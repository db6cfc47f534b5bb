#pragma once
// Instantiates every generated member template of every message of a codec with float, double and
// integer arguments, so that compilers check all of the generated code, not only what tests call.
// Used by generated_instantiation_test.cpp (GCC, mu_warnings) and generated_compile_check.cpp
// (clang++ and arm-none-eabi-g++, run by ctest).

#include <array>
#include <cstdint>

#include "features.hpp"
#include "floating_point.hpp"
#include "motohawk.hpp"
#include "multiplex.hpp"
#include "padding_bit_order.hpp"
#include "random_dbc.hpp"
#include "signed.hpp"

namespace mu::dbc_test {

template <typename Message>
int exercise_message() {
  typename Message::Raw raw = Message::init();
  std::array<std::uint8_t, 64> payload{};
  int status = Message::pack(payload.data(), payload.size(), raw);
  status += Message::unpack(raw, payload.data(), payload.size());
  Message::for_each_signal(raw, [&status](auto signal, auto& field) {
    using Signal = decltype(signal);
    field = Signal::encode(1.5);
    field = Signal::encode(2.5f);
    field = Signal::encode(3);
    status += Signal::is_sna(field) ? 1 : 0;
    status += Signal::is_in_range(field) ? 1 : 0;
    status += Signal::template decode<float>(field) > 0.0f ? 1 : 0;
    status += Signal::template decode<double>(field) > 0.0 ? 1 : 0;
  });
  const typename Message::Raw& const_raw = raw;
  Message::for_each_signal(const_raw, [&status](auto, const auto& field) { status += field != 0 ? 1 : 0; });
  return status;
}

template <typename ForEachMessage>
int exercise_codec(ForEachMessage for_each) {
  int status = 0;
  for_each([&status](auto message) { status += exercise_message<decltype(message)>(); });
  return status;
}

inline int exercise_all_generated_codecs() {
  int status = 0;
  status += exercise_codec([](auto f) { motohawk::for_each_message(f); });
  status += exercise_codec([](auto f) { padding::for_each_message(f); });
  status += exercise_codec([](auto f) { signed_vectors::for_each_message(f); });
  status += exercise_codec([](auto f) { multiplex::for_each_message(f); });
  status += exercise_codec([](auto f) { floating::for_each_message(f); });
  status += exercise_codec([](auto f) { features::for_each_message(f); });
  status += exercise_codec([](auto f) { random::for_each_message(f); });
  return status;
}

}  // namespace mu::dbc_test
