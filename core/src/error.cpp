#include "addedmass/core/error.hpp"

#include <cmath>
#include <fstream>
#include <sstream>

#include "addedmass/core/format.hpp"

namespace addedmass::core {

void require_positive_finite(double value, std::string_view parameter) {
  if (!std::isfinite(value) || value <= 0.0)
    throw InvalidParameter(std::string(parameter), "must be a finite number > 0, got " + shortest(value));
}

void require_nonnegative_finite(double value, std::string_view parameter) {
  if (!std::isfinite(value) || value < 0.0)
    throw InvalidParameter(std::string(parameter), "must be a finite number >= 0, got " + shortest(value));
}

void require_dimension(int dimension, std::string_view parameter) {
  if (dimension != 2 && dimension != 3)
    throw InvalidParameter(std::string(parameter), "must be 2 (cylinder) or 3 (sphere), got " + std::to_string(dimension));
}

void require_readable_file(const std::filesystem::path& file, std::string_view what) {
  std::error_code ec;
  const auto status = std::filesystem::status(file, ec);
  if (ec || !std::filesystem::exists(status)) throw InvalidParameter(file.string(), "no such " + std::string(what));
  if (std::filesystem::is_directory(status))
    throw InvalidParameter(file.string(), "is a directory, not a " + std::string(what));
  if (!std::filesystem::is_regular_file(status))
    throw InvalidParameter(file.string(), "is not a regular file, so not a " + std::string(what));
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InvalidParameter(file.string(), "cannot open the " + std::string(what) + " for reading");
}

std::string read_input_file(const std::filesystem::path& file, std::string_view what) {
  require_readable_file(file, what);
  std::ifstream in(file, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw InvalidParameter(file.string(), "cannot read the " + std::string(what));
  return text.str();
}

}  // namespace addedmass::core
