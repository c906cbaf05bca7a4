#include "simulate/estimators.h"

#include <vector>
#include <nlohmann/json.hpp>

#include "models/input_error.h"
#include "models/json_fields.h"

namespace isu {
namespace {

struct EstimatorInfo {
  Estimator e;
  const char* code;
  const char* name;
  Method method;
};
constexpr EstimatorInfo kEstimators[] = {
    {Estimator::kA, "A", "simple average (level)", Method::kLevel},
    {Estimator::kB, "B", "posterior-mean estimate of the average components (level)", Method::kLevel},
    {Estimator::kC, "C", "posterior-mean estimate of the instantaneous components (level)", Method::kLevel},
    {Estimator::kCIterative, "C-iterative", "posterior-mean estimate of the instantaneous components, iterative (level)", Method::kLevel},
    {Estimator::kCAsymptotic, "C-asymptotic", "posterior-mean estimate of the instantaneous components, iterative with the asymptotic covariance (level)", Method::kLevel},
    {Estimator::kD, "D", "simple average (gyrocompass)", Method::kGyrocompass},
    {Estimator::kE, "E", "posterior-mean estimate of the average components (gyrocompass)", Method::kGyrocompass},
    {Estimator::kCD, "C+D", "instantaneous gravity (C) with the average earth rate (D) (gyrocompass)", Method::kGyrocompass},
};

const EstimatorInfo& info(Estimator e) {
  for (const auto& i : kEstimators)
    if (i.e == e) return i;
  return kEstimators[0];
}

}  // namespace

std::string estimator_code(Estimator e) { return info(e).code; }
std::string estimator_name(Estimator e) { return info(e).name; }
Method estimator_method(Estimator e) { return info(e).method; }
bool estimator_is_iterative(Estimator e) { return e == Estimator::kCIterative || e == Estimator::kCAsymptotic; }

Estimator parse_estimator(const std::string& s, const std::string& path) {
  std::vector<std::string> codes;
  for (const auto& i : kEstimators) {
    if (s == i.code) return i.e;
    codes.push_back(i.code);
  }
  std::string allowed;
  for (const auto& c : codes) allowed += (allowed.empty() ? "" : ", ") + c;
  const auto d = did_you_mean(s, codes);
  throw InputError(path, "unknown estimator \"" + excerpt(s) + "\"; allowed: " + allowed + (d.empty() ? "" : " (did you mean \"" + excerpt(d) + "\"?)"));
}

}  // namespace isu
