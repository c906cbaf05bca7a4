#pragma once
/// \file
/// \brief isu's whole public API: the error budget and covariance-propagation analyzer for the
/// laboratory calibration and alignment of strapdown inertial sensing units.
///
/// One header per part; link isu::isu (find_package(isu)). Everything else installed under
/// isu/internal/ is the parts' own and may change in any release.
#include "isu/allocate.h"
#include "isu/budget.h"
#include "isu/calibration.h"
#include "isu/caltime.h"
#include "isu/errors.h"
#include "isu/imu_log.h"
#include "isu/instrument.h"
#include "isu/navigate.h"
#include "isu/simulate.h"
#include "isu/verify.h"
