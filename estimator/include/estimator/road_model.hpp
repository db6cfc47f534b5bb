#pragma once
// Typical road surfaces: the Burckhardt friction curve with Kiencke's resultant-slip extension
// (docs/method.md section 1). These curves are the "adjacent roads" of the equal-ratio normalisation and the
// reference surface of the fusion step; they also drive the Kiencke truth plant.
//
// Sources: Burckhardt, "Fahrwerktechnik: Radschlupf-Regelsysteme", Vogel 1993, as tabulated in
// Kiencke & Nielsen, "Automotive Control Systems", Springer 2000/2005 (c1..c3 and the c4 velocity term).

#include <array>
#include <cstddef>
#include <cstdint>

#include "estimator/scalar_math.hpp"

namespace mu::est {

// Values 1..6 are the MUE_RoadClass codes of docs/can_interface.md 6.1, so the id goes onto CAN unchanged.
// Dry cobblestone has no CAN code: its curve shape breaks the equal-ratio property (docs/method.md 1.3).
enum class RoadId : std::uint8_t {
  kDryAsphalt = 1,
  kDryConcrete = 2,
  kWetAsphalt = 3,
  kWetCobblestone = 4,
  kSnow = 5,
  kIce = 6,
  kDryCobblestone = 7,
};

inline constexpr std::uint8_t kCanRoadClassUnknown = 0;

constexpr std::uint8_t can_road_class(RoadId id) {
  return id == RoadId::kDryCobblestone ? kCanRoadClassUnknown : static_cast<std::uint8_t>(id);
}

template <typename Scalar>
struct BurckhardtRoad {
  RoadId id;
  Scalar c1;  // maximum of the curve
  Scalar c2;  // shape
  Scalar c3;  // drop from the maximum to the value at s = 1
  Scalar c4;  // Kiencke wetness/speed term [s/m], 0.02..0.04 when used; 0 = no speed dependence
};

// The c1..c3 table of Burckhardt 1993 (docs/method.md 1.3).
template <typename Scalar>
constexpr BurckhardtRoad<Scalar> burckhardt_road(RoadId id, Scalar c4 = Scalar(0)) {
  using math::lit;
  switch (id) {
    case RoadId::kDryAsphalt:
      return {id, lit<Scalar>(1.2801L), lit<Scalar>(23.99L), lit<Scalar>(0.52L), c4};
    case RoadId::kDryConcrete:
      return {id, lit<Scalar>(1.1973L), lit<Scalar>(25.168L), lit<Scalar>(0.5373L), c4};
    case RoadId::kWetAsphalt:
      return {id, lit<Scalar>(0.857L), lit<Scalar>(33.822L), lit<Scalar>(0.347L), c4};
    case RoadId::kWetCobblestone:
      return {id, lit<Scalar>(0.4004L), lit<Scalar>(33.708L), lit<Scalar>(0.1204L), c4};
    case RoadId::kSnow:
      return {id, lit<Scalar>(0.1946L), lit<Scalar>(94.129L), lit<Scalar>(0.0646L), c4};
    case RoadId::kIce:
      return {id, lit<Scalar>(0.05L), lit<Scalar>(306.39L), lit<Scalar>(0.0L), c4};
    case RoadId::kDryCobblestone:
      break;
  }
  return {RoadId::kDryCobblestone, lit<Scalar>(1.3713L), lit<Scalar>(6.4565L), lit<Scalar>(0.6691L), c4};
}

// Burckhardt static curve mu(s) = c1 (1 - exp(-c2 s)) - c3 s, for 0 <= s <= 1.
template <typename Scalar>
Scalar burckhardt_mu(const BurckhardtRoad<Scalar>& road, Scalar slip) {
  return road.c1 * (Scalar(1) - math::exp(-road.c2 * slip)) - road.c3 * slip;
}

// Kiencke (17): mu_res(s_res, v) = mu_Burckhardt(s_res) * exp(-c4 s_res v).
template <typename Scalar>
Scalar resultant_mu(const BurckhardtRoad<Scalar>& road, Scalar resultant_slip, Scalar speed) {
  return burckhardt_mu(road, resultant_slip) * math::exp(-road.c4 * resultant_slip * speed);
}

template <typename Scalar>
struct CurvePeak {
  Scalar mu;    // maximum of the resultant curve on 0 <= s <= 1
  Scalar slip;  // resultant slip where it is reached
};

namespace detail {

// Peak of the static curve from d mu / ds = 0. A curve without a falling branch (c3 = 0, ice) rises
// monotonically, so its maximum on the slip domain is at s = 1.
template <typename Scalar>
CurvePeak<Scalar> static_curve_peak(const BurckhardtRoad<Scalar>& road) {
  const Scalar initial_slope = road.c1 * road.c2;
  if (road.c3 <= Scalar(0)) {
    return {burckhardt_mu(road, Scalar(1)), Scalar(1)};
  }
  if (initial_slope <= road.c3) {
    return {Scalar(0), Scalar(0)};
  }
  const Scalar slip = math::min(math::log(initial_slope / road.c3) / road.c2, Scalar(1));
  return {burckhardt_mu(road, slip), slip};
}

// With the speed term the peak has no closed form. mu_B is concave and positive before its own peak,
// so log(mu_res) is concave there and g(s) = mu_B'(s) - c4 v mu_B(s) (the sign of d mu_res / ds) falls
// through zero exactly once on [0, s_static]: bisection on g cannot pick a wrong local extremum.
template <typename Scalar>
CurvePeak<Scalar> speed_dependent_peak(const BurckhardtRoad<Scalar>& road, Scalar speed) {
  const Scalar decay = road.c4 * speed;
  const auto rising = [&road, decay](Scalar s) {
    const Scalar slope = road.c1 * road.c2 * math::exp(-road.c2 * s) - road.c3;
    return slope > decay * burckhardt_mu(road, s);
  };
  Scalar lo = Scalar(0);
  Scalar hi = static_curve_peak(road).slip;
  if (rising(hi)) {
    return {resultant_mu(road, hi, speed), hi};
  }
  constexpr int kBisections = 64;  // halves [0, 1] below the double resolution
  for (int i = 0; i < kBisections; ++i) {
    const Scalar mid = (lo + hi) / Scalar(2);
    if (rising(mid)) {
      lo = mid;
    } else {
      hi = mid;
    }
  }
  return {resultant_mu(road, lo, speed), lo};
}

}  // namespace detail

// Peak of the resultant curve at a given speed, computed from the curve itself.
template <typename Scalar>
CurvePeak<Scalar> curve_peak(const BurckhardtRoad<Scalar>& road, Scalar speed = Scalar(0)) {
  if (road.c4 * speed == Scalar(0)) {
    return detail::static_curve_peak(road);
  }
  return detail::speed_dependent_peak(road, speed);
}

// Kiencke slips (18)-(19). longitudinal is s_L with the sign of the force it produces: > 0 driving,
// < 0 braking (docs/method.md 1.2, "unified definition"); lateral is s_S with the sign of alpha.
template <typename Scalar>
struct KienckeSlip {
  Scalar longitudinal = Scalar(0);
  Scalar lateral = Scalar(0);
};

// wheel_centre_speed: |v_w| >= 0 along the direction of travel; circumferential_speed: omega * r.
template <typename Scalar>
KienckeSlip<Scalar> kiencke_slip(Scalar wheel_centre_speed, Scalar circumferential_speed, Scalar alpha) {
  const Scalar v_heading = wheel_centre_speed * math::cos(alpha);
  const Scalar v_side = wheel_centre_speed * math::sin(alpha);
  if (circumferential_speed > v_heading && circumferential_speed > Scalar(0)) {
    return {(circumferential_speed - v_heading) / circumferential_speed, v_side / circumferential_speed};
  }
  if (wheel_centre_speed <= Scalar(0)) {
    return {Scalar(0), Scalar(0)};  // standstill: no slip is defined, and no force is produced
  }
  return {-(v_heading - circumferential_speed) / wheel_centre_speed, math::sin(alpha)};
}

// Resultant slip (20).
template <typename Scalar>
Scalar resultant_slip(const KienckeSlip<Scalar>& slip) {
  return math::sqrt(slip.longitudinal * slip.longitudinal + slip.lateral * slip.lateral);
}

template <typename Scalar>
struct KienckeUtilisation {
  Scalar longitudinal;  // mu_L, signed like s_L: Fx = mu_L Fz
  Scalar lateral;       // mu_S, signed like s_S: Fy = mu_S Fz
};

// Utilisation coefficients (21)-(22): the resultant friction points along the slip vector; k_s is
// Kiencke's lateral weighting factor (1 keeps |(mu_L, mu_S)| = mu_res).
template <typename Scalar>
KienckeUtilisation<Scalar> kiencke_utilisation(const BurckhardtRoad<Scalar>& road,
                                               const KienckeSlip<Scalar>& slip, Scalar speed,
                                               Scalar k_s = Scalar(1)) {
  const Scalar s_res = resultant_slip(slip);
  if (s_res <= Scalar(0)) {
    return {Scalar(0), Scalar(0)};
  }
  const Scalar mu_per_slip = resultant_mu(road, s_res, speed) / s_res;
  return {mu_per_slip * slip.longitudinal, k_s * mu_per_slip * slip.lateral};
}

// A road of the typical set together with its static-curve peak, computed once when it is added.
template <typename Scalar>
struct TypicalRoad {
  BurckhardtRoad<Scalar> road;
  CurvePeak<Scalar> peak;
};

// The typical roads the estimator compares against, in descending order of peak mu. Fixed capacity
// (all seven Burckhardt surfaces); the peaks are those of the static curve, because road classes are
// speed independent.
template <typename Scalar>
class TypicalRoadSet {
 public:
  static constexpr std::size_t kCapacity = 7;

