// core: the seals on text records.
#include <gtest/gtest.h>

#include <string>

#include "addedmass/core/checksum.hpp"
#include "addedmass/core/error.hpp"

namespace {
// Seals on text records: what is sealed comes back whole; texts too short to hold a seal
// (one newline once made the reader read past its end: found by fuzzing) are refused.
TEST(Seal, SealedTextRoundTripsAndShortTextsAreRefused) {
  const std::string text = "# a record\ntime_s,x_m\n1,2\n";
  EXPECT_EQ(addedmass::core::unseal_text(addedmass::core::seal_text(text), "f"), text);
  for (const std::string bad : {"", "\n", "\n\n", "x", "# addedmass-seal 1 fnv1a64 ", "# addedmass-seal 1 fnv1a64 0000000000000000\n"})
    EXPECT_THROW(addedmass::core::unseal_text(bad, "f"), addedmass::core::InvalidParameter) << bad;
}
}  // namespace
