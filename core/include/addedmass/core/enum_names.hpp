#pragma once
// The one table of an enumeration's names: what a command line, a scene or a JSON file
// calls each value, read back and written out from the same pairs.
#include <array>
#include <cstddef>
#include <string>
#include <string_view>

#include "addedmass/core/error.hpp"

namespace addedmass::core {

template <class E>
struct EnumName {
  E value;
  std::string_view name;
};

template <class E, std::size_t N>
class EnumNames {
 public:
  // `parameter`: what a wrong name is reported as (InvalidParameter's parameter).
  constexpr EnumNames(std::string_view parameter, std::array<EnumName<E>, N> names) : parameter_(parameter), names_(names) {}

  std::string_view name(E value) const {
    for (const auto& n : names_)
      if (n.value == value) return n.name;
    return "?";
  }
  // Throws InvalidParameter(parameter) naming the choices.
  E parse(std::string_view text) const {
    for (const auto& n : names_)
      if (n.name == text) return n.value;
    throw InvalidParameter(std::string(parameter_), "must be one of " + choices() + "; got \"" + std::string(text) + "\"");
  }
  // "a, b, c"
  std::string choices() const {
    std::string out;
    for (const auto& n : names_) out += (out.empty() ? "" : ", ") + std::string(n.name);
    return out;
  }
  const std::array<EnumName<E>, N>& all() const { return names_; }

 private:
  std::string_view parameter_;
  std::array<EnumName<E>, N> names_;
};

}  // namespace addedmass::core
