#pragma once
// Checksums and seals: what tells a whole file from a truncated or edited one.
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

namespace addedmass::core {

// 64-bit FNV-1a (Fowler, Noll and Vo; offset basis and prime are the published 64-bit ones).
std::uint64_t fnv1a(const unsigned char* data, std::size_t size, std::uint64_t hash = 0xcbf29ce484222325ULL);

// The text records a run writes (forces.csv, field.csv) end with a seal, the checksum of
// every byte before it:  "# addedmass-seal 1 fnv1a64 <16 hex digits>".  A truncated or
// edited record then no longer matches. summary.json carries the same checksum of its
// dump(2) without it, as the member "seal" (text_checksum).
std::string seal_text(std::string text);
// The text without its seal. Throws InvalidParameter naming the file if the seal is
// missing, of another version or does not match.
std::string unseal_text(const std::string& text, const std::string& file);
// "fnv1a64:<16 hex digits>" of a text.
std::string text_checksum(std::string_view text);
// A 64-bit hash as 16 lower-case hex digits (cache keys, prefix keys).
std::string hex16(std::uint64_t value);

}  // namespace addedmass::core
