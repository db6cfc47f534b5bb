// firmware/calibration/c_class_default.json is exactly what the compiled-in defaults dump to, so the file
// cannot drift from Calibration<Scalar>{}; and it says, with units, what docs/method.md section 5 says.

#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "calibration_compare.hpp"
#include "hal/calibration_json.hpp"

namespace {

using mu::est::Calibration;
using mu::hal::CalibrationLoadError;

std::string read_default_file() {
  std::ifstream file(MU_DEFAULT_CALIBRATION_FILE, std::ios::binary);
  EXPECT_TRUE(file.good()) << "cannot open " << MU_DEFAULT_CALIBRATION_FILE;
  std::ostringstream text;
  text << file.rdbuf();
  return text.str();
}

TEST(calibration, DefaultFileEqualsCompiledInDefaults) {
  EXPECT_EQ(read_default_file(), mu::hal::dump_calibration(Calibration<double>{}))
      << MU_DEFAULT_CALIBRATION_FILE << " is not dump_calibration(Calibration<double>{}).\n"
      << "If the compiled-in defaults were changed on purpose, regenerate the file and commit it:\n"
      << "  cmake --build <build dir> --target calibration_write_default && \\\n"
      << "  " << MU_WRITE_DEFAULT_CALIBRATION << " " << MU_DEFAULT_CALIBRATION_FILE << "\n"
      << "Otherwise the file was edited by hand: change the defaults in the headers instead.";
}

template <typename Scalar>
void expect_default_file_loads_to_defaults() {
  Calibration<Scalar> loaded = mu::test::every_field_changed<Scalar>();
  CalibrationLoadError error;
  ASSERT_TRUE(mu::hal::load_calibration(MU_DEFAULT_CALIBRATION_FILE, loaded, error)) << error.message;
  const mu::test::FieldComparison comparison = mu::test::compare_calibrations(loaded, Calibration<Scalar>{});
  EXPECT_TRUE(comparison.differing.empty()) << mu::test::joined(comparison.differing);
}

TEST(calibration, DefaultFileLoadsToDefaultsDouble) { expect_default_file_loads_to_defaults<double>(); }

TEST(calibration, DefaultFileLoadsToDefaultsFloat) { expect_default_file_loads_to_defaults<float>(); }

// Read with plain nlohmann, not the loader: the layout and a sample of values from docs/method.md section 5.
TEST(calibration, DefaultFileNamesEveryValueWithItsUnit) {
  const nlohmann::ordered_json file = nlohmann::ordered_json::parse(read_default_file());
  std::string sections;
  for (const auto& member : file.items()) {
    sections += member.key() + " ";
  }
  EXPECT_EQ(sections, "format vehicle motion tyre roads fusion filter excitation status limits timing ");
  EXPECT_EQ(file["format"], "mu_ecu-calibration-1");

  const auto physical = [](double value, const char* unit) {
    return nlohmann::ordered_json::object({{"value", value}, {"unit", unit}});
  };
  EXPECT_EQ(file["vehicle"]["mass"], physical(1412.0, "kg"));
  EXPECT_EQ(file["vehicle"]["yaw_inertia"], physical(1536.7, "kg m^2"));
  EXPECT_EQ(file["vehicle"]["cg_to_front_axle"], physical(1.015, "m"));
  EXPECT_EQ(file["vehicle"]["rolling_resistance"], 0.012);
  EXPECT_EQ(file["vehicle"]["steering_ratio"], 16.0);
  EXPECT_EQ(file["vehicle"]["use_roll_stiffness_split"], false);
  EXPECT_EQ(file["motion"]["accel_offset_drift"], physical(0.003, "m/s^2/sqrt(s)"));
  EXPECT_EQ(file["tyre"]["set"], "pacejka2006");
  EXPECT_EQ(file["tyre"]["normaliser"], "mf_own_peak");
  // The six typical roads of the paper, without dry cobblestone (docs/method.md 1.3).
  EXPECT_EQ(file["roads"]["typical"], nlohmann::ordered_json::parse(
                                          R"(["dry_asphalt", "dry_concrete", "wet_asphalt", "wet_cobblestone",
                                              "snow", "ice"])"));
  EXPECT_EQ(file["fusion"]["mode"], "information_weighted");
  EXPECT_EQ(file["fusion"]["wheel_combination"], "load_weighted");
  EXPECT_EQ(file["filter"]["yaw_accel_cutoff"], physical(10.0, "Hz"));
  EXPECT_EQ(file["filter"]["reset_min_interval_steps"], 100);
  EXPECT_EQ(file["limits"]["max_abs_steer"], physical(12.6, "rad"));
  EXPECT_EQ(file["timing"]["nominal_dt"], physical(0.01, "s"));

  // Every value is a {"value", "unit"} pair or a plain number, switch, name or list of names.
  for (const auto& section : file.items()) {
    if (!section.value().is_object()) {
      continue;
    }
    for (const auto& field : section.value().items()) {
      SCOPED_TRACE(section.key() + "." + field.key());
      const auto& value = field.value();
      if (value.is_object()) {
        EXPECT_EQ(value.size(), 2u);
        EXPECT_TRUE(value.at("value").is_number());
        EXPECT_FALSE(value.at("unit").get<std::string>().empty());
      } else {
        EXPECT_TRUE(value.is_number() || value.is_boolean() || value.is_string() || value.is_array());
      }
    }
  }
}

}  // namespace
