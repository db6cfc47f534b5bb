// The generated codec (mu_ecu_dbc.hpp from can_dbc/mu_ecu.dbc) plus E2E P1 against the conformance frames
// of an independent encoder (data/can_matrix_vectors.tsv): every row must encode to its exact bytes and its
// bytes must decode to its physical values, in double and in float.

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cfloat>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <limits>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <type_traits>
#include <vector>

#include "can_dbc/e2e_p1.hpp"
#include "mu_ecu_dbc.hpp"

namespace {

constexpr const char* kSna = "SNA";

struct VectorRow {
  std::string message;
  std::uint32_t can_id = 0;
  std::uint8_t counter = 0;
  std::map<std::string, std::string> values;  // physical value as written, or "SNA"
  std::vector<std::uint8_t> payload;
};

std::vector<std::string> split(const std::string& text, char separator) {
  std::vector<std::string> parts;
  std::stringstream stream(text);
  std::string part;
  while (std::getline(stream, part, separator)) parts.push_back(part);
  return parts;
}

std::vector<std::uint8_t> parse_hex(const std::string& hex) {
  std::vector<std::uint8_t> bytes;
  for (std::size_t i = 0; i + 1 < hex.size(); i += 2) {
    bytes.push_back(static_cast<std::uint8_t>(std::stoul(hex.substr(i, 2), nullptr, 16)));
  }
  return bytes;
}

std::vector<VectorRow> read_vectors() {
  std::ifstream in(MU_CONTRACT_DATA_DIR "/can_matrix_vectors.tsv");
  EXPECT_TRUE(in.good()) << "cannot open " << MU_CONTRACT_DATA_DIR "/can_matrix_vectors.tsv";
  std::vector<VectorRow> rows;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    const auto columns = split(line, '\t');
    EXPECT_EQ(columns.size(), 5u) << line;
    if (columns.size() != 5u) continue;
    VectorRow row;
    row.message = columns[0];
    row.can_id = static_cast<std::uint32_t>(std::stoul(columns[1], nullptr, 16));
    row.counter = static_cast<std::uint8_t>(std::stoul(columns[2]));
    for (const auto& item : split(columns[3], ';')) {
      const auto eq = item.find('=');
      row.values[item.substr(0, eq)] = item.substr(eq + 1);
    }
    row.payload = parse_hex(columns[4]);
    rows.push_back(row);
  }
  return rows;
}

const std::vector<VectorRow>& vectors() {
  static const std::vector<VectorRow> rows = read_vectors();
  return rows;
}

bool ends_with(const std::string& text, const std::string& suffix) {
  return text.size() >= suffix.size() &&
         text.compare(text.size() - suffix.size(), suffix.size(), suffix) == 0;
}

// The E2E signals are not in the vectors' signal lists: the counter is its own column and the CRC is byte 0.
bool is_e2e_crc(const std::string& name) { return ends_with(name, "_CRC"); }
bool is_e2e_counter(const std::string& name) { return ends_with(name, "_Counter"); }

// Calls f(M{}) for the generated message named `name`; false if there is none.
template <typename F>
bool with_message(const std::string& name, F&& f) {
  bool found = false;
  mu::can::for_each_message([&](auto message) {
    using M = decltype(message);
    if (name == M::kName) {
      found = true;
      f(message);
    }
  });
  return found;
}

template <typename M>
using Payload = std::array<std::uint8_t, M::kLength>;

// Physical values -> raw through the generated encode<T>, counter set, packed, then P1-protected.
template <typename M, typename T>
Payload<M> encode_row(const VectorRow& row) {
  auto raw = M::init();
  std::set<std::string> used;
  M::for_each_signal(raw, [&](auto signal, auto& field) {
    using S = decltype(signal);
    using Field = std::remove_reference_t<decltype(field)>;
    const std::string name = S::kName;
    if (is_e2e_crc(name)) return;
    if (is_e2e_counter(name)) {
      field = static_cast<Field>(row.counter);
      return;
    }
    const auto it = row.values.find(name);
    if (it == row.values.end()) {
      ADD_FAILURE() << name << " has no value in the vector";
      return;
    }
    used.insert(name);
    if (it->second == kSna) {
      EXPECT_TRUE(S::kHasSna) << name << " is SNA in the vector but has no SNA code";
      field = S::kSna;
    } else {
      field = S::template encode<T>(static_cast<T>(std::stod(it->second)));
    }
  });
  for (const auto& [name, value] : row.values) {
    EXPECT_TRUE(used.count(name) == 1u) << name << " is not a signal of " << M::kName;
  }
  Payload<M> payload{};
  EXPECT_EQ(M::pack(payload.data(), payload.size(), raw), static_cast<int>(M::kLength));
  mu::e2e::p1_protect(payload.data(), payload.size(), M::kE2eDataId, row.counter);
  return payload;
}

