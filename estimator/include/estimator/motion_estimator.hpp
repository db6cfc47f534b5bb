#pragma once
// Motion pre-estimation: longitudinal velocity v_x (reference speed) and lateral velocity v_y of the
// CG, the kinematic inputs the slip computation and the UKF need (docs/method.md 6.1 and 7.1).
//
// v_x. Every wheel is first converted to the v_x at which it would roll freely (so inner and outer
// wheels in a turn agree). Slip always shifts a wheel reading in the direction of its tyre force
// (omega R - v_cx = kappa |v_cx|, kappa with the sign of Fx), and a_x has the sign of the net force;
// so when a_x points rearward (braking forward, or speeding up in reverse) the wheels read low in body
// x, and when it points forward they read high. That holds in both travel directions, so everything
// below works on signed body-x speeds without a notion of "forward". A slip-robust pick chooses the
// reference: with a rearward force the second-highest wheel, with a forward force the second-lowest,
// otherwise the mean of the middle two. A two-state Kalman filter over [v_x, b] integrates
// dv_x/dt = a_x - b + v_y r and corrects toward that reference; it learns the a_x offset b (sensor bias,
// gentle road grade) while cruising with wheels and estimate in agreement, as fast as the data allow
// (its gain follows the offset's uncertainty, not a fixed time constant), and it knows how uncertain
// v_x is. The correction is asymmetric: under a rearward force the filter
// follows the reference upward but downward only at slip_bridge_rate, and the mirror image under a
// forward force. During a stop with every wheel slipping, v_x is then carried by a_x alone, and its
// variance grows by what the offset's uncertainty and the a_x noise integrate to; the friction filter
// takes that growth as the drift of its v_x error. Every correction is rate-limited, so a single
// wrong wheel sample cannot make v_x jump.
//
// v_y. From INS_Velocity when the caller has it; otherwise dv_y/dt = a_y - v_x r is integrated with a
// leak toward the single-track steady state (vehicle_model.hpp), which removes the drift of pure
// integration and keeps the fast transient content.
//
// Each output has its own validity and status. A non-finite value in any input flagged valid (or in
// dt) rejects the whole cycle: state and outputs are held, validity is false, the next clean cycle
// continues from the held state.

#include <array>
#include <cstddef>
#include <cstdint>

#include "estimator/scalar_math.hpp"
#include "estimator/types.hpp"
#include "estimator/vehicle_model.hpp"
#include "estimator/wheel_kinematics.hpp"

