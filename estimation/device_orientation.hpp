// The orientation filter the device pipeline uses: one alias, so the filter can be swapped here
// and nowhere else.
#pragma once

#include "estimation/orientation_filter.hpp"

namespace hesa::estimation {

using DeviceOrientationFilter = OrientationFilter;
using DeviceOrientationFilterConfig = OrientationFilterConfig;

}  // namespace hesa::estimation
