#pragma once
// The cars the plant can simulate, so that the estimator, calibrated per car but tuned and given its tyre
// model on the C-class, can be evaluated on cars it was not built for:
//   c_class     the default PlantVehicleParams (vehicle_params.hpp): front-wheel drive, 205/60R15, the
//               same tyre set the estimator uses;
//   rwd_saloon  a light rear-wheel-drive saloon on 185/80R14 (tyre_sets.hpp);
//   suv         a heavy all-wheel-drive SUV with a high CG on 265/70R18 (tyre_sets.hpp).
// Each car's parameters and their reasoning are in cars.cpp; its ECU calibration is
// firmware/calibration/<name>.json (the C-class: c_class_default.json).

#include <string>

#include "plant/vehicle_params.hpp"

namespace mu::sim {

enum class Car { kCClass, kRwdSaloon, kSuv };

bool car_from_name(const std::string& name, Car& out);
const char* car_name(Car car);  // "c_class", "rwd_saloon", "suv"
PlantVehicleParams car_params(Car car);

}  // namespace mu::sim
