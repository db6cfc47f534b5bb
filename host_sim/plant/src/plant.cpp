#include "plant/plant.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

namespace mu::sim {

namespace {

constexpr double kPi = 3.14159265358979323846;

// The brake never applies more torque than stops the wheel within this time: at speed that is always more
// than the brake has (Coulomb friction), near standstill it turns the brake into stiction that holds the
// wheel without the torque flipping sign every step. 2 ms keeps the rate 1/t well inside RK4's stability
// region at the 1 ms step.
constexpr double kBrakeStopTime = 0.002;  // [s]
// Rolling resistance opposes rolling; it fades in over this circumferential speed, so it neither chatters
// nor drives a wheel at rest.
constexpr double kRollingFadeSpeed = 0.1;  // [m/s]
// Denominator floor of the kinematic slips reported as truth (kappa and alpha are undefined at rest).
constexpr double kTruthSlipSpeedFloor = 0.1;  // [m/s]
// Below this load a wheel has lost contact.
constexpr double kMinContactLoad = 1.0;  // [N]

double travel_direction(double speed) { return speed < 0.0 ? -1.0 : 1.0; }

// 1 at rest, 0 from `fade` up, a half cosine in between (smooth in the speed).
double low_speed_weight(double speed, double fade) {
  return speed >= fade ? 0.0 : 0.5 * (1.0 + std::cos(kPi * speed / fade));
}

void require_finite(double value, const char* what) {
  if (!std::isfinite(value)) {
    throw std::invalid_argument(std::string(what) + " is not finite");
  }
}

void validate(const DriverCommand& command) {
  require_finite(command.steering_wheel_angle, "DriverCommand.steering_wheel_angle");
  for (std::size_t i = 0; i < kWheelCount; ++i) {
    require_finite(command.drive_torque[i], "DriverCommand.drive_torque");
    require_finite(command.brake_torque[i], "DriverCommand.brake_torque");
    if (command.brake_torque[i] < 0.0) {
      throw std::invalid_argument("DriverCommand.brake_torque must be >= 0, got " +
                                  std::to_string(command.brake_torque[i]));
    }
  }
}

void validate(const PlantInitialState& initial) {
  for (const double value :
       {initial.x, initial.y, initial.yaw, initial.vx, initial.vy, initial.yaw_rate, initial.distance}) {
    require_finite(value, "PlantInitialState");
  }
  if (initial.wheel_omega) {
    for (const double omega : *initial.wheel_omega) {
      require_finite(omega, "PlantInitialState.wheel_omega");
    }
  }
}

// Signed brake torque against the rotation: Coulomb friction of the given capacity, but never more than
// stops the wheel within kBrakeStopTime, which makes it stiction at rest.
double brake_torque_acting(double free_torque, double capacity, double inertia, double omega) {
  return std::clamp(free_torque + inertia * omega / kBrakeStopTime, -capacity, capacity);
}

}  // namespace

struct Plant::WheelVelocity {
  double x;  // along the wheel heading [m/s]
  double y;  // across it, to the left [m/s]
};

struct Plant::WheelForces {
  WheelVelocity centre;
  TyreForce force;
  double brake_torque;  // signed, along the rotation it opposes [Nm]
  double omega_rate;
  double kappa_rate;
  double tan_alpha_rate;
  std::size_t surface;
};

struct Plant::Evaluation {
  State rate;
  std::array<double, 4> fz;
  std::array<WheelForces, 4> wheel;
  double ax;  // specific force at the CG, body axes [m/s^2]
  double ay;
};

Plant::Plant(const PlantVehicleParams& params, RoadMap road, RoadMode mode, const PlantInitialState& initial)
    : params_(params),
      road_(std::move(road)),
      mode_(mode),
      reference_tyre_(params.tyre),
      abs_(params),
      tcs_(params),
      state_{},
      truth_{} {
  params_.validate();
  validate(initial);
  surface_tyres_.reserve(road_.surface_count());
  for (std::size_t i = 0; i < road_.surface_count(); ++i) {
    surface_tyres_.emplace_back(params_.tyre, road_.surface(i), mode_);
  }
  state_ = initial_state(initial);
  publish(DriverCommand{}, inputs_for(DriverCommand{}));
}

Plant::State Plant::initial_state(const PlantInitialState& initial) const {
  State s{};
  s.x = initial.x;
  s.y = initial.y;
  s.yaw = initial.yaw;
  s.vx = initial.vx;
  s.vy = initial.vy;
  s.yaw_rate = initial.yaw_rate;
  s.distance = initial.distance;
  for (std::size_t i = 0; i < kWheelCount; ++i) {
    const double v_cx = initial.vx - wheel_y(params_, i) * initial.yaw_rate;
    const double v_cy = initial.vy + wheel_x(params_, i) * initial.yaw_rate;
    WheelState& w = s.wheel[i];
    w.omega = initial.wheel_omega ? (*initial.wheel_omega)[i] : v_cx / params_.rolling_radius;
    if (initial.contact_relaxed) {
      const double speed = std::max(std::abs(v_cx), kTruthSlipSpeedFloor);
      w.kappa = (w.omega * params_.rolling_radius - v_cx) / speed;
      w.tan_alpha = -v_cy / speed;
    }
  }
  return s;
}

Plant::Inputs Plant::inputs_for(const DriverCommand& command) const {
  const double limit = params_.max_road_wheel_angle;
  return {std::clamp(command.steering_wheel_angle / params_.steering_ratio, -limit, limit),
          command.drive_torque, command.brake_torque};
}

Plant::State Plant::add_scaled(const State& s, const State& rate, double h) {
  State r = s;
  r.x += h * rate.x;
  r.y += h * rate.y;
  r.yaw += h * rate.yaw;
  r.vx += h * rate.vx;
  r.vy += h * rate.vy;
  r.yaw_rate += h * rate.yaw_rate;
  r.roll += h * rate.roll;
  r.roll_rate += h * rate.roll_rate;
  r.pitch += h * rate.pitch;
  r.pitch_rate += h * rate.pitch_rate;
  r.distance += h * rate.distance;
  for (std::size_t i = 0; i < kWheelCount; ++i) {
    r.wheel[i].omega += h * rate.wheel[i].omega;
    r.wheel[i].kappa += h * rate.wheel[i].kappa;
    r.wheel[i].tan_alpha += h * rate.wheel[i].tan_alpha;
  }
  return r;
}

// The suspension carries the whole load transfer (roll and pitch axes at ground level): the roll moment
// k phi + c dphi/dt is shared between the axles by the front roll-stiffness share, the pitch moment
// k theta + c dtheta/dt moves load between the axles. The loads sum to m g while no wheel lifts.
std::array<double, 4> Plant::wheel_loads(const State& s) const {
  const PlantVehicleParams& p = params_;
  const double wheelbase = p.wheelbase();
  const double weight = p.mass * kGravity;
  const double static_front = 0.5 * weight * p.cg_to_rear_axle / wheelbase;
  const double static_rear = 0.5 * weight * p.cg_to_front_axle / wheelbase;
  const double roll_moment = p.roll_stiffness * s.roll + p.roll_damping * s.roll_rate;
  const double pitch_moment = p.pitch_stiffness * s.pitch + p.pitch_damping * s.pitch_rate;
  const double front_lateral = p.roll_stiffness_front_share * roll_moment / p.track_front;
  const double rear_lateral = (1.0 - p.roll_stiffness_front_share) * roll_moment / p.track_rear;
  const double longitudinal = 0.5 * pitch_moment / wheelbase;
  const std::array<double, 4> load = {
      static_front + longitudinal - front_lateral, static_front + longitudinal + front_lateral,
      static_rear - longitudinal - rear_lateral, static_rear - longitudinal + rear_lateral};
  return {std::max(load[0], 0.0), std::max(load[1], 0.0), std::max(load[2], 0.0), std::max(load[3], 0.0)};
}

// Wheel-centre velocity of the wheel at (x, y) in body axes, in the frame of a wheel steered by `steer`.
Plant::WheelVelocity Plant::centre_velocity(const State& s, double x, double y, double steer) {
  const double body_x = s.vx - y * s.yaw_rate;
  const double body_y = s.vy + x * s.yaw_rate;
  return {body_x * std::cos(steer) + body_y * std::sin(steer),
          -body_x * std::sin(steer) + body_y * std::cos(steer)};
}

// The tyre sees the contact patch's lagged slips; below walking pace a damping force on the slip
// velocity is added (as extra slip, so that the friction limit still holds).
TyreForce Plant::tyre_force(const WheelState& w, const WheelVelocity& centre, double fz,
                            std::size_t surface) const {
  const PlantVehicleParams& p = params_;
  const double slip_speed = w.omega * p.rolling_radius - centre.x;
  double kappa = w.kappa;
  double tan_alpha = w.tan_alpha;
  const double weight = low_speed_weight(std::abs(centre.x), p.low_speed_fade);
  if (weight > 0.0 && fz > kMinContactLoad) {
    const est::SlipStiffness<double> stiffness = reference_tyre_.slip_stiffness(fz);
    kappa += weight * p.low_speed_damping * slip_speed / stiffness.longitudinal;
    tan_alpha -= weight * p.low_speed_damping * centre.y / stiffness.cornering;
  }
  return surface_tyres_[surface].forces(kappa, std::atan(tan_alpha), fz, travel_direction(centre.x));
}

Plant::WheelForces Plant::wheel_forces(const State& s, const Inputs& in, std::size_t i, double fz) const {
  const PlantVehicleParams& p = params_;
  const double steer = is_front(i) ? in.road_wheel_angle : 0.0;
  const WheelState& w = s.wheel[i];
  WheelForces out{};
  out.centre = centre_velocity(s, wheel_x(p, i), wheel_y(p, i), steer);
  const double slip_speed = w.omega * p.rolling_radius - out.centre.x;
  const double speed = std::abs(out.centre.x);
  // Contact-patch deflection (Pacejka 2006, transient slip): sigma dkappa'/dt + |v_cx| kappa' = -V_sx and
  // sigma dtan(alpha')/dt + |v_cx| tan(alpha') = -v_cy, i.e. a first-order lag with time constant sigma/|v|.
  out.kappa_rate = (slip_speed - speed * w.kappa) / p.relaxation_length_x;
  out.tan_alpha_rate = (-out.centre.y - speed * w.tan_alpha) / p.relaxation_length_y;
  out.surface = road_.surface_index(s.distance + wheel_x(p, i), is_left(i));
  out.force = tyre_force(w, out.centre, fz, out.surface);

  const double rolling = p.rolling_resistance * fz * p.rolling_radius *
                         std::tanh(w.omega * p.rolling_radius / kRollingFadeSpeed);
  const double free_torque = in.drive_torque[i] - p.rolling_radius * out.force.fx - rolling;
  const double inertia = wheel_inertia(p, i);
  out.brake_torque = brake_torque_acting(free_torque, in.brake_torque[i], inertia, w.omega);
  out.omega_rate = (free_torque - out.brake_torque) / inertia;
  return out;
}

Plant::Evaluation Plant::evaluate(const State& s, const Inputs& in) const {
  const PlantVehicleParams& p = params_;
  Evaluation e{};
  e.fz = wheel_loads(s);
  double force_x = 0.0;
  double force_y = 0.0;
  double yaw_moment = 0.0;
  for (std::size_t i = 0; i < kWheelCount; ++i) {
    const WheelForces w = wheel_forces(s, in, i, e.fz[i]);
    const double steer = is_front(i) ? in.road_wheel_angle : 0.0;
    const double fx = w.force.fx * std::cos(steer) - w.force.fy * std::sin(steer);
    const double fy = w.force.fx * std::sin(steer) + w.force.fy * std::cos(steer);
    force_x += fx;
    force_y += fy;
    yaw_moment += wheel_x(p, i) * fy - wheel_y(p, i) * fx;
    e.wheel[i] = w;
    e.rate.wheel[i] = {w.omega_rate, w.kappa_rate, w.tan_alpha_rate};
  }
  const double drag = 0.5 * p.air_density * p.drag_area * s.vx * std::abs(s.vx);
  e.ax = (force_x - drag) / p.mass;
  e.ay = force_y / p.mass;

  State& r = e.rate;
  r.x = s.vx * std::cos(s.yaw) - s.vy * std::sin(s.yaw);
  r.y = s.vx * std::sin(s.yaw) + s.vy * std::cos(s.yaw);
  r.yaw = s.yaw_rate;
  r.vx = e.ax + s.vy * s.yaw_rate;
  r.vy = e.ay - s.vx * s.yaw_rate;
  r.yaw_rate = yaw_moment / p.yaw_inertia;
  // The tyre forces act at the ground, h below the CG (drag is taken to act at CG height): they drive the
  // body's roll and pitch; gravity destabilises both by m g h per radian.
  const double tipping = p.mass * kGravity * p.cg_height;
  r.roll = s.roll_rate;
  r.roll_rate =
      (p.cg_height * force_y + (tipping - p.roll_stiffness) * s.roll - p.roll_damping * s.roll_rate) /
      p.roll_inertia;
  r.pitch = s.pitch_rate;
  r.pitch_rate =
      (-p.cg_height * force_x + (tipping - p.pitch_stiffness) * s.pitch - p.pitch_damping * s.pitch_rate) /
      p.pitch_inertia;
  r.distance = s.vx;
  return e;
}

void Plant::step(const DriverCommand& command) {
  validate(command);
  Inputs in = inputs_for(command);
  const double vx_rate = truth_.ax + truth_.vy * truth_.yaw_rate;
  for (std::size_t i = 0; i < kWheelCount; ++i) {
    in.drive_torque[i] = tcs_.modulate(i, command.drive_torque[i], truth_.wheel[i], vx_rate);
    in.brake_torque[i] =
        abs_.modulate(i, command.brake_torque[i], in.drive_torque[i], truth_.wheel[i], vx_rate);
  }
  const double h = kPlantStepS;
  const State k1 = evaluate(state_, in).rate;
  const State k2 = evaluate(add_scaled(state_, k1, 0.5 * h), in).rate;
  const State k3 = evaluate(add_scaled(state_, k2, 0.5 * h), in).rate;
  const State k4 = evaluate(add_scaled(state_, k3, h), in).rate;
  state_ = add_scaled(add_scaled(add_scaled(add_scaled(state_, k1, h / 6.0), k2, h / 3.0), k3, h / 3.0), k4,
                      h / 6.0);
  truth_.time_s += h;
  publish(command, in);
}

void Plant::publish(const DriverCommand& command, const Inputs& in) {
  const Evaluation e = evaluate(state_, in);
  const PlantVehicleParams& p = params_;
  PlantTruth& t = truth_;
  t.x = state_.x;
  t.y = state_.y;
  t.yaw = state_.yaw;
  t.vx = state_.vx;
  t.vy = state_.vy;
  t.yaw_rate = state_.yaw_rate;
  t.yaw_acceleration = e.rate.yaw_rate;
  t.ax = e.ax;
  t.ay = e.ay;
  t.road_wheel_angle = in.road_wheel_angle;
  t.steering_wheel_angle = in.road_wheel_angle * p.steering_ratio;
  t.roll = state_.roll;
  t.pitch = state_.pitch;
  t.distance = state_.distance;
  for (std::size_t i = 0; i < kWheelCount; ++i) {
    const WheelForces& w = e.wheel[i];
    const WheelState& s = state_.wheel[i];
    const double slip_denominator = std::max(std::abs(w.centre.x), kTruthSlipSpeedFloor);
    WheelTruth& out = t.wheel[i];
    out.mu_peak = road_.surface(w.surface).mu;
    out.kappa = (s.omega * p.rolling_radius - w.centre.x) / slip_denominator;
    out.alpha = -std::atan(w.centre.y / slip_denominator);
    out.fz = e.fz[i];
    out.fx = w.force.fx;
    out.fy = w.force.fy;
    out.omega = s.omega;
    out.circumferential_speed = s.omega * p.rolling_radius;
    out.net_torque = in.drive_torque[i] - w.brake_torque;
    out.kappa_transient = s.kappa;
    out.alpha_transient = std::atan(s.tan_alpha);
    out.centre_speed_x = w.centre.x;
    out.drive_torque = in.drive_torque[i];
    out.brake_torque = in.brake_torque[i];
    out.abs_active = in.brake_torque[i] < command.brake_torque[i];
  }
}

}  // namespace mu::sim
