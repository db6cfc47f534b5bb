#pragma once
// The baseline estimator: the product's step (estimator/mu_estimator.hpp: input guard, v_x/v_y
// pre-estimation, slips and loads, friction filter, fusion (36), status rules) with
// BaselineFrictionFilter in place of FrictionFilter. Everything but the tyre force model is the
// product's own code, so a difference in the results table is the normalisation's.
// Precondition as for MuEstimator; the baseline's tyre is always the Magic Formula 2006 set, on which
// LMUX/LMUY scaling is defined.

#include "baseline/baseline_filter.hpp"
#include "estimator/mu_estimator.hpp"

namespace mu::baseline {

template <typename Scalar>
using BaselineEstimator = est::MuEstimator<Scalar, BaselineFrictionFilter<Scalar>>;

}  // namespace mu::baseline
