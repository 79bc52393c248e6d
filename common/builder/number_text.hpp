#pragma once
// Number formatting for generated model files. Values computed with only
// + - * / and sqrt (IEEE-exact, the same on every machine) are printed the
// shortest way that reads back exactly; values that went through sin, cos,
// atan2 or acos are printed to 12 significant digits, so a last-ulp
// difference between two libm builds does not change the committed file.
#include <string>

namespace strider::builder {

std::string exact_text(double value);
std::string trig_text(double value);

}  // namespace strider::builder
