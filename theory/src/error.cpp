#include "addedmass/theory/error.hpp"

#include <cmath>
#include <fstream>
#include <sstream>

namespace addedmass::theory {
namespace {
std::string describe(double value) {
  std::ostringstream out;
  out.precision(17);
  out << value;
  return out.str();
}
}  // namespace

void require_positive_finite(double value, std::string_view parameter) {
  if (!std::isfinite(value) || value <= 0.0)
    throw InvalidParameter(std::string(parameter),
                           "must be a finite number > 0, got " + describe(value));
}

void require_nonnegative_finite(double value, std::string_view parameter) {
  if (!std::isfinite(value) || value < 0.0)
    throw InvalidParameter(std::string(parameter),
                           "must be a finite number >= 0, got " + describe(value));
}

std::string read_input_file(const std::filesystem::path& file, std::string_view what) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InvalidParameter(file.string(), "cannot open the " + std::string(what));
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw InvalidParameter(file.string(), "cannot read the " + std::string(what));
  return text.str();
}

void require_dimension(int dimension, std::string_view parameter) {
  if (dimension != 2 && dimension != 3)
    throw InvalidParameter(std::string(parameter),
                           "must be 2 (cylinder) or 3 (sphere), got " + std::to_string(dimension));
}

}  // namespace addedmass::theory
