#include "addedmass/core/checksum.hpp"

#include "addedmass/core/error.hpp"

namespace addedmass::core {

std::uint64_t fnv1a(const unsigned char* data, std::size_t size, std::uint64_t hash) {
  for (std::size_t i = 0; i < size; ++i) {
    hash ^= data[i];
    hash *= 0x100000001b3ULL;
  }
  return hash;
}

std::string hex16(std::uint64_t v) {
  static const char* digits = "0123456789abcdef";
  std::string out(16, '0');
  for (int i = 15; i >= 0; --i, v >>= 4) out[static_cast<std::size_t>(i)] = digits[v & 15];
  return out;
}

namespace {
constexpr std::string_view kSealPrefix = "# addedmass-seal 1 fnv1a64 ";

std::uint64_t checksum(std::string_view text) { return fnv1a(reinterpret_cast<const unsigned char*>(text.data()), text.size()); }
}  // namespace

std::string seal_text(std::string text) {
  if (!text.empty() && text.back() != '\n') text += '\n';
  const std::string seal = std::string(kSealPrefix) + hex16(checksum(text)) + "\n";
  return text + seal;
}

std::string unseal_text(const std::string& text, const std::string& file) {
  // The seal is the last line.
  std::size_t end = text.size();
  if (end > 0 && text[end - 1] == '\n') --end;
  // The line's start is never past its end (a text of one newline has an empty last
  // line: found by fuzzing, where end - line once wrapped around).
  std::size_t line = 0;
  if (end > 0) {
    const std::size_t newline = text.rfind('\n', end - 1);
    line = newline == std::string::npos ? 0 : newline + 1;
  }
  const std::string_view last(text.data() + line, end - line);
  if (last.substr(0, 16) == "# addedmass-seal" && last.substr(0, kSealPrefix.size()) != kSealPrefix)
    throw InvalidParameter(file, "sealed by another format version: " + std::string(last));
  if (last.substr(0, kSealPrefix.size()) != kSealPrefix)
    throw InvalidParameter(file, "no seal on its last line: the record is truncated, or was not written whole by addedmass");
  const std::string body = text.substr(0, line);
  if (std::string(last.substr(kSealPrefix.size())) != hex16(checksum(body)))
    throw InvalidParameter(file, "checksum mismatch: the record is corrupted or was edited");
  return body;
}

std::string text_checksum(std::string_view text) { return "fnv1a64:" + hex16(checksum(text)); }

}  // namespace addedmass::core
