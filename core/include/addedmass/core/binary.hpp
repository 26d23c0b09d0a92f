#pragma once
// The project's binary files (beds, checkpoints, per-step records): a magic word, a
// format version, the payload, and a 64-bit FNV-1a checksum of everything before it.
// Little-endian doubles and integers, as on every machine this runs on.
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "addedmass/core/checksum.hpp"

namespace addedmass::core {

class BinaryWriter {
 public:
  BinaryWriter(const char (&magic)[8], std::uint32_t version);
  template <class T>
  void put(const T& value) {
    bytes_.append(reinterpret_cast<const char*>(&value), sizeof(T));
  }
  void put_vector(const std::vector<double>& v);
  void put_string(const std::string& s);
  // The bytes with their checksum appended.
  std::string finish() const;

 private:
  std::string bytes_;  // (a string: GCC 12 misreports vector<unsigned char>::insert)
};

class BinaryReader {
 public:
  // Checks size, magic, version and checksum; throws InvalidParameter naming the file.
  BinaryReader(const std::filesystem::path& file, const char (&magic)[8], std::uint32_t version)
      : BinaryReader(file, magic, version, version) {}
  // Any version from oldest to newest; version() says which.
  BinaryReader(const std::filesystem::path& file, const char (&magic)[8], std::uint32_t oldest, std::uint32_t newest);
  std::uint32_t version() const { return version_; }
  template <class T>
  T get() {
    T value;
    need(sizeof(T));
    std::memcpy(&value, bytes_.data() + at_, sizeof(T));
    at_ += sizeof(T);
    return value;
  }
  std::vector<double> get_vector();
  std::string get_string();
  void expect_end() const;

 private:
  void need(std::size_t n) const;
  std::string name_;
  std::vector<unsigned char> bytes_;
  std::size_t at_ = 0;
  std::size_t end_ = 0;
  std::uint32_t version_ = 0;
};

}  // namespace addedmass::core
