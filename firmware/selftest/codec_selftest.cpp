// On-target self-test of the CAN contract: encodes one conformance frame (MUE_RoadFriction, counter 5, from
// tests/contract/data/can_matrix_vectors.tsv) with the generated codec and E2E P1 in float32 arithmetic and
// compares it byte for byte. Exit status 0 = pass; QEMU forwards it as its own exit status.

#include <cstddef>
#include <cstdint>

#include "board/semihosting.hpp"
#include "can_dbc/e2e_p1.hpp"
#include "mu_ecu_dbc.hpp"

namespace {

using RoadFriction = mu::can::MUE_RoadFriction;

constexpr std::uint8_t kExpected[RoadFriction::kLength] = {0x6C, 0x35, 0x52, 0x53, 0x19, 0xE1, 0x36, 0x03};
constexpr std::uint8_t kCounter = 5;

void encode_vector(std::uint8_t* payload) {
  RoadFriction::Raw raw = RoadFriction::init();
  raw.MUE_Status = 3;
  raw.MUE_MuPeak = RoadFriction::MUE_MuPeak::encode(0.85f);
  raw.MUE_MuLower = RoadFriction::MUE_MuLower::encode(0.81f);
  raw.MUE_MuUpper = RoadFriction::MUE_MuUpper::encode(0.90f);
  raw.MUE_RoadClass = 3;
  raw.MUE_Source = 3;
  raw.MUE_Excitation = RoadFriction::MUE_Excitation::encode(12.0f);
  RoadFriction::pack(payload, RoadFriction::kLength, raw);
  mu::e2e::p1_protect(payload, RoadFriction::kLength, RoadFriction::kE2eDataId, kCounter);
}

void append_hex(char*& out, std::uint8_t byte) {
  constexpr char kDigits[] = "0123456789ABCDEF";
  *out++ = kDigits[byte >> 4u];
  *out++ = kDigits[byte & 0xFu];
}

}  // namespace

extern "C" int firmware_main() {
  std::uint8_t payload[RoadFriction::kLength] = {};
  encode_vector(payload);

  char line[64] = "selftest MUE_RoadFriction ";
  char* out = line;
  while (*out != '\0') {
    ++out;
  }
  bool equal = true;
  for (std::size_t i = 0; i < RoadFriction::kLength; ++i) {
    append_hex(out, payload[i]);
    equal = equal && payload[i] == kExpected[i];
  }
  const char* verdict = equal ? " PASS\n" : " FAIL\n";
  while (*verdict != '\0') {
    *out++ = *verdict++;
  }
  *out = '\0';
  mu::board::semihosting_write(line);
  return equal ? 0 : 1;
}
