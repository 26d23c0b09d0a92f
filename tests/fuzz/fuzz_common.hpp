#pragma once
// Shared by the libFuzzer targets: the readers must turn any input into either a result
// or an InvalidParameter naming what is wrong; anything else (a crash, another exception,
// a sanitizer report, a hang) is a bug.
#include <unistd.h>

#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "addedmass/core/error.hpp"

namespace addedmass::fuzz {

// A file of this process's own, rewritten for every input (readers take paths).
inline std::filesystem::path scratch(const std::string& name) {
  static const std::filesystem::path dir = [] {
    auto d = std::filesystem::temp_directory_path() / ("addedmass_fuzz_" + std::to_string(::getpid()));
    std::filesystem::create_directories(d);
    return d;
  }();
  return dir / name;
}

inline void write(const std::filesystem::path& file, const std::string& bytes) {
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

template <class F>
void expect_result_or_invalid_parameter(F&& f) {
  try {
    f();
  } catch (const core::InvalidParameter&) {
    // the expected refusal
  }
}

}  // namespace addedmass::fuzz
