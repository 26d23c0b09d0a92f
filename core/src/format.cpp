#include "addedmass/core/format.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <locale>
#include <string>

namespace addedmass::core {

std::string shortest(double value) {
  char buffer[64];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  return std::string(buffer, result.ptr);
}

namespace {
// The classic locale's number formatting, but for doubles: shortest().
class ShortestDoubles : public std::num_put<char> {
 protected:
  iter_type do_put(iter_type out, std::ios_base&, char_type, double value) const override {
    const std::string text = shortest(value);
    for (char c : text) *out++ = c;
    return out;
  }
};
}  // namespace

std::ostream& shortest_numbers(std::ostream& out) {
  // The locale owns the facet (its reference count starts at 0).
  static const std::locale locale(std::locale::classic(), new ShortestDoubles);
  out.imbue(locale);
  return out;
}

std::string significant(double value, int digits) {
  if (!std::isfinite(value) || value == 0.0) return value == 0.0 ? "0" : shortest(value);
  if (digits < 1) digits = 1;
  const int exponent = static_cast<int>(std::floor(std::log10(std::fabs(value))));
  char buffer[64];
  if (exponent < -4 || exponent >= digits + 2)
    std::snprintf(buffer, sizeof buffer, "%.*e", digits - 1, value);
  else
    std::snprintf(buffer, sizeof buffer, "%.*f", std::max(0, digits - 1 - exponent), value);
  return buffer;
}

std::string with_error(double value, double error) {
  if (!std::isfinite(value) || !std::isfinite(error) || !(error > 0.0))
    return significant(value) + " +- " + significant(error, 2);
  // The decimal place of the error's second significant digit.
  int place = static_cast<int>(std::floor(std::log10(error))) - 1;
  // Rounding may carry the error to a third digit (0.0996 -> 0.10): one place less then.
  if (std::round(error / std::pow(10.0, place)) >= 100.0) ++place;
  const double magnitude = std::max(std::fabs(value), error);
  const int exponent = static_cast<int>(std::floor(std::log10(magnitude)));
  char buffer[128];
  if (exponent < -3 || exponent > 5) {
    // A common power of ten: "(6.07 +- 0.12)e-08".
    const double scale = std::pow(10.0, exponent);
    const int decimals = std::max(0, exponent - place);
    std::snprintf(buffer, sizeof buffer, "(%.*f +- %.*f)e%+03d", decimals, value / scale, decimals, error / scale, exponent);
  } else {
    const int decimals = std::max(0, -place);
    std::snprintf(buffer, sizeof buffer, "%.*f +- %.*f", decimals, value, decimals, error);
  }
  return buffer;
}

std::string quantity(double value, std::string_view unit, int digits) {
  return significant(value, digits) + " " + std::string(unit);
}

}  // namespace addedmass::core