std::string hex(const std::uint8_t* data, std::size_t size) {
  std::string out;
  char byte[3];
  for (std::size_t i = 0; i < size; ++i) {
    std::snprintf(byte, sizeof byte, "%02X", data[i]);
    out += byte;
  }
  return out;
}

template <typename T>
void expect_physical(T decoded, double expected, const std::string& name) {
  // double: the row's decimal is the scaled raw value, so only binary rounding separates them.
  // float: the decimal, the factor and the product are each rounded once to float: 3 half-ulps at most.
  const double tolerance = std::is_same_v<T, float>
                               ? 1.5 * static_cast<double>(FLT_EPSILON) * std::max(1.0, std::fabs(expected))
                               : 1e-12 * std::max(1.0, std::fabs(expected));
  EXPECT_NEAR(static_cast<double>(decoded), expected, tolerance) << name;
}

// Unpacks the row's bytes and checks every signal against the row.
template <typename M>
void check_decode(const VectorRow& row) {
  typename M::Raw raw{};
  ASSERT_EQ(M::unpack(raw, row.payload.data(), row.payload.size()), 0);
  M::for_each_signal(raw, [&](auto signal, auto& field) {
    using S = decltype(signal);
    const std::string name = S::kName;
    if (is_e2e_crc(name)) {
      EXPECT_EQ(static_cast<unsigned>(field), row.payload[0]) << name;
      return;
    }
    if (is_e2e_counter(name)) {
      EXPECT_EQ(static_cast<unsigned>(field), row.counter) << name;
      return;
    }
    const auto it = row.values.find(name);
    ASSERT_NE(it, row.values.end()) << name;
    if (it->second == kSna) {
      EXPECT_TRUE(S::is_sna(field)) << name;
      return;
    }
    EXPECT_FALSE(S::is_sna(field)) << name;
    EXPECT_TRUE(S::is_in_range(field)) << name;
    const double expected = std::stod(it->second);
    expect_physical(S::template decode<double>(field), expected, name);
    expect_physical(S::template decode<float>(field), expected, name);
  });
}

std::string describe(const VectorRow& row) { return row.message + " counter " + std::to_string(row.counter); }

TEST(ContractVectors, FileHasEveryGeneratedMessage) {
  ASSERT_EQ(vectors().size(), 15u);
  std::set<std::string> in_vectors;
  for (const auto& row : vectors()) in_vectors.insert(row.message);
  std::size_t messages = 0;
  mu::can::for_each_message([&](auto message) {
    ++messages;
    EXPECT_EQ(in_vectors.count(decltype(message)::kName), 1u) << decltype(message)::kName;
  });
  EXPECT_EQ(messages, 11u);
  EXPECT_EQ(in_vectors.size(), messages);
}

TEST(ContractVectors, EveryRowEncodesToItsBytes) {
  for (const auto& row : vectors()) {
    SCOPED_TRACE(describe(row));
    const bool found = with_message(row.message, [&](auto message) {
      using M = decltype(message);
      EXPECT_EQ(M::kFrameId, row.can_id);
      ASSERT_EQ(M::kLength, row.payload.size());
      const auto payload = encode_row<M, double>(row);
      EXPECT_EQ(hex(payload.data(), payload.size()), hex(row.payload.data(), row.payload.size()));
    });
    EXPECT_TRUE(found) << "no generated message " << row.message;
  }
}

TEST(ContractVectors, EveryRowEncodesToItsBytesFromFloat) {
  for (const auto& row : vectors()) {
    SCOPED_TRACE(describe(row));
    with_message(row.message, [&](auto message) {
      using M = decltype(message);
      const auto payload = encode_row<M, float>(row);
      EXPECT_EQ(hex(payload.data(), payload.size()), hex(row.payload.data(), row.payload.size()));
    });
  }
}

TEST(ContractVectors, EveryRowDecodesToItsValues) {
  for (const auto& row : vectors()) {
    SCOPED_TRACE(describe(row));
    EXPECT_TRUE(with_message(row.message, [&](auto message) { check_decode<decltype(message)>(row); }));
  }
}

TEST(ContractVectors, EveryRowPassesTheE2eCheck) {
  for (const auto& row : vectors()) {
    SCOPED_TRACE(describe(row));
    // DataID = CAN identifier (docs/can_interface.md 3), taken from the row, not from the generated code.
    const auto data_id = static_cast<std::uint16_t>(row.can_id);
    EXPECT_EQ(row.payload[0], mu::e2e::p1_crc(data_id, row.payload.data(), row.payload.size()));
    EXPECT_EQ(mu::e2e::p1_counter(row.payload.data()), row.counter);
    mu::e2e::P1Receiver receiver(data_id);
    EXPECT_EQ(receiver.check(row.payload.data(), row.payload.size()), mu::e2e::P1Status::kOkInitial);
    with_message(row.message, [&](auto message) {
      using M = decltype(message);
      EXPECT_TRUE(M::kHasE2e);
      EXPECT_EQ(M::kE2eDataId, data_id);
    });
  }
}

