// Names of the GW enums and the validity checks of GromovOptions / EntropicGromovOptions
// (gwot/gromov.hpp).
#include <string>

#include "gwot/gromov.hpp"
#include "option_rules.hpp"
#include "validate.hpp"

namespace gwot {

bool GromovOptions::is_valid(std::string* why) const {
  return detail::option_at_least(why, "max_iter", max_iter, 1) &&
         detail::option_finite_nonnegative(why, "tol_rel", tol_rel) &&
         detail::option_finite_nonnegative(why, "tol_abs", tol_abs) &&
         detail::option_finite_nonnegative(why, "mass_tol", mass_tol) &&
         detail::option_nested(why, "emd", emd);
}

void GromovOptions::validate() const { detail::validate_options("GromovOptions", *this); }

bool EntropicGromovOptions::is_valid(std::string* why) const {
  return detail::option_at_least(why, "max_iter", max_iter, 1) &&
         detail::option_finite_nonnegative(why, "tol", tol) &&
         detail::option_at_least(why, "check_every", check_every, 1) &&
         detail::option_finite_nonnegative(why, "relative_l1_tol", relative_l1_tol, "0 = off") &&
         detail::option_finite_nonnegative(why, "mass_tol", mass_tol) &&
         detail::option_nested(why, "sinkhorn", sinkhorn);
}

void EntropicGromovOptions::validate() const { detail::validate_options("EntropicGromovOptions", *this); }

}  // namespace gwot
