// Numbers for programs and the names of enumerations: what every module's files rely on.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <sstream>
#include <string>

#include "addedmass/core/enum_names.hpp"
#include "addedmass/core/error.hpp"
#include "addedmass/core/format.hpp"

namespace {
namespace core = addedmass::core;

TEST(ShortestNumbers, EveryDoubleOnTheStreamReadsBackExactlyInTheFewestDigits) {
  const double values[] = {0.1, 1.0 / 3.0, 2.0 / 3.0 * 1e-300, 6.02214076e23, -0.0, 4.9e-324, 125.0, 1e22};
  std::ostringstream out;
  out << core::shortest_numbers;
  for (double v : values) out << v << ",";
  out << 7L << "," << 3 << "\n";
  std::istringstream in(out.str());
  for (double v : values) {
    double back = 0;
    char comma = 0;
    ASSERT_TRUE(in >> back >> comma);
    EXPECT_EQ(back, v);
    EXPECT_EQ(std::signbit(back), std::signbit(v));
  }
  // The fewest digits: 0.1 is "0.1", not 0.10000000000000001; integers are left as they are.
  EXPECT_EQ(out.str().substr(0, 4), "0.1,");
  EXPECT_NE(out.str().find(",7,3\n"), std::string::npos);
}

TEST(ShortestNumbers, NonFiniteValuesAreWrittenAsGnuplotReadsThem) {
  std::ostringstream out;
  out << core::shortest_numbers << std::numeric_limits<double>::infinity() << " " << -std::numeric_limits<double>::infinity() << " "
      << std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(out.str(), "inf -inf nan");
}

enum class Colour { red, green, blue };
constexpr core::EnumNames<Colour, 3> kColours{"colour", {{{Colour::red, "red"}, {Colour::green, "green"}, {Colour::blue, "blue"}}}};

TEST(EnumNames, EveryValueReadsBackFromItsName) {
  for (const auto& n : kColours.all()) EXPECT_EQ(kColours.parse(kColours.name(n.value)), n.value);
  EXPECT_EQ(kColours.name(Colour::green), "green");
  EXPECT_EQ(kColours.choices(), "red, green, blue");
}

TEST(EnumNames, AnUnknownNameIsRefusedNamingTheParameterAndTheChoices) {
  try {
    kColours.parse("Red");
    FAIL() << "a name of another case was accepted";
  } catch (const core::InvalidParameter& e) {
    EXPECT_EQ(e.parameter(), "colour");
    EXPECT_NE(std::string(e.what()).find("red, green, blue"), std::string::npos) << e.what();
  }
}

}  // namespace
