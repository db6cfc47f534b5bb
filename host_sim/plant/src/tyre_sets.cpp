#include "plant/tyre_sets.hpp"

namespace mu::sim {

namespace {

// MF 5.2 fixes the exponent of the cornering-stiffness sine at 2 (MF 6.1 made it PKY4).
constexpr double kMf52CorneringExponent = 2.0;

}  // namespace

est::Mf2006Coefficients<double> pac2002_185_80r14() {
  est::Mf2006Coefficients<double> c;
  c.fnomin = 3800.0;
  // The file's UNLOADED_RADIUS; the size itself gives 0.326 m. The force law does not use it, the car's
  // rolling radius follows the size (cars.cpp).
  c.unloaded_radius = 0.376;

  c.pcx1 = 1.5587;
  c.pdx1 = 1.09;
  c.pdx2 = -0.079328;
  c.pex1 = 0.27403;
  c.pex2 = 0.10232;
  c.pex3 = 0.074903;
  c.pex4 = -0.00026944;
  c.pkx1 = 19.733;
  c.pkx2 = 0.093405;
  c.pkx3 = 0.12433;
  c.phx1 = -0.001779;
  c.phx2 = 0.00021808;
  c.pvx1 = -9.9052e-6;
  c.pvx2 = -2.8568e-5;

  c.pcy1 = 1.4675;
  c.pdy1 = 0.94002;
  c.pdy2 = -0.17669;
  c.pey1 = 0.0040023;
  c.pey2 = 0.00085719;
  c.pey3 = 41.465;
  c.pky1 = -12.536;
  c.pky2 = 1.3856;
  c.pky4 = kMf52CorneringExponent;
  c.phy1 = 0.0024749;
  c.phy2 = 0.0037538;
  c.pvy1 = 0.031255;
  c.pvy2 = -0.0017359;

  c.rbx1 = 14.927;
  c.rbx2 = -10.534;
  c.rcx1 = 1.1288;
  c.rex1 = 0.62334;
  c.rex2 = -0.0039079;
  c.rhx1 = 0.001683;
  c.rby1 = 5.5228;
  c.rby2 = 2.7966;
  c.rby3 = 0.08688;
  c.rcy1 = 1.0783;
  c.rey1 = 0.055543;
  c.rey2 = -0.0022958;
  c.rhy1 = -0.0027141;
  c.rhy2 = -0.00098972;
  c.rvy1 = 0.0076305;
  c.rvy2 = -0.09933;
  c.rvy4 = -9.6324e-5;
  c.rvy5 = 1.9;
  c.rvy6 = 0.0;
  return c;
}

est::Mf2006Coefficients<double> pac2002_265_70r18() {
  est::Mf2006Coefficients<double> c;
  c.fnomin = 4000.0;
  c.unloaded_radius = 0.409;
  c.lfzo = 1.760869565;

  c.pcx1 = 1.839;
  c.pdx1 = 1.1387;
  c.pdx2 = -0.11999;
  c.pex1 = 0.62727;
  c.pex2 = -0.12336;
  c.pex3 = -0.03448;
  c.pex4 = -1.5066e-5;
  c.pkx1 = 18.886;
  c.pkx2 = -3.988;
  c.pkx3 = 0.21542;
  c.phx1 = -0.00033912;
  c.phx2 = -8.5877e-6;
  c.pvx1 = -4.638e-6;
  c.pvx2 = 1.9874e-5;

  c.pcy1 = 1.3223;
  c.pdy1 = 1.0141;
  c.pdy2 = -0.12274;
  c.pey1 = -0.63772;
  c.pey2 = -0.050782;
  c.pey3 = -0.27333;
  c.pky1 = -19.797;
  c.pky2 = 1.7999;
  c.pky4 = kMf52CorneringExponent;
  c.phy1 = 0.0011453;
  c.phy2 = -6.6688e-5;
  c.pvy1 = 0.031305;
  c.pvy2 = -0.0085749;

  c.rbx1 = 5.9945;
  c.rbx2 = -8.2609;
  c.rcx1 = 1.07816;
  c.rex1 = 1.644;
  c.rex2 = -0.0064359;
  c.rhx1 = 0.008847;
  c.rby1 = 6.2238;
  c.rby2 = 3.0734;
  c.rby3 = 0.016076;
  c.rcy1 = 1.0051;
  c.rey1 = 0.019749;
  c.rey2 = -0.0020691;
  c.rhy1 = -0.0010319;
  c.rhy2 = 7.4123e-6;
  c.rvy1 = 0.02962;
  c.rvy2 = -0.011053;
  c.rvy4 = 11.842;
  c.rvy5 = 1.9;
  c.rvy6 = 0.0;
  return c;
}

}  // namespace mu::sim
