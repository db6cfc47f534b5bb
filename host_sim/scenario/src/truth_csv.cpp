#include "scenario/truth_csv.hpp"

#include <array>
#include <cstdio>

namespace mu::sim {

namespace {

constexpr std::array<const char*, 4> kWheelNames = {"FL", "FR", "RL", "RR"};

struct WheelColumn {
  const char* name;
  const char* unit;
  double WheelTruth::*member;
};

constexpr std::array<WheelColumn, 7> kWheelColumns = {{
    {"mu_peak", "-", &WheelTruth::mu_peak},
    {"kappa", "-", &WheelTruth::kappa},
    {"alpha", "rad", &WheelTruth::alpha},
    {"Fz", "N", &WheelTruth::fz},
    {"Fx", "N", &WheelTruth::fx},
    {"Fy", "N", &WheelTruth::fy},
    {"wheel_speed", "m/s", &WheelTruth::circumferential_speed},
}};

struct BodyColumn {
  const char* name;
  const char* unit;
  double PlantTruth::*member;
};

constexpr std::array<BodyColumn, 8> kBodyColumns = {{
    {"vx", "m/s", &PlantTruth::vx},
    {"vy", "m/s", &PlantTruth::vy},
    {"yaw_rate", "rad/s", &PlantTruth::yaw_rate},
    {"ax", "m/s^2", &PlantTruth::ax},
    {"ay", "m/s^2", &PlantTruth::ay},
    {"steering_wheel_angle", "rad", &PlantTruth::steering_wheel_angle},
    {"x", "m", &PlantTruth::x},
    {"y", "m", &PlantTruth::y},
}};

// %.9g keeps every value to about 1e-9 relative, more than any sensor resolves, in a fixed textual form.
// Adding +0.0 turns -0 into 0, so that a sign-less zero does not print as "-0".
void append_value(std::string& row, double value) {
  char text[32];
  const int length = std::snprintf(text, sizeof(text), ",%.9g", value + 0.0);
  row.append(text, static_cast<std::size_t>(length));
}

}  // namespace

std::string TruthCsvWriter::header() {
  std::string text = "time [s]";
  for (const WheelColumn& column : kWheelColumns) {
    for (const char* wheel : kWheelNames) {
      text += std::string(",") + column.name + "_" + wheel + " [" + column.unit + "]";
    }
  }
  for (const BodyColumn& column : kBodyColumns) {
    text += std::string(",") + column.name + " [" + column.unit + "]";
  }
  return text + "\n";
}

bool TruthCsvWriter::write_header() {
  const std::string text = header();
  return sink_.write(text.data(), text.size());
}

bool TruthCsvWriter::write(const PlantTruth& truth) {
  char time[32];
  const int time_length = std::snprintf(time, sizeof(time), "%.3f", truth.time_s);
  std::string row(time, static_cast<std::size_t>(time_length));
  for (const WheelColumn& column : kWheelColumns) {
    for (const WheelTruth& wheel : truth.wheel) {
      append_value(row, wheel.*column.member);
    }
  }
  for (const BodyColumn& column : kBodyColumns) {
    append_value(row, truth.*column.member);
  }
  row += "\n";
  return sink_.write(row.data(), row.size());
}

}  // namespace mu::sim