namespace mu::est {

template <typename Scalar>
struct MotionEstimatorParams {
  // Clamp of the caller's dt [s] (docs/background.md 8.4: a stall or a time jump must not become one huge
  // integration step).
  Scalar dt_min = math::lit<Scalar>(0.001L);
  Scalar dt_max = math::lit<Scalar>(0.1L);
  // The Kalman filter over [v_x, b]. White noise of a_x as the filter integrates it [m/s^2 per sqrt(Hz)]
  // (sensor noise and the unmodelled terms of dv_x/dt, e.g. pitch), drift of the offset [m/s^2 per
  // sqrt(s)] (grade changes), error of the wheel reference per sample [m/s] (speed quantisation, wheel
  // hop, the changing slip of a driven reference wheel), and the offset's spread before any learning.
  Scalar accel_noise_density = math::lit<Scalar>(0.02L);
  Scalar accel_offset_drift = math::lit<Scalar>(0.003L);
  Scalar reference_noise = math::lit<Scalar>(0.05L);
  Scalar initial_accel_offset_sd = math::lit<Scalar>(0.1L);
  Scalar accel_offset_limit = math::lit<Scalar>(1.0L);  // |b| [m/s^2], ~ a 10 % grade
  // Largest correction rate [m/s^2] toward a trusted reference.
  Scalar max_correction_rate = math::lit<Scalar>(3.0L);
  // Largest correction rate [m/s^2] in the direction that wheel slip would pull (down under a
  // rearward force, up under a forward one). Any pull there is a bias: with every wheel braking at a
  // steady slip s, the wheels sit s v_x below the car, and the friction filter needs kappa to about
  // 0.1 % at weak excitation (2 % slip), i.e. v_x to about 0.03 m/s at 100 km/h. So v_x is carried by
  // a_x (offset removed) alone while the wheels slip, and the wheels correct it only from the
  // physically impossible side. A positive value bounds the drift of an offset that was not learned,
  // at the cost of that bias (0.1 m/s^2 costs 0.38 m/s over a 0.8 g stop from 30 m/s).
  Scalar slip_bridge_rate = math::lit<Scalar>(0.0L);
  // |a_x - b| above which the net longitudinal tyre force counts as rearward or forward [m/s^2].
  Scalar accel_mode_threshold = math::lit<Scalar>(0.3L);
  // A reference further than max(abs, rel |v_x|) from v_x in the slip direction is reported as slip;
  // only references within it teach the a_x offset.
  Scalar slip_band_abs = math::lit<Scalar>(0.3L);   // [m/s]
  Scalar slip_band_rel = math::lit<Scalar>(0.03L);  // [-]
  // With a_x unusable the reference is followed directly, limited to a physically possible rate.
  Scalar max_wheel_only_rate = math::lit<Scalar>(15.0L);  // [m/s^2]
  // A front wheel is converted to v_x only while |delta| is below this [rad] (~40 deg, beyond any
  // road-wheel lock): the conversion divides by cos(delta), and a wrong steer angle must not turn two
  // good wheels into two wild references.
  Scalar max_front_steer_angle = math::lit<Scalar>(0.7L);
  // How long pure a_x integration may carry v_x without any usable wheel [s].
  Scalar dead_reckoning_max_time = math::lit<Scalar>(0.5L);
  // Time constant of the leak of v_y toward the single-track steady state [s]. A lateral accelerometer
  // offset e biases v_y by e times this.
  Scalar lateral_leak_time = math::lit<Scalar>(1.0L);
  // Accuracy of INS_Vy (1 sigma) [m/s], from the INS's data sheet: the friction filter's lateral
  // velocity error is held within it while v_y comes from the INS.
  Scalar ins_lat_velocity_sd = math::lit<Scalar>(0.02L);
};

template <typename Scalar>
struct MotionInputs {
  PerWheel<Measured<Scalar>> wheel_speed{};  // circumferential, signed by direction [m/s]
  Measured<Scalar> long_accel{};             // a_x, specific force at the CG [m/s^2]
  Measured<Scalar> lat_accel{};              // a_y, specific force at the CG [m/s^2]
  Measured<Scalar> yaw_rate{};               // r [rad/s]
  Measured<Scalar> steer_angle{};            // road-wheel angle delta of the front wheels [rad]
  Measured<Scalar> ins_lat_velocity{};       // INS_Vy, optional [m/s]
  Scalar dt = Scalar(0);                     // time since the previous call [s]
};

enum class VxStatus : std::uint8_t {
  kNotInitialised = 0,  // no wheels that agree on one speed seen yet
  kTracking = 1,        // wheels and a_x agree
  kSlipBridging = 2,    // the wheels slip beyond the band: a_x carries v_x, the wheels only bound it
  kWheelsOnly = 3,      // a_x unusable: v_x follows the wheel reference (slip-sensitive)
  kDeadReckoning = 4,   // no usable wheel: a_x integration, for at most dead_reckoning_max_time
  kNoSource = 5,        // no wheel and no a_x, or dead reckoning too long (invalid)
  kRejectedInput = 6,   // a non-finite input this cycle: previous value held (invalid)
};

enum class VyStatus : std::uint8_t {
  kNotInitialised = 0,  // no v_x yet
  kIns = 1,             // taken from INS_Velocity
  kModel = 2,           // kinematic integration with single-track leak
  kMissingInput = 3,    // a_y or yaw rate unusable, or v_x invalid: held (invalid)
  kRejectedInput = 4,   // a non-finite input this cycle: previous value held (invalid)
};

template <typename Scalar>
struct MotionEstimate {
  Scalar long_velocity = Scalar(0);  // v_x [m/s]
  // How much the variance of v_x grew this step without a wheel correction [m^2/s^2] (slip bridging,
  // dead reckoning; 0 while the wheels correct v_x).
  Scalar long_velocity_variance_growth = Scalar(0);
  bool long_velocity_valid = false;
  VxStatus long_velocity_status = VxStatus::kNotInitialised;
  Scalar lat_velocity = Scalar(0);  // v_y [m/s]
  bool lat_velocity_valid = false;
  VyStatus lat_velocity_status = VyStatus::kNotInitialised;
};

template <typename Scalar>
bool finite_if_valid(const Measured<Scalar>& input) {
  return !input.valid || math::is_finite(input.value);
}

template <typename Scalar>
bool motion_inputs_finite(const MotionInputs<Scalar>& inputs) {
  bool finite = math::is_finite(inputs.dt) && finite_if_valid(inputs.long_accel) &&
                finite_if_valid(inputs.lat_accel) && finite_if_valid(inputs.yaw_rate) &&
                finite_if_valid(inputs.steer_angle) && finite_if_valid(inputs.ins_lat_velocity);
  for (const Measured<Scalar>& speed : inputs.wheel_speed) {
    finite = finite && finite_if_valid(speed);
  }
  return finite;
}

// Up to four values, kept sorted ascending.
template <typename Scalar>
struct SortedSpeeds {
  std::array<Scalar, kNumWheels> value{};
  std::size_t count = 0;

