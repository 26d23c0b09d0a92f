#pragma once
// Numbers for people and numbers for programs.
//
// People get a measured value to the digits its error supports (the error to two
// significant digits, the value to the same decimal place) and other quantities to four
// significant digits. Files that programs read back (scene.toml, LAMMPS decks) get the
// shortest text that reads back to the same double; JSON keeps full precision anyway.
#include <ostream>
#include <string>
#include <string_view>

namespace addedmass::core {

// The shortest decimal text that parses back to exactly `value` ("0.2", "1e-320", "inf").
std::string shortest(double value);

// A stream manipulator: every double written to the stream from here on is its shortest()
// text (a locale whose number formatting is shortest's). What the figures' CSVs use:
//   csv << core::shortest_numbers << 0.1 << "," << 1.0 / 3;   // "0.1,0.3333333333333333"
std::ostream& shortest_numbers(std::ostream& out);

// `value` to `digits` significant digits, without trailing zeros' noise in the exponent:
// "3.300", "1.234e+05", "6.070e-08".
std::string significant(double value, int digits = 4);

// A value with its standard error, the error to two significant digits and the value to
// the same decimal place: "3.300 +- 0.077", "(6.07 +- 0.12)e-08". A zero, negative or
// non-finite error gives the value to four significant digits and the error as it is.
std::string with_error(double value, double error);

// significant(value) followed by a space and the unit ("8.300 m/s^2").
std::string quantity(double value, std::string_view unit, int digits = 4);

}  // namespace addedmass::core
