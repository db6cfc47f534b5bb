#pragma once
// Published Magic Formula coefficient sets for the plant's cars other than the C-class (cars.hpp), so that
// the estimator, which keeps its own 205/60R15 set (estimator/magic_formula.hpp), meets tyres it was not
// built on. Both are PAC2002 (MF 5.2) property files, whose pure and combined force equations are those of
// est::MagicFormula2006; the mapping onto est::Mf2006Coefficients:
//   * camber terms (PDX3, PDY3, PEY4, PKY3, PHY3, PVY3, PVY4, RVY3) are dropped, as for the 205/60R15
//     set: the plant runs at zero camber;
//   * PKY4 is 2, the constant MF 5.2 writes in K_y = PKY1 Fz0 sin(2 atan(Fz / (PKY2 Fz0)));
//   * coefficients a file does not list are 0 and scaling factors not listed are 1, as MF defines;
//   * relaxation (PTX*, PTY*), aligning, overturning and rolling-resistance coefficients have no field:
//     the plant's force law does not use them.

#include "estimator/magic_formula.hpp"

namespace mu::sim {

// 185/80 R14 at 1.9 bar, FNOMIN 3800 N: Project Chrono, data/vehicle/VW_microbus/json/mf_185_80R14.tir
// (PAC2002, USE_MODE 4). Peaks at the nominal load mu_x 1.09, mu_y 0.94.
est::Mf2006Coefficients<double> pac2002_185_80r14();

// 265/70 R18 115, FNOMIN 4000 N with LFZO 1.760869565 (nominal load 7043 N): Project Chrono,
// data/vehicle/Nissan_Patrol/json/suv_Pac02Tire.tir (PAC2002, USE_MODE 4). Peaks at the nominal load
// mu_x 1.14, mu_y 1.01. Its combined-slip reduction is weak (RBX1 6.0, RBY1 6.2): under ABS braking in a
// bend the resultant force reaches about 1.2 times the ellipse of the pure peaks (the 205/60R15 and
// 185/80R14 sets about 1.04), a model error the estimator meets on this car.
est::Mf2006Coefficients<double> pac2002_265_70r18();

}  // namespace mu::sim