  // The six roads of the paper (docs/method.md 1.3 [RECON]): every surface except dry cobblestone.
  static TypicalRoadSet standard() {
    TypicalRoadSet set;
    for (const RoadId id : {RoadId::kDryAsphalt, RoadId::kDryConcrete, RoadId::kWetAsphalt,
                            RoadId::kWetCobblestone, RoadId::kSnow, RoadId::kIce}) {
      static_cast<void>(set.add(burckhardt_road<Scalar>(id)));  // distinct ids, at most kCapacity
    }
    return set;
  }

  // Inserts at its place in peak order. Refused (false) when the set is full or already holds the id.
  [[nodiscard]] bool add(const BurckhardtRoad<Scalar>& road) {
    if (size_ == kCapacity || find(road.id) != size_) {
      return false;
    }
    const TypicalRoad<Scalar> entry{road, curve_peak(road)};
    std::size_t slot = size_;
    while (slot > 0 && roads_[slot - 1].peak.mu < entry.peak.mu) {
      roads_[slot] = roads_[slot - 1];
      --slot;
    }
    roads_[slot] = entry;
    ++size_;
    return true;
  }

  std::size_t size() const { return size_; }
  bool empty() const { return size_ == 0; }
  const TypicalRoad<Scalar>& operator[](std::size_t index) const { return roads_[index]; }

  // Index of the road with this id, or size() when absent.
  std::size_t find(RoadId id) const {
    for (std::size_t i = 0; i < size_; ++i) {
      if (roads_[i].road.id == id) {
        return i;
      }
    }
    return size_;
  }

  // Index of the road whose peak mu is closest to mu_peak (the first on a tie). Requires !empty().
  std::size_t nearest(Scalar mu_peak) const {
    std::size_t best = 0;
    for (std::size_t i = 1; i < size_; ++i) {
      if (math::abs(roads_[i].peak.mu - mu_peak) < math::abs(roads_[best].peak.mu - mu_peak)) {
        best = i;
      }
    }
    return best;
  }

 private:
  std::array<TypicalRoad<Scalar>, kCapacity> roads_{};
  std::size_t size_ = 0;
};

}  // namespace mu::est
