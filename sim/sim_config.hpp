// The generator's scalar settings as a config schema section (suggested section: `sim`), so
// `hesa sim` and `hesa generate --config` can take them from the device file. Per-axis tables
// (Table 2.9 / 2.11 / 2.2) stay code defaults.
#pragma once

#include "common/schema.hpp"
#include "sim/generator.hpp"

namespace hesa::sim {

void describe(schema::Section& s, GeneratorConfig& c);

}  // namespace hesa::sim
