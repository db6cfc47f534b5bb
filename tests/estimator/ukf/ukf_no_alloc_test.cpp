// predict, update and hold_state allocate nothing, on the normal path and on the fault paths
// (docs/background.md 5.2). EIGEN_RUNTIME_NO_MALLOC makes Eigen assert on any heap use while
// set_is_malloc_allowed(false); the replaced operator new counts every C++ allocation.

#define EIGEN_RUNTIME_NO_MALLOC
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <atomic>
#include <cstdlib>
#include <limits>
#include <new>
#include <vector>

#include "estimator/ukf.hpp"

namespace {
std::atomic<long> g_allocations{0};

void* counted_allocation(std::size_t size) {
  ++g_allocations;
  if (void* p = std::malloc(size == 0u ? 1u : size)) {
    return p;
  }
  throw std::bad_alloc();
}

void* counted_aligned_allocation(std::size_t size, std::align_val_t alignment) {
  ++g_allocations;
  const std::size_t align = static_cast<std::size_t>(alignment);
  const std::size_t rounded = (size + align - 1u) / align * align;
  if (void* p = std::aligned_alloc(align, rounded == 0u ? align : rounded)) {
    return p;
  }
  throw std::bad_alloc();
}
}  // namespace

void* operator new(std::size_t size) { return counted_allocation(size); }
void* operator new[](std::size_t size) { return counted_allocation(size); }
void* operator new(std::size_t size, const std::nothrow_t&) noexcept {
  ++g_allocations;
  return std::malloc(size == 0u ? 1u : size);
}
void* operator new[](std::size_t size, const std::nothrow_t&) noexcept {
  ++g_allocations;
  return std::malloc(size == 0u ? 1u : size);
}
void* operator new(std::size_t size, std::align_val_t alignment) {
  return counted_aligned_allocation(size, alignment);
}
void* operator new[](std::size_t size, std::align_val_t alignment) {
  return counted_aligned_allocation(size, alignment);
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }

namespace mu::est {
namespace {

class NoAllocScope {
 public:
  NoAllocScope() : start_(g_allocations.load()) { Eigen::internal::set_is_malloc_allowed(false); }
  ~NoAllocScope() { Eigen::internal::set_is_malloc_allowed(true); }
  NoAllocScope(const NoAllocScope&) = delete;
  NoAllocScope& operator=(const NoAllocScope&) = delete;
  long count() const { return g_allocations.load() - start_; }

 private:
  long start_;
};

template <typename Scalar>
void exercise_all_paths() {
  using Filter = mu::est::Ukf<Scalar, 8, 3>;
  using StateVector = typename Filter::StateVector;
  using StateMatrix = typename Filter::StateMatrix;
  using MeasurementVector = typename Filter::MeasurementVector;
  using MeasurementMatrix = typename Filter::MeasurementMatrix;
  using Row = Eigen::Matrix<Scalar, 3, 8>;

  Filter ukf;
  ASSERT_TRUE(ukf.initialise(StateVector::Constant(Scalar(0.5)), Scalar(0.1) * StateMatrix::Identity()));
  const StateMatrix Q = Scalar(1e-5) * StateMatrix::Identity();
  const MeasurementMatrix R = Scalar(0.01) * MeasurementMatrix::Identity();
  const Row H = Row::Constant(Scalar(0.3)) + Row::Identity();
  const StateMatrix F = Scalar(0.9) * StateMatrix::Identity();
  const auto h = [&H](const StateVector& x) -> MeasurementVector { return H * x; };
  const auto f = [&F](const StateVector& x) -> StateVector { return F * x; };
  const MeasurementVector z = MeasurementVector::Constant(Scalar(0.6));
  typename Filter::MeasurementMask active = Filter::MeasurementMask::Constant(true);
  active(1) = false;
  StateMatrix indefinite = StateMatrix::Identity();
  indefinite(6, 7) = indefinite(7, 6) = Scalar(2);
  StateMatrix asymmetric = StateMatrix::Identity();
  asymmetric(1, 0) = Scalar(1.5);

  ukf.predict_random_walk(Q);  // warm-up: nothing lazily initialised may allocate later either
  ukf.update(z, h, R);
  long allocations = 0;
  {
    NoAllocScope scope;
    for (int k = 0; k < 10; ++k) {
      ukf.predict_random_walk(Q);
      ukf.predict(f, Q);
      ukf.update(z, h, R);
      ukf.update(z, h, R, mu::est::Gate::kBypass);
      ukf.hold_state(7, Scalar(1e-4));
      ukf.update(z, h, R, mu::est::Gate::kApply, active);
    }
    ukf.set_covariance(asymmetric);  // repair path
    ukf.update(z, h, R);
    ukf.set_covariance(indefinite);  // reset path
    ukf.update(z, h, R);
    ukf.set_covariance(indefinite);  // suppressed-reset path
    ukf.predict(f, Q);
    ukf.update(MeasurementVector::Constant(std::numeric_limits<Scalar>::quiet_NaN()), h, R);
    allocations = scope.count();
  }
  EXPECT_EQ(allocations, 0);
  EXPECT_EQ(ukf.counters().covariance_resets, 1u);
  EXPECT_EQ(ukf.counters().resets_suppressed, 1u);
  EXPECT_GT(ukf.counters().cholesky_retries, 0u);
}

TEST(ukf, StepsAllocateNothingDouble) { exercise_all_paths<double>(); }
TEST(ukf, StepsAllocateNothingFloat) { exercise_all_paths<float>(); }

// The two detectors work: operator new is counted, and dynamic Eigen memory is caught.
TEST(ukf, AllocationCounterSeesOperatorNew) {
  long allocations = 0;
  {
    NoAllocScope scope;
    std::vector<int> v(16);
    v[3] = 1;
    allocations = scope.count();
  }
  EXPECT_GE(allocations, 1);
}

TEST(ukf, DynamicEigenAllocationIsCaught) {
  EXPECT_DEATH(
      {
        NoAllocScope scope;
        Eigen::MatrixXf m(10, 10);
        m.setZero();
      },
      "");
}

}  // namespace
}  // namespace mu::est
