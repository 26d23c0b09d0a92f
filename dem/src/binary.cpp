#include "addedmass/dem/binary.hpp"

#include <fstream>
#include <iterator>

#include "addedmass/theory/error.hpp"

namespace addedmass::dem {

std::uint64_t fnv1a(const unsigned char* data, std::size_t size, std::uint64_t hash) {
  for (std::size_t i = 0; i < size; ++i) {
    hash ^= data[i];
    hash *= 0x100000001b3ULL;
  }
  return hash;
}

BinaryWriter::BinaryWriter(const char (&magic)[8], std::uint32_t version) {
  bytes_.append(magic, 8);
  put(version);
}

void BinaryWriter::put_vector(const std::vector<double>& v) {
  put(static_cast<std::uint64_t>(v.size()));
  bytes_.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(double));
}

void BinaryWriter::put_string(const std::string& s) {
  put(static_cast<std::uint64_t>(s.size()));
  bytes_.append(s);
}

std::string BinaryWriter::finish() const {
  std::string out = bytes_;
  const std::uint64_t sum = fnv1a(reinterpret_cast<const unsigned char*>(bytes_.data()), bytes_.size());
  out.append(reinterpret_cast<const char*>(&sum), sizeof(sum));
  return out;
}

BinaryReader::BinaryReader(const std::filesystem::path& file, const char (&magic)[8], std::uint32_t oldest, std::uint32_t newest)
    : name_(file.string()) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw theory::InvalidParameter(name_, "cannot open");
  bytes_.assign(std::istreambuf_iterator<char>(in), {});
  if (bytes_.size() < 8 + 4 + 8) throw theory::InvalidParameter(name_, "truncated: too short to be an addedmass file");
  if (std::memcmp(bytes_.data(), magic, 8) != 0)
    throw theory::InvalidParameter(name_, "not a file of this kind (expected " + std::string(magic, 7) + ")");
  end_ = bytes_.size() - 8;
  std::uint64_t stored;
  std::memcpy(&stored, bytes_.data() + end_, 8);
  at_ = 8;
  const auto found = get<std::uint32_t>();
  if (found < oldest || found > newest)
    throw theory::InvalidParameter(name_, "format version " + std::to_string(found) + ", this build reads version " +
                                              (oldest == newest ? std::to_string(newest)
                                                                : std::to_string(oldest) + " to " + std::to_string(newest)));
  version_ = found;
  if (fnv1a(bytes_.data(), end_) != stored)
    throw theory::InvalidParameter(name_, "checksum mismatch: the file is truncated or corrupted");
}

void BinaryReader::need(std::size_t n) const {
  if (at_ + n > end_) throw theory::InvalidParameter(name_, "truncated: the payload ends early");
}

std::vector<double> BinaryReader::get_vector() {
  const auto n = get<std::uint64_t>();
  if (n > (end_ - at_) / sizeof(double)) throw theory::InvalidParameter(name_, "truncated: a vector runs past the end");
  std::vector<double> v(n);
  // An empty vector's data() may be null, which memcpy must not be given (found by fuzzing).
  if (n > 0) std::memcpy(v.data(), bytes_.data() + at_, n * sizeof(double));
  at_ += n * sizeof(double);
  return v;
}

std::string BinaryReader::get_string() {
  const auto n = get<std::uint64_t>();
  if (n > end_ - at_) throw theory::InvalidParameter(name_, "truncated: a string runs past the end");
  std::string s(bytes_.begin() + static_cast<std::ptrdiff_t>(at_), bytes_.begin() + static_cast<std::ptrdiff_t>(at_ + n));
  at_ += n;
  return s;
}

void BinaryReader::expect_end() const {
  if (at_ != end_) throw theory::InvalidParameter(name_, "unexpected bytes after the payload");
}

namespace {
constexpr std::string_view kSealPrefix = "# addedmass-seal 1 fnv1a64 ";

std::string hex16(std::uint64_t v) {
  static const char* digits = "0123456789abcdef";
  std::string out(16, '0');
  for (int i = 15; i >= 0; --i, v >>= 4) out[static_cast<std::size_t>(i)] = digits[v & 15];
  return out;
}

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
    throw theory::InvalidParameter(file, "sealed by another format version: " + std::string(last));
  if (last.substr(0, kSealPrefix.size()) != kSealPrefix)
    throw theory::InvalidParameter(file, "no seal on its last line: the record is truncated, or was not written whole by addedmass");
  const std::string body = text.substr(0, line);
  if (std::string(last.substr(kSealPrefix.size())) != hex16(checksum(body)))
    throw theory::InvalidParameter(file, "checksum mismatch: the record is corrupted or was edited");
  return body;
}

std::string text_checksum(std::string_view text) { return "fnv1a64:" + hex16(checksum(text)); }

}  // namespace addedmass::dem
