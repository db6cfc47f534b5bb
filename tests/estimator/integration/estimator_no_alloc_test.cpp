// The estimator step allocates nothing: global operator new is counted, and Eigen's own guard
// (EIGEN_RUNTIME_NO_MALLOC) is armed around the step, so a dynamic-size temporary inside Eigen would
// assert as well.
#define EIGEN_RUNTIME_NO_MALLOC

#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "estimator/mu_estimator.hpp"
#include "synthetic_drive.hpp"

namespace {
std::atomic<long> g_allocations{0};
}  // namespace

void* operator new(std::size_t size) {
  ++g_allocations;
  if (void* p = std::malloc(size == 0 ? 1 : size)) {
    return p;
  }
  throw std::bad_alloc();
}
void* operator new[](std::size_t size) { return ::operator new(size); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

namespace mu::est {
namespace {

class NoAllocationScope {
 public:
  NoAllocationScope() : start_(g_allocations.load()) { Eigen::internal::set_is_malloc_allowed(false); }
  ~NoAllocationScope() { Eigen::internal::set_is_malloc_allowed(true); }
  NoAllocationScope(const NoAllocationScope&) = delete;
  NoAllocationScope& operator=(const NoAllocationScope&) = delete;
  long count() const { return g_allocations.load() - start_; }

 private:
  long start_;
};

TEST(EstimatorNoAlloc, CounterSeesAnAllocation) {
  const long before = g_allocations.load();
  // A direct call: a new-expression may be elided by the optimiser, a call to operator new may not.
  ::operator delete(::operator new(16));
  EXPECT_EQ(g_allocations.load() - before, 1);
}

template <typename Scalar>
void expect_steps_allocate_nothing() {
  testing::SyntheticDrive drive(Calibration<double>{}, 0.85, 25.0);
  MuEstimator<Scalar> estimator{Calibration<Scalar>{}};
  // Every branch of the step: free rolling, braking, steering, a bad input.
  for (int step = 0; step < 400; ++step) {
    testing::DriveCommand command;
    command.kappa = step < 100 ? 0.0 : -0.02;
    command.front_steer = step > 200 ? 0.03 : 0.0;
    EstimatorInputs<Scalar> in = drive.step<Scalar>(command);
    if (step == 300) {
      in.long_accel.valid = false;
    }
    NoAllocationScope scope;
    estimator.step(in);
    ASSERT_EQ(scope.count(), 0) << "step " << step;
  }
}

TEST(EstimatorNoAlloc, FloatStepAllocatesNothing) { expect_steps_allocate_nothing<float>(); }
TEST(EstimatorNoAlloc, DoubleStepAllocatesNothing) { expect_steps_allocate_nothing<double>(); }

}  // namespace
}  // namespace mu::est
