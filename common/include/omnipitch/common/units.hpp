#pragma once
// Units: metres and radians inside the code; degrees only where a person reads or writes
// them (files, flags, reports), converted with these and nowhere by hand.

#include <cmath>

namespace omnipitch {

inline constexpr double kRadPerDeg = M_PI / 180.0;
inline constexpr double kDegPerRad = 180.0 / M_PI;

}  // namespace omnipitch
