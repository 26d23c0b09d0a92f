// The scene parser: TOML text to a validated scene, and back to text that parses to the
// same scene.
#include <string>

#include "addedmass/model/scene.hpp"
#include "fuzz_common.hpp"

#ifndef ADDEDMASS_FUZZ_ENTRY
#define ADDEDMASS_FUZZ_ENTRY LLVMFuzzerTestOneInput
#endif
extern "C" int ADDEDMASS_FUZZ_ENTRY(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  addedmass::fuzz::expect_result_or_invalid_parameter([&] {
    const auto scene = addedmass::model::parse_scene(text, "fuzz");
    // What parses must round-trip through its own text.
    const std::string again = addedmass::model::format_scene(scene);
    if (addedmass::model::format_scene(addedmass::model::parse_scene(again, "again")) != again) std::abort();
    (void)addedmass::model::derive(scene);
  });
  return 0;
}