  void insert(Scalar speed) {
    std::size_t slot = count;
    while (slot > 0 && speed < value[slot - 1]) {
      value[slot] = value[slot - 1];
      --slot;
    }
    value[slot] = speed;
    ++count;
  }
  // Precondition for the accessors: count > 0.
  Scalar lowest() const { return value[0]; }
  Scalar highest() const { return value[count - 1]; }
  Scalar middle() const {
    const std::size_t upper = count / 2;
    const std::size_t lower = (count - 1) / 2;
    return math::lit<Scalar>(0.5L) * (value[lower] + value[upper]);
  }
};

// Direction of the net longitudinal tyre force, from a_x - b.
enum class LongForce : std::uint8_t { kSmall, kRearward, kForward };

// Slip-robust reference. Under a rearward force the wheels read low, under a forward force high. With
// all four wheels the second-highest (second-lowest) also rejects one wheel reading wrong the other
// way; with fewer, one of the remaining wheels may be a driven one, so only the extreme is safe.
template <typename Scalar>
Scalar select_reference(const SortedSpeeds<Scalar>& speeds, LongForce force) {
  const bool all_wheels = speeds.count == kNumWheels;
  switch (force) {
    case LongForce::kRearward:
      return all_wheels ? speeds.value[kNumWheels - 2] : speeds.highest();
    case LongForce::kForward:
      return all_wheels ? speeds.value[1] : speeds.lowest();
    case LongForce::kSmall:
      break;
  }
  return speeds.middle();
}

template <typename Scalar>
class MotionEstimator {
 public:
  // rear_cornering_stiffness: of the rear axle [N/rad], > 0, for the v_y steady state.
  MotionEstimator(const VehicleParams<Scalar>& vehicle, const MotionEstimatorParams<Scalar>& tuning,
                  Scalar rear_cornering_stiffness)
      : vehicle_(vehicle), tuning_(tuning), rear_cornering_stiffness_(rear_cornering_stiffness) {
    covariance_.bb = tuning.initial_accel_offset_sd * tuning.initial_accel_offset_sd;
  }

  const MotionEstimate<Scalar>& update(const MotionInputs<Scalar>& inputs) {
    if (!motion_inputs_finite(inputs)) {
      hold_rejected();
      return estimate_;
    }
    const Scalar dt = math::clamp(inputs.dt, tuning_.dt_min, tuning_.dt_max);
    update_long_velocity(inputs, dt);
    update_lat_velocity(inputs, dt);
    return estimate_;
  }

  // Forget the motion (after a long gap in the inputs), keeping the configuration and what was learnt of
  // the a_x offset: a gap in the inputs says nothing about the accelerometer, and relearning it takes
  // seconds of cruising that a manoeuvre right after the gap does not have (a 1 s outage before a stop
  // left a -0.03 m/s^2 offset unlearnt, and the stop's v_x 0.6 m/s off).
  void reset() {
    const Scalar offset = accel_offset_;
    const Scalar offset_variance = covariance_.bb;
    *this = MotionEstimator(vehicle_, tuning_, rear_cornering_stiffness_);
    accel_offset_ = offset;
    covariance_.bb = offset_variance;
  }

