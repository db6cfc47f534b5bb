#pragma once
// Where the ECU gets its calibration from. The target has no file system: its calibration is the one
// compiled into the image. The host reads a JSON file (hal/calibration_json.hpp: JsonCalibrationFile).
// The estimator never sees the store; the firmware loads once at start-up and validates the result.

#include "estimator/calibration.hpp"

namespace mu::hal {

class CalibrationStore {
 public:
  // Fills `out`; false when the stored calibration cannot be used (then `out` is unchanged).
  [[nodiscard]] virtual bool load(est::Calibration<float>& out) = 0;

 protected:
  ~CalibrationStore() = default;
};

// The defaults of estimator/calibration.hpp, as compiled in.
class CompiledInCalibration final : public CalibrationStore {
 public:
  bool load(est::Calibration<float>& out) override {
    out = est::Calibration<float>{};
    return true;
  }
};

}  // namespace mu::hal
