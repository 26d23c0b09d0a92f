#pragma once
// Errors raised on bad input. Every message names the parameter at fault, so that the
// command line can say which option or key to fix (and exit with status 2).
#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>

namespace addedmass::core {

class InvalidParameter : public std::invalid_argument {
 public:
  InvalidParameter(std::string parameter, std::string reason)
      : std::invalid_argument(parameter + ": " + reason), parameter_(std::move(parameter)), reason_(std::move(reason)) {}
  const std::string& parameter() const noexcept { return parameter_; }
  const std::string& reason() const noexcept { return reason_; }

 private:
  std::string parameter_;
  std::string reason_;
};

// A request that is well formed but has no answer (a C_AM below the curve's minimum).
class NoSolution : public std::domain_error {
 public:
  using std::domain_error::domain_error;
};

// Throws InvalidParameter unless value is finite and > 0.
void require_positive_finite(double value, std::string_view parameter);
// Throws InvalidParameter unless value is finite and >= 0.
void require_nonnegative_finite(double value, std::string_view parameter);
// Throws InvalidParameter unless dimension is 2 or 3.
void require_dimension(int dimension, std::string_view parameter = "dim");

// Throws InvalidParameter naming the file (and what it was meant to be) unless it exists,
// is a regular file (not a directory, a socket ...) and can be opened for reading.
void require_readable_file(const std::filesystem::path& file, std::string_view what);
// The whole text of an input file, after require_readable_file.
std::string read_input_file(const std::filesystem::path& file, std::string_view what);

}  // namespace addedmass::core