  const MotionEstimate<Scalar>& estimate() const { return estimate_; }
  Scalar accel_offset() const { return accel_offset_; }

 private:
  void hold_rejected() {
    estimate_.long_velocity_valid = false;
    estimate_.long_velocity_status = VxStatus::kRejectedInput;
    estimate_.lat_velocity_valid = false;
    estimate_.lat_velocity_status = VyStatus::kRejectedInput;
  }

  // Wheels turned into free-rolling v_x. A front wheel needs a plausible steer angle; without one, it
  // is left out.
  SortedSpeeds<Scalar> free_rolling_speeds(const MotionInputs<Scalar>& inputs) const {
    const Scalar yaw_rate = inputs.yaw_rate.valid ? inputs.yaw_rate.value : Scalar(0);
    const bool steer_usable =
        inputs.steer_angle.valid && math::abs(inputs.steer_angle.value) <= tuning_.max_front_steer_angle;
    SortedSpeeds<Scalar> speeds;
    for (std::size_t wheel = 0; wheel < kNumWheels; ++wheel) {
      if (!inputs.wheel_speed[wheel].valid || (is_front(wheel) && !steer_usable)) {
        continue;
      }
      const Scalar steer = is_front(wheel) ? inputs.steer_angle.value : Scalar(0);
      speeds.insert(free_rolling_long_velocity(vehicle_, wheel, inputs.wheel_speed[wheel].value,
                                               lat_velocity_for_long(), yaw_rate, steer));
    }
    return speeds;
  }

  // v_y feeds v_x only through small terms (v_y r, the front wheels' v_y sin(delta)); a v_y that is not
  // valid is replaced by 0 rather than by a stale value.
  Scalar lat_velocity_for_long() const { return estimate_.lat_velocity_valid ? lat_velocity_ : Scalar(0); }

  Scalar long_accel_model(const MotionInputs<Scalar>& inputs) const {
    const Scalar yaw_rate = inputs.yaw_rate.valid ? inputs.yaw_rate.value : Scalar(0);
    return inputs.long_accel.value - accel_offset_ + lat_velocity_for_long() * yaw_rate;
  }

  void update_long_velocity(const MotionInputs<Scalar>& inputs, Scalar dt) {
    const SortedSpeeds<Scalar> speeds = free_rolling_speeds(inputs);
    if (speeds.count > 0) {
      time_without_wheels_ = Scalar(0);
      if ((!initialised_ || lost_) && agree(speeds)) {
        long_velocity_ = speeds.middle();
        start_covariance();
        initialised_ = true;
        lost_ = false;
      }
    }
    if (!initialised_) {
      set_long_status(VxStatus::kNotInitialised, false);
    } else if (lost_ && speeds.count > 0) {
      set_long_status(VxStatus::kNoSource, false);  // wheels that disagree: held until they tell one speed
    } else if (speeds.count == 0) {
      dead_reckon(inputs, dt);
    } else if (!inputs.long_accel.valid) {
      follow_wheels(speeds, dt);
    } else {
      fuse(inputs, speeds, dt);
    }
    estimate_.long_velocity = long_velocity_;
  }

  // v_x starts only from wheels that tell one speed: at least two, within the band a plausible wheel
  // keeps from v_x. Two wheels at 300 km/h and two at 0 tell none, and an anchor between them would be
  // a speed no wheel reads.
  static bool agree(const SortedSpeeds<Scalar>& speeds) {
    return speeds.count >= 2u && speeds.highest() - speeds.lowest() <= wheel_agreement_band(speeds.middle());
  }

  // v_x starts from one reference sample; the offset keeps what it knows (its prior before any learning,
  // set at construction): a lost v_x says nothing about the accelerometer.
  void start_covariance() {
    const Scalar reference = tuning_.reference_noise;
    covariance_.vv = reference * reference;
    covariance_.vb = Scalar(0);
  }

