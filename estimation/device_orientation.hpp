// The orientation filter the device pipeline uses: one alias, so the orientation engineer's
// estimation::OrientationFilter replaces the interim filter here and nowhere else.
#pragma once

#include "estimation/interim_orientation_filter.hpp"

namespace hesa::estimation {

using DeviceOrientationFilter = InterimOrientationFilter;
using DeviceOrientationFilterConfig = InterimOrientationFilterConfig;

}  // namespace hesa::estimation
