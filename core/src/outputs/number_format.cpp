#include "outputs/number_format.hpp"

#include <cmath>
#include <cstdio>

namespace wisp {
namespace {

// printf spells non-finite values differently across libcs ("nan", "-nan", "NaN"); we don't.
bool non_finite_text(double value, std::string& text) {
  if (std::isnan(value)) {
    text = "nan";
    return true;
  }
  if (std::isinf(value)) {
    text = value > 0 ? "inf" : "-inf";
    return true;
  }
  return false;
}

std::string print(const char* format, int digits, double value) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, format, digits, value);
  return buffer;
}

}  // namespace

std::string format_fixed(double value, int decimals) {
  std::string text;
  if (non_finite_text(value, text)) return text;
  text = print("%.*f", decimals, value);
  // "-0.00" would make two equal plots differ by the sign of a rounding residue.
  if (text.find_first_not_of("-0.") == std::string::npos && text[0] == '-') text.erase(0, 1);
  return text;
}

std::string format_general(double value, int significant) {
  std::string text;
  if (non_finite_text(value, text)) return text;
  if (value == 0) return "0";  // also folds -0
  return print("%.*g", significant, value);
}

}  // namespace wisp
