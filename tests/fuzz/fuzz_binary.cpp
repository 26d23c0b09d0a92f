// The bed and checkpoint readers. Their files carry a checksum, which a random mutation
// almost always breaks; so for half the inputs the target seals the mutated payload with
// a valid magic, version and checksum, and the parser behind the checksum is fuzzed too.
// The first byte chooses: bit 0 bed or checkpoint, bit 1 raw or sealed.
#include <cstring>
#include <string>

#include "addedmass/dem/bed.hpp"
#include "addedmass/core/binary.hpp"
#include "addedmass/dem/run.hpp"
#include "fuzz_common.hpp"

#ifndef ADDEDMASS_FUZZ_ENTRY
#define ADDEDMASS_FUZZ_ENTRY LLVMFuzzerTestOneInput
#endif
extern "C" int ADDEDMASS_FUZZ_ENTRY(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const bool checkpoint = (data[0] & 1) != 0, sealed = (data[0] & 2) != 0;
  std::string bytes(reinterpret_cast<const char*>(data) + 1, size - 1);
  if (sealed) {
    // dem/src/bed.cpp and run.cpp: magic, format version, payload, FNV-1a of all before.
    const char* magic = checkpoint ? "AMCKPT0\n" : "AMBED00\n";
    const std::uint32_t version = checkpoint ? 2 : 1;
    std::string sealed_bytes(magic, 8);
    sealed_bytes.append(reinterpret_cast<const char*>(&version), 4);
    sealed_bytes += bytes;
    const std::uint64_t sum = addedmass::core::fnv1a(reinterpret_cast<const unsigned char*>(sealed_bytes.data()), sealed_bytes.size());
    sealed_bytes.append(reinterpret_cast<const char*>(&sum), 8);
    bytes = sealed_bytes;
  }
  const auto file = addedmass::fuzz::scratch(checkpoint ? "checkpoint.bin" : "bed.bed");
  addedmass::fuzz::write(file, bytes);
  addedmass::fuzz::expect_result_or_invalid_parameter([&] {
    if (checkpoint)
      (void)addedmass::dem::read_checkpoint_info(file);
    else
      (void)addedmass::model::load_bed(file).grains.size();
  });
  return 0;
}
