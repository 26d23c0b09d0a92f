// The force-record readers: dem/'s forces.csv and LAMMPS's forces.lammps (bit 0 of the
// first byte chooses), as compare reads them.
#include <string>

#include "addedmass/core/binary.hpp"
#include "addedmass/dem/run.hpp"
#include "addedmass/lammps/deck.hpp"
#include "fuzz_common.hpp"

#ifndef ADDEDMASS_FUZZ_ENTRY
#define ADDEDMASS_FUZZ_ENTRY LLVMFuzzerTestOneInput
#endif
extern "C" int ADDEDMASS_FUZZ_ENTRY(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  std::string text(reinterpret_cast<const char*>(data) + 1, size - 1);
  const bool from_lammps = (data[0] & 1) != 0;
  // dem/'s records carry a seal, which a mutation almost always breaks: for half the
  // inputs (bit 1) the target seals the text, so the parser behind the seal is fuzzed too.
  if (!from_lammps && (data[0] & 2) != 0) text = addedmass::core::seal_text(text);
  const auto file = addedmass::fuzz::scratch(from_lammps ? "forces.lammps" : "forces.csv");
  addedmass::fuzz::write(file, text);
  addedmass::fuzz::expect_result_or_invalid_parameter([&] {
    const auto blocks = from_lammps ? addedmass::lammps::read_force_file(file) : addedmass::model::read_force_blocks(file);
    for (const auto& b : blocks) (void)(b.fx + b.time);
  });
  return 0;
}
