#pragma once
// Locale-free, fixed-precision number text for the output files. Every writer formats through
// these so the same run always produces the same bytes, and NaN/infinity read back everywhere.
#include <string>

namespace wisp {

/// `decimals` digits after the point ("%.*f"); "nan", "inf", "-inf" for non-finite values.
std::string format_fixed(double value, int decimals);
/// `significant` significant digits ("%.*g"); "nan", "inf", "-inf" for non-finite values.
std::string format_general(double value, int significant = 10);

}  // namespace wisp
