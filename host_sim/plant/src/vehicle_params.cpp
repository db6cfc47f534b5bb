#include "plant/vehicle_params.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace mu::sim {

namespace {

void require(bool condition, const char* name, double value, const char* rule) {
  if (!condition) {
    throw std::invalid_argument(std::string("PlantVehicleParams.") + name + " = " + std::to_string(value) +
                                ": must be " + rule);
  }
}

void require_positive(const char* name, double value) { require(value > 0.0, name, value, "> 0"); }
void require_non_negative(const char* name, double value) { require(value >= 0.0, name, value, ">= 0"); }
void require_share(const char* name, double value) {
  require(value >= 0.0 && value <= 1.0, name, value, "in [0, 1]");
}

}  // namespace

double PlantVehicleParams::equivalent_mass() const {
  const double r2 = rolling_radius * rolling_radius;
  return mass + 2.0 * (wheel_inertia_front + wheel_inertia_rear) / r2;
}

void PlantVehicleParams::validate() const {
  require_positive("mass", mass);
  require_positive("yaw_inertia", yaw_inertia);
  require_positive("cg_to_front_axle", cg_to_front_axle);
  require_positive("cg_to_rear_axle", cg_to_rear_axle);
  require_positive("track_front", track_front);
  require_positive("track_rear", track_rear);
  require_non_negative("cg_height", cg_height);
  require_positive("roll_inertia", roll_inertia);
  require_positive("pitch_inertia", pitch_inertia);
  // Roll and pitch about ground-level axes are statically stable only if the springs beat gravity.
  const double tipping_stiffness = mass * kGravity * cg_height;
  require(roll_stiffness > tipping_stiffness, "roll_stiffness", roll_stiffness, "> mass * g * cg_height");
  require(pitch_stiffness > tipping_stiffness, "pitch_stiffness", pitch_stiffness, "> mass * g * cg_height");
  require_non_negative("roll_damping", roll_damping);
  require_non_negative("pitch_damping", pitch_damping);
  require_share("roll_stiffness_front_share", roll_stiffness_front_share);
  require_positive("rolling_radius", rolling_radius);
  require_positive("wheel_inertia_front", wheel_inertia_front);
  require_positive("wheel_inertia_rear", wheel_inertia_rear);
  require_positive("relaxation_length_x", relaxation_length_x);
  require_positive("relaxation_length_y", relaxation_length_y);
  require_non_negative("rolling_resistance", rolling_resistance);
  require_non_negative("low_speed_damping", low_speed_damping);
  require_positive("low_speed_fade", low_speed_fade);
  require_non_negative("air_density", air_density);
  require_non_negative("drag_area", drag_area);
  require_positive("steering_ratio", steering_ratio);
  require(max_road_wheel_angle > 0.0 && max_road_wheel_angle < 1.5, "max_road_wheel_angle",
          max_road_wheel_angle, "in (0, 1.5) rad");
  require_share("awd_front_share", awd_front_share);
  require_non_negative("max_drive_torque", max_drive_torque);
  require_positive("max_drive_power", max_drive_power);
  require_share("brake_front_share", brake_front_share);
  require_non_negative("max_brake_torque", max_brake_torque);
  require(abs.target_slip > 0.0 && abs.target_slip < 1.0, "abs.target_slip", abs.target_slip, "in (0, 1)");
  require_non_negative("abs.min_speed", abs.min_speed);
  require_positive("abs.response_time", abs.response_time);
  require(traction_control.target_slip > 0.0 && traction_control.target_slip < 1.0,
          "traction_control.target_slip", traction_control.target_slip, "in (0, 1)");
  require_non_negative("traction_control.min_speed", traction_control.min_speed);
  require_positive("traction_control.response_time", traction_control.response_time);
  require_positive("tyre.fnomin", tyre.fnomin);
}

double wheel_x(const PlantVehicleParams& params, std::size_t wheel) {
  return is_front(wheel) ? params.cg_to_front_axle : -params.cg_to_rear_axle;
}

double wheel_y(const PlantVehicleParams& params, std::size_t wheel) {
  const double half_track = 0.5 * (is_front(wheel) ? params.track_front : params.track_rear);
  return is_left(wheel) ? half_track : -half_track;
}

double wheel_inertia(const PlantVehicleParams& params, std::size_t wheel) {
  return is_front(wheel) ? params.wheel_inertia_front : params.wheel_inertia_rear;
}

}  // namespace mu::sim
