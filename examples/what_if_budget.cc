// What-if budgeting through isu's C++ API: the gyrocompass azimuth error of orientation case 1 at
// latitude 45 deg, for the source's Chart 6-10 instrument with its gyro-bias one-sigma swept.
// The gyrocompass azimuth is set by the east gyro (bias and unbalance), so the one-sigma grows as
// the root sum of squares of the bias term, bias / (Omega cos(latitude)), and the rest.
#include <cmath>
#include <cstdio>
#include <string>

#include <isu/budget.h>


int main() {
  using namespace isu;
  for (const char* bias : {"0.01 deg/h", "0.1 deg/h", "1 deg/h"}) {
    BudgetRequest request;  // Chart 6-10 spec, latitude 45 deg, g and earth rate of the source
    apply_override(request.spec, std::string("gyro.bias=") + bias);
    const BudgetResult r = run_budget_case(request, nominal_case(1, request.earth.latitude_rad), Method::kGyrocompass);
    const double closed_form = parse_quantity(bias, dim::kAngularRate, "bias", "0.1 deg/h") /
                               (request.earth.earth_rate_rad_s * std::cos(request.earth.latitude_rad));
    std::printf("gyro bias %-10s gyrocompass case1: up %8.2f east %9.2f north %9.2f arcsec (one-sigma); bias alone %9.2f arcsec\n",
                bias, r.one_sigma.cone.up / unit::kArcsec, r.one_sigma.cone.east / unit::kArcsec,
                r.one_sigma.cone.north / unit::kArcsec, closed_form / unit::kArcsec);
  }
  return 0;
}
