// summary.json as one type: every committed summary reads back to the same JSON, and an
// edited, truncated or mistyped one is refused naming the file.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "addedmass/core/error.hpp"
#include "addedmass/dem/summary.hpp"

namespace {
namespace fs = std::filesystem;
using namespace addedmass::dem;
using addedmass::core::InvalidParameter;

nlohmann::json without_seal(const fs::path& file) {
  nlohmann::json j = nlohmann::json::parse(std::ifstream(file));
  j.erase("seal");
  return j;
}

// Written by dem's runs (engine revisions 1 to 3) and the LAMMPS demonstration, before the
// type existed.
TEST(RunSummary, EveryCommittedSummaryReadsBackToTheSameJson) {
  int read = 0;
  for (const char* root : {"figures/runs/paper", "figures/runs/demo3d", "tests/data"}) {
    const fs::path dir = fs::path(ADDEDMASS_SOURCE_DIR) / root;
    if (!fs::exists(dir)) continue;
    for (const auto& entry : fs::recursive_directory_iterator(dir)) {
      if (entry.path().filename() != "summary.json") continue;
      const RunSummary s = read_summary(entry.path());
      EXPECT_EQ(to_json(s), without_seal(entry.path())) << entry.path();
      EXPECT_NO_THROW(s.require_for_analysis(entry.path().string())) << entry.path();
      ++read;
    }
  }
  EXPECT_GE(read, 32);
}

TEST(RunSummary, RoundTripsThroughItsSealedText) {
  RunSummary s;
  s.version = "0.1.0";
  s.grains = 1234;
  s.seed = 18446744073709551615ULL;
  s.time_step = 6.068144544026303e-08;
  s.fused_multiply_add = true;
  s.extra["note"] = "kept as it is";
  const fs::path file = fs::temp_directory_path() / ("addedmass_summary_" + std::to_string(::getpid()) + ".json");
  std::ofstream(file) << sealed_summary_text(s);
  const RunSummary back = read_summary(file);
  EXPECT_EQ(to_json(back), to_json(s));
  EXPECT_EQ(*back.seed, 18446744073709551615ULL);
  EXPECT_EQ(*back.time_step, 6.068144544026303e-08);
  // Edited, mistyped, or without a seal: refused naming the file.
  std::string text = sealed_summary_text(s);
  text.replace(text.find("1234"), 4, "1235");
  std::ofstream(file) << text;
  EXPECT_THROW(read_summary(file), InvalidParameter);
  nlohmann::json wrong = to_json(s);
  wrong["grains"] = "many";
  EXPECT_THROW(summary_from_json(wrong, "x.json"), InvalidParameter);
  std::ofstream(file) << to_json(s).dump(2);
  try {
    read_summary(file);
    ADD_FAILURE() << "a summary without its seal was read";
  } catch (const InvalidParameter& e) {
    EXPECT_NE(std::string(e.what()).find(file.string()), std::string::npos);
  }
  fs::remove(file);
  EXPECT_THROW(RunSummary{}.require_for_analysis("empty.json"), InvalidParameter);
}
}  // namespace
