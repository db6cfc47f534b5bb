// Google Benchmark of one full estimator step (input guard, vx/vy, kinematics, tyre forces, UKF
// predict + update over 8 states, fusion, status) on the host, float and double. The inputs are a
// recorded synthetic braking-in-a-turn sequence, so every step runs the excited path.
//
//   build/host/tests/benchmarks/mu_estimator_benchmark --benchmark_min_time=2

#include <benchmark/benchmark.h>

#include <vector>

#include "../estimator/integration/synthetic_drive.hpp"
#include "estimator/mu_estimator.hpp"

namespace mu::est {
namespace {

template <typename Scalar>
std::vector<EstimatorInputs<Scalar>> recorded_manoeuvre() {
  testing::SyntheticDrive drive(Calibration<double>{}, 0.85, 25.0);
  std::vector<EstimatorInputs<Scalar>> steps;
  for (int step = 0; step < 1000; ++step) {
    testing::DriveCommand command;
    command.kappa = -0.02;
    command.front_steer = 0.02;
    steps.push_back(drive.step<Scalar>(command));
  }
  return steps;
}

template <typename Scalar>
void estimator_step(benchmark::State& state) {
  const std::vector<EstimatorInputs<Scalar>> steps = recorded_manoeuvre<Scalar>();
  MuEstimator<Scalar> estimator{Calibration<Scalar>{}};
  for (std::size_t i = 0; i < 100; ++i) {  // leave NotExcited: the timed steps all run the update
    estimator.step(steps[i]);
  }
  std::size_t next = 100;
  for (auto _ : state) {
    benchmark::DoNotOptimize(estimator.step(steps[next]));
    next = next + 1 < steps.size() ? next + 1 : 100;
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}

BENCHMARK_TEMPLATE(estimator_step, float);
BENCHMARK_TEMPLATE(estimator_step, double);

}  // namespace
}  // namespace mu::est

BENCHMARK_MAIN();