template <typename S, typename T>
void expect_saturation_avoids_sna() {
  const T extremes[] = {static_cast<T>(1e30),
                        static_cast<T>(-1e30),
                        std::numeric_limits<T>::infinity(),
                        -std::numeric_limits<T>::infinity(),
                        std::numeric_limits<T>::quiet_NaN(),
                        static_cast<T>(S::kMaximum) * static_cast<T>(2) + static_cast<T>(1),
                        static_cast<T>(S::kMinimum) * static_cast<T>(2) - static_cast<T>(1)};
  for (const T physical : extremes) {
    const auto raw = S::template encode<T>(physical);
    EXPECT_TRUE(S::is_in_range(raw)) << S::kName << " encode(" << physical << ")";
    if (S::kHasSna) {
      EXPECT_NE(raw, S::kSna) << S::kName << " encode(" << physical << ") gave the SNA code";
    }
  }
}

// The matrix page (docs/can_interface.md 1): "Encoding rounds to nearest and saturates to the valid raw
// range; the SNA code is never produced by saturation", and the DBC's [min|max] is exactly the valid range,
// so both ends are encodable.
TEST(ContractCodec, SaturationStaysInTheValidRangeAndNeverGivesSna) {
  mu::can::for_each_message([](auto message) {
    using M = decltype(message);
    auto raw = M::init();
    M::for_each_signal(raw, [](auto signal, auto& /*field*/) {
      using S = decltype(signal);
      expect_saturation_avoids_sna<S, double>();
      expect_saturation_avoids_sna<S, float>();
      if (S::kHasSna) {
        EXPECT_FALSE(S::is_in_range(S::kSna)) << S::kName;
      }
      EXPECT_NEAR(S::template decode<double>(S::template encode<double>(S::kMinimum)), S::kMinimum, 1e-9)
          << S::kName;
      EXPECT_NEAR(S::template decode<double>(S::template encode<double>(S::kMaximum)), S::kMaximum, 1e-9)
          << S::kName;
    });
  });
}

// GenSigStartValue: a frame that was never written carries SNA wherever the signal has one, else 0.
TEST(ContractCodec, InitialValuesAreSnaWhereThereIsOne) {
  mu::can::for_each_message([](auto message) {
    using M = decltype(message);
    auto raw = M::init();
    M::for_each_signal(raw, [](auto signal, auto& field) {
      using S = decltype(signal);
      if (S::kHasSna) {
        EXPECT_TRUE(S::is_sna(field)) << M::kName << "." << S::kName;
      } else {
        EXPECT_EQ(static_cast<long>(field), 0L) << M::kName << "." << S::kName;
      }
    });
  });
}

// Frame metadata of the generated code against the tables of the matrix page (docs/can_interface.md 2), typed
// in from the page.
TEST(ContractVectors, GeneratedFrameMetadataMatchesTheMatrix) {
  struct Expected {
    std::uint32_t id;
    std::uint32_t cycle_ms;
  };
  const std::map<std::string, Expected> matrix = {
      {"ESC_WheelSpeeds_F", {0x0B0, 10}},   {"ESC_WheelSpeeds_R", {0x0B1, 10}},
      {"ESC_VehicleDynamics", {0x0C0, 10}}, {"SAS_SteeringWheel", {0x0D0, 10}},
      {"PT_WheelTorques", {0x0E0, 10}},     {"INS_Velocity", {0x0F0, 10}},
      {"MUE_RoadFriction", {0x300, 10}},    {"MUE_WheelMuLong", {0x301, 20}},
      {"MUE_WheelMuLat", {0x302, 20}},      {"MUE_OptimalUtilization", {0x303, 20}},
      {"MUE_Diagnostics", {0x310, 100}},
  };
  std::size_t seen = 0;
  mu::can::for_each_message([&](auto message) {
    using M = decltype(message);
    const auto it = matrix.find(M::kName);
    ASSERT_NE(it, matrix.end()) << M::kName;
    ++seen;
    EXPECT_EQ(M::kFrameId, it->second.id) << M::kName;
    EXPECT_EQ(M::kCycleTimeMs, it->second.cycle_ms) << M::kName;
    EXPECT_FALSE(M::kIsExtended) << M::kName;
    EXPECT_EQ(M::kLength, 8u) << M::kName;
  });
  EXPECT_EQ(seen, matrix.size());
}

}  // namespace
