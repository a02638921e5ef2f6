#pragma once
// The checks of the suite, one file each (check_<name>.cpp); registry.cpp lists them.
#include "fingerbench/validate/check.hpp"

namespace fingerbench::validate {

CheckResult check_coulomb(const CheckContext& c);
CheckResult check_graspable(const CheckContext& c);
CheckResult check_grip_monotone(const CheckContext& c);
CheckResult check_perfect_planner(const CheckContext& c);
CheckResult check_error_dose(const CheckContext& c);
CheckResult check_rate_stability(const CheckContext& c);
CheckResult check_paper_outcomes(const CheckContext& c);
CheckResult check_paper_magnitudes(const CheckContext& c);
CheckResult check_learned_scaling(const CheckContext& c);
CheckResult check_determinism(const CheckContext& c);

}  // namespace fingerbench::validate
