// The tabulated-field reader: TOML text to a table the quadrature can integrate.
#include <string>

#include "addedmass/theory/velocity_field.hpp"
#include "fuzz_common.hpp"

#ifndef ADDEDMASS_FUZZ_ENTRY
#define ADDEDMASS_FUZZ_ENTRY LLVMFuzzerTestOneInput
#endif
extern "C" int ADDEDMASS_FUZZ_ENTRY(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  addedmass::fuzz::expect_result_or_invalid_parameter([&] {
    auto table = addedmass::theory::parse_field_table(text, "fuzz");
    const auto back = addedmass::theory::format_field_table(table);
    (void)addedmass::theory::parse_field_table(back, "again");
    (void)addedmass::theory::make_tabulated_field(std::move(table));
  });
  return 0;
}