  // Prediction of [v_x, b] over dt: v_x += (a_x - b) dt, so F = [1 -dt; 0 1]. Returns the growth of
  // the v_x variance.
  Scalar predict_covariance(Scalar dt) {
    const Scalar before = covariance_.vv;
    const Scalar q_v = tuning_.accel_noise_density * tuning_.accel_noise_density * dt;
    const Scalar q_b = tuning_.accel_offset_drift * tuning_.accel_offset_drift * dt;
    covariance_.vv += dt * (dt * covariance_.bb - Scalar(2) * covariance_.vb) + q_v;
    covariance_.vb -= dt * covariance_.bb;
    covariance_.bb += q_b;
    return covariance_.vv - before;
  }

  void set_long_status(VxStatus status, bool valid) {
    estimate_.long_velocity_status = status;
    estimate_.long_velocity_valid = valid;
  }

  // Once dead reckoning has run too long (or cannot run at all), v_x is held, flagged lost, and the
  // next wheel reference is taken as it is instead of being approached at a limited rate.
  void dead_reckon(const MotionInputs<Scalar>& inputs, Scalar dt) {
    time_without_wheels_ += dt;
    lost_ = lost_ || !inputs.long_accel.valid || time_without_wheels_ > tuning_.dead_reckoning_max_time;
    if (lost_) {
      set_long_status(VxStatus::kNoSource, false);
      return;
    }
    long_velocity_ += long_accel_model(inputs) * dt;
    estimate_.long_velocity_variance_growth = predict_covariance(dt);
    set_long_status(VxStatus::kDeadReckoning, true);
  }

  void follow_wheels(const SortedSpeeds<Scalar>& speeds, Scalar dt) {
    const Scalar step_limit = tuning_.max_wheel_only_rate * dt;
    long_velocity_ += math::clamp(speeds.middle() - long_velocity_, -step_limit, step_limit);
    start_covariance();
    estimate_.long_velocity_variance_growth = Scalar(0);
    set_long_status(VxStatus::kWheelsOnly, true);
  }

  LongForce long_force(Scalar accel) const {
    if (accel < -tuning_.accel_mode_threshold) {
      return LongForce::kRearward;
    }
    if (accel > tuning_.accel_mode_threshold) {
      return LongForce::kForward;
    }
    return LongForce::kSmall;
  }

  void fuse(const MotionInputs<Scalar>& inputs, const SortedSpeeds<Scalar>& speeds, Scalar dt) {
    const Scalar accel = long_accel_model(inputs);
    const LongForce force = long_force(accel);
    const Scalar predicted = long_velocity_ + accel * dt;
    const Scalar growth = predict_covariance(dt);
    const Scalar innovation = select_reference(speeds, force) - predicted;
    const bool slip_direction = (force == LongForce::kRearward && innovation < Scalar(0)) ||
                                (force == LongForce::kForward && innovation > Scalar(0));
    // Only a small steady disagreement is evidence of an a_x offset; a large one is a transient (a
    // reacquired speed, a slipping wheel) and would teach an offset that then misclassifies the force.
    const Scalar band = math::max(tuning_.slip_band_abs, tuning_.slip_band_rel * math::abs(predicted));
    const bool within_band = math::abs(innovation) <= band;
    const bool learn_offset = force == LongForce::kSmall && within_band && settled(innovation, dt);
    long_velocity_ = predicted;
    if (slip_direction) {
      // The wheels read what slip makes them read: no information on v_x beyond the bridge's pull.
      long_velocity_ +=
          math::clamp(innovation, -tuning_.slip_bridge_rate * dt, tuning_.slip_bridge_rate * dt);
      estimate_.long_velocity_variance_growth = growth;
    } else {
      correct(innovation, dt, learn_offset);
      estimate_.long_velocity_variance_growth = Scalar(0);
    }
    const bool slipping = slip_direction && !within_band;
    set_long_status(slipping ? VxStatus::kSlipBridging : VxStatus::kTracking, true);
  }

