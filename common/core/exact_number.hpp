#pragma once
// The one text form of a double that must read back exactly (genome files,
// optimiser parameters, model overrides, CSV, diagnostics naming a value):
// the shortest digits that round-trip, fixed or scientific, whichever is
// shorter ("20", "0.25", "2.5e-05"); "nan", "inf", "-inf".
#include <string>

namespace strider {

std::string exact_number(double v);

}  // namespace strider
