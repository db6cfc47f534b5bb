#include "trace_writer.hpp"

#include <cerrno>
#include <cmath>

namespace mu::host {
namespace {

constexpr const char* kWheels[est::kNumWheels] = {"FL", "FR", "RL", "RR"};

bool print_per_wheel(std::FILE* file, const char* name) {
  bool ok = true;
  for (const char* wheel : kWheels) {
    ok = ok && std::fprintf(file, ",%s_%s", name, wheel) > 0;
  }
  return ok;
}

bool print_values(std::FILE* file, const est::PerWheel<float>& values) {
  bool ok = true;
  for (const float value : values) {
    ok = ok && std::fprintf(file, ",%.6g", static_cast<double>(value)) > 0;
  }
  return ok;
}

}  // namespace

bool TraceWriter::noted(bool ok) {
  if (!ok && error_ == 0) {
    error_ = errno != 0 ? errno : EIO;
  }
  return ok && error_ == 0;
}

bool TraceWriter::write_header() {
  bool ok =
      std::fprintf(file_,
                   "time,status,mu_peak,mu_lower,mu_upper,excitation,nis,vx,vx_valid,vy,accel_offset") > 0;
  for (const char* name : {"kappa", "alpha", "Fz", "mu_x", "mu_y", "sd_mu_x", "sd_mu_y"}) {
    ok = ok && print_per_wheel(file_, name);
  }
  return noted(ok && std::fprintf(file_,
                                  ",dvx,dvy,sd_dvx,sd_dvy,innovation_ax,innovation_ay,innovation_yaw,"
                                  "innovation_Fx_FL,innovation_Fx_FR,"
                                  "innovation_Fx_RL,innovation_Fx_RR\n") > 0);
}

bool TraceWriter::write_step(std::int64_t time_us, const est::MuEstimator<float>& estimator) {
  const est::EstimatorOutput<float>& out = estimator.output();
  const auto& ukf = estimator.friction_filter().ukf();
  const auto& x = ukf.state();
  const auto& P = ukf.covariance();
  const auto sd = [&](int i) { return static_cast<double>(std::sqrt(P(i, i))); };
  bool ok = std::fprintf(file_, "%.6f,%s,%.4f,%.4f,%.4f,%.4f,%.4g,%.5f,%d,%.5f,%.5f",
                         static_cast<double>(time_us) * 1e-6, est::to_string(out.status),
                         static_cast<double>(out.mu_peak), static_cast<double>(out.mu_lower),
                         static_cast<double>(out.mu_upper), static_cast<double>(out.excitation),
                         static_cast<double>(out.nis), static_cast<double>(out.long_velocity),
                         out.long_velocity_valid ? 1 : 0, static_cast<double>(out.lat_velocity),
                         static_cast<double>(estimator.motion().accel_offset())) > 0;
  ok = ok && print_values(file_, out.slip_ratio) && print_values(file_, out.slip_angle) &&
       print_values(file_, out.normal_force);
  for (int block = 0; block < 2; ++block) {
    for (std::size_t wheel = 0; wheel < est::kNumWheels; ++wheel) {
      const int i = block == 0 ? est::mu_x_index(wheel) : est::mu_y_index(wheel);
      ok = ok && std::fprintf(file_, ",%.5f", static_cast<double>(x(i))) > 0;
    }
  }
  for (int block = 0; block < 2; ++block) {
    for (std::size_t wheel = 0; wheel < est::kNumWheels; ++wheel) {
      ok = ok &&
           std::fprintf(file_, ",%.5f", sd(block == 0 ? est::mu_x_index(wheel) : est::mu_y_index(wheel))) > 0;
    }
  }
  ok = ok && std::fprintf(file_, ",%.5f,%.5f,%.5f,%.5f", static_cast<double>(x(est::kLongVelocityErrorIndex)),
                          static_cast<double>(x(est::kLatVelocityErrorIndex)),
                          sd(est::kLongVelocityErrorIndex), sd(est::kLatVelocityErrorIndex)) > 0;
  // The last update's innovations z - h(x) per measurement row (0 for rows that took no part).
  for (int row = 0; row < est::kFrictionMeasurements; ++row) {
    ok = ok && std::fprintf(file_, ",%.4g", static_cast<double>(ukf.innovation()(row))) > 0;
  }
  return noted(ok && std::fputc('\n', file_) != EOF);
}

}  // namespace mu::host
