#pragma once
// Errors raised on bad input. Every message names the parameter at fault, so that the
// command line can say which option or key to fix.
#include <stdexcept>
#include <string>
#include <string_view>

namespace addedmass::theory {

class InvalidParameter : public std::invalid_argument {
 public:
  InvalidParameter(std::string parameter, const std::string& reason)
      : std::invalid_argument(parameter + ": " + reason), parameter_(std::move(parameter)) {}
  const std::string& parameter() const noexcept { return parameter_; }

 private:
  std::string parameter_;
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

}  // namespace addedmass::theory
