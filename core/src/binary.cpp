#include "addedmass/core/binary.hpp"

#include <fstream>
#include <iterator>

#include "addedmass/core/error.hpp"

namespace addedmass::core {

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
  require_readable_file(file, "file");
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InvalidParameter(name_, "cannot open");
  bytes_.assign(std::istreambuf_iterator<char>(in), {});
  if (bytes_.size() < 8 + 4 + 8) throw InvalidParameter(name_, "truncated: too short to be an addedmass file");
  if (std::memcmp(bytes_.data(), magic, 8) != 0)
    throw InvalidParameter(name_, "not a file of this kind (expected " + std::string(magic, 7) + ")");
  end_ = bytes_.size() - 8;
  std::uint64_t stored;
  std::memcpy(&stored, bytes_.data() + end_, 8);
  at_ = 8;
  const auto found = get<std::uint32_t>();
  if (found < oldest || found > newest)
    throw InvalidParameter(name_, "format version " + std::to_string(found) + ", this build reads version " +
                                              (oldest == newest ? std::to_string(newest)
                                                                : std::to_string(oldest) + " to " + std::to_string(newest)));
  version_ = found;
  if (fnv1a(bytes_.data(), end_) != stored)
    throw InvalidParameter(name_, "checksum mismatch: the file is truncated or corrupted");
}

void BinaryReader::need(std::size_t n) const {
  if (at_ + n > end_) throw InvalidParameter(name_, "truncated: the payload ends early");
}

std::vector<double> BinaryReader::get_vector() {
  const auto n = get<std::uint64_t>();
  if (n > (end_ - at_) / sizeof(double)) throw InvalidParameter(name_, "truncated: a vector runs past the end");
  std::vector<double> v(n);
  // An empty vector's data() may be null, which memcpy must not be given (found by fuzzing).
  if (n > 0) std::memcpy(v.data(), bytes_.data() + at_, n * sizeof(double));
  at_ += n * sizeof(double);
  return v;
}

std::string BinaryReader::get_string() {
  const auto n = get<std::uint64_t>();
  if (n > end_ - at_) throw InvalidParameter(name_, "truncated: a string runs past the end");
  std::string s(bytes_.begin() + static_cast<std::ptrdiff_t>(at_), bytes_.begin() + static_cast<std::ptrdiff_t>(at_ + n));
  at_ += n;
  return s;
}

void BinaryReader::expect_end() const {
  if (at_ != end_) throw InvalidParameter(name_, "unexpected bytes after the payload");
}

}  // namespace addedmass::core