  // Whether the wheels and the prediction have agreed within kOffsetGate standard deviations of the
  // innovation for kOffsetSettleTime: the tail of a transient (v_x still closing on a reacquired speed
  // at the rate limit) is a lag, not an a_x offset.
  bool settled(Scalar innovation, Scalar dt) {
    const Scalar spread = covariance_.vv + tuning_.reference_noise * tuning_.reference_noise;
    const bool agrees = innovation * innovation <= kOffsetGate<Scalar> * kOffsetGate<Scalar> * spread;
    time_agreeing_ = agrees ? time_agreeing_ + dt : Scalar(0);
    return time_agreeing_ >= kOffsetSettleTime<Scalar>;
  }
  template <typename S>
  static constexpr S kOffsetGate = static_cast<S>(3.0L);
  template <typename S>
  static constexpr S kOffsetSettleTime = static_cast<S>(0.5L);  // [s]

  // The Kalman correction toward the reference (innovation = reference - prediction). Without offset
  // learning, b and its covariance stay as they are and only v_x is corrected (a Schmidt update of b).
  // The v_x step is rate-limited; a clipped step is a smaller gain, so the variance update stays
  // conservative.
  void correct(Scalar innovation, Scalar dt, bool learn_offset) {
    const Scalar noise = tuning_.reference_noise * tuning_.reference_noise;
    const Scalar s = covariance_.vv + noise;
    const Scalar gain_v = covariance_.vv / s;
    const Scalar step_limit = tuning_.max_correction_rate * dt;
    long_velocity_ += math::clamp(gain_v * innovation, -step_limit, step_limit);
    if (learn_offset) {
      const Scalar gain_b = covariance_.vb / s;
      accel_offset_ = math::clamp(accel_offset_ + gain_b * innovation, -tuning_.accel_offset_limit,
                                  tuning_.accel_offset_limit);
      covariance_.bb -= gain_b * covariance_.vb;  // before vb is updated: P_bb -= K_b P_vb
    }
    covariance_.vb -= gain_v * covariance_.vb;
    covariance_.vv -= gain_v * covariance_.vv;
  }

  void update_lat_velocity(const MotionInputs<Scalar>& inputs, Scalar dt) {
    if (inputs.ins_lat_velocity.valid) {
      lat_velocity_ = inputs.ins_lat_velocity.value;
      set_lat_status(VyStatus::kIns, true);
      return;
    }
    if (!initialised_) {
      set_lat_status(VyStatus::kNotInitialised, false);
      return;
    }
    if (!inputs.lat_accel.valid || !inputs.yaw_rate.valid || !estimate_.long_velocity_valid) {
      set_lat_status(VyStatus::kMissingInput, false);
      return;
    }
    const Scalar yaw_rate = inputs.yaw_rate.value;
    const Scalar lat_accel = inputs.lat_accel.value;
    const Scalar steady_state = steady_state_lateral_velocity(vehicle_, long_velocity_, yaw_rate, lat_accel,
                                                              rear_cornering_stiffness_);
    const Scalar leak = math::min(dt / tuning_.lateral_leak_time, Scalar(1));
    lat_velocity_ += (lat_accel - long_velocity_ * yaw_rate) * dt;
    lat_velocity_ += leak * (steady_state - lat_velocity_);
    set_lat_status(VyStatus::kModel, true);
  }

  void set_lat_status(VyStatus status, bool valid) {
    estimate_.lat_velocity = lat_velocity_;
    estimate_.lat_velocity_status = status;
    estimate_.lat_velocity_valid = valid;
  }

  VehicleParams<Scalar> vehicle_;
  MotionEstimatorParams<Scalar> tuning_;
  Scalar rear_cornering_stiffness_;
  MotionEstimate<Scalar> estimate_;
  Scalar long_velocity_ = Scalar(0);
  Scalar lat_velocity_ = Scalar(0);
  Scalar accel_offset_ = Scalar(0);
  // Covariance of [v_x, b]: var(v_x), cov(v_x, b), var(b).
  struct {
    Scalar vv = Scalar(0);
    Scalar vb = Scalar(0);
    Scalar bb = Scalar(0);
  } covariance_;
  Scalar time_without_wheels_ = Scalar(0);
  Scalar time_agreeing_ = Scalar(0);
  bool initialised_ = false;
  bool lost_ = false;
};

}  // namespace mu::est
