#pragma once
// The source's reduced-equation method (Section 2.1.1): environments chosen so that each
// instrument senses only a few constants, and no solution needs more than a 2x2 inversion.
// For a plan with each body axis up and down both static and turning about the vertical
// (e.g. cases/plans/small-bias-scale-misalignment.json) and the source's mounting:
//   gyro k:  static pair        (p+ + p-) dtheta / 2     = R / (1 + sf)
//            turning pair       (p+ - p-) dtheta / 2     = (w_T + W sin(phi)) / (1 + sf)     -> sf, R
//            spin axis up/down, turning: (p+ - p-) dtheta (1 + sf) / 2 = (w_T + W sin(phi)) (G.S)
//            output axis likewise for (G.O)
//   accelerometer k: input axis up/down, static: (m+ - m-)/2 = D1 (1 + sf) g, (m+ + m-)/2 = -D1 (1 + sf) D0
//            cross axis up/down: (m+ - m-)/2 = D1 (1 + sf) g (A.C)
// (p pulse rates, m string-difference rates). Terms the method does not estimate are taken as
// zero; it is a second estimator to compare with the full solve.
#include <Eigen/Core>

#include "calibration/calibration_data.h"

namespace isu {

struct ReducedEstimates {
  Eigen::VectorXd estimate;       // display units, flat order (zero where not estimated)
  std::vector<bool> estimated;    // which coefficients the method gives
};

// Throws GeometryError saying which positions the plan lacks, or that the mounting is not the
// source's.
ReducedEstimates reduced_equation_estimates(const CalibrationReadings& readings);

}  // namespace isu
