// summary.json as one type: every committed summary reads back to the same JSON, and an
// edited, truncated or mistyped one is refused naming the file.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <set>

#include "addedmass/core/checksum.hpp"
#include "addedmass/core/error.hpp"
#include "addedmass/model/records.hpp"
#include "addedmass/model/summary.hpp"

namespace {
namespace fs = std::filesystem;
using namespace addedmass::model;
using addedmass::core::InvalidParameter;
namespace core = addedmass::core;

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

// Every key of the schema, set to a value of its kind (found by trying one of each kind:
// the reader refuses the others), reads into a typed member and is written back: a key
// the reader or the writer forgets fails here, and so does one that falls into `extra`.
TEST(RunSummary, EveryKeyOfTheSchemaRoundTripsAndNoneFallsIntoExtra) {
  nlohmann::json all = nlohmann::json::object();
  for (const std::string& key : summary_keys()) {
    bool taken = false;
    for (const nlohmann::json& candidate : {nlohmann::json(7), nlohmann::json(true), nlohmann::json("text"), nlohmann::json(2.5)}) {
      try {
        const RunSummary one = summary_from_json(nlohmann::json{{key, candidate}}, "x.json");
        EXPECT_TRUE(one.extra.empty()) << key << " went into extra";
        EXPECT_EQ(to_json(one), (nlohmann::json{{key, candidate}})) << key;
        all[key] = candidate;
        taken = true;
        break;
      } catch (const InvalidParameter&) {
      }
    }
    EXPECT_TRUE(taken) << key << " takes no value of any kind";
  }
  EXPECT_EQ(all.size(), summary_keys().size());
  const RunSummary s = summary_from_json(all, "x.json");
  EXPECT_TRUE(s.extra.empty());
  EXPECT_EQ(to_json(s), all);
  // forked_from is text or null, and the two stay apart from its absence.
  const RunSummary unforked = summary_from_json(nlohmann::json{{"forked_from", nullptr}}, "x.json");
  ASSERT_TRUE(unforked.forked_from.has_value());
  EXPECT_FALSE(unforked.forked_from->has_value());
  EXPECT_EQ(to_json(unforked), (nlohmann::json{{"forked_from", nullptr}}));
  EXPECT_FALSE(summary_from_json(nlohmann::json::object(), "x.json").forked_from.has_value());
}

// dem's runs put in `extra` nothing but their notes: a key a reader relies on is typed.
TEST(RunSummary, TheCommittedRunsCarryOnlyNotesOutsideTheSchema) {
  const fs::path root = fs::path(ADDEDMASS_SOURCE_DIR) / "figures" / "runs" / "paper";
  const std::set<std::string> notes = {"density_note", "force_scale_note", "cpu_seconds_note"};
  int read = 0;
  for (const auto& entry : fs::recursive_directory_iterator(root)) {
    if (entry.path().filename() != "summary.json") continue;
    const RunSummary s = read_summary(entry.path());
    for (const auto& item : s.extra.items()) EXPECT_TRUE(notes.count(item.key())) << entry.path() << ": " << item.key();
    ++read;
  }
  EXPECT_GE(read, 32);
}

// The seal vouches for the bytes, not for what a writer put in them: a malformed row under a
// valid seal is refused naming its line, and the rows are read to the end, none dropped.
TEST(ForceRecord, AMalformedRowUnderAValidSealIsRefusedByItsLine) {
  const fs::path file = fs::temp_directory_path() / ("addedmass_record_" + std::to_string(::getpid()) + ".csv");
  const std::string header = "# a test record\ntime_s,x_m,speed_m_s,fx_N,fy_N,contacts,steps\n";
  const std::string good = "0.001,0.01,0.5,-0.002,0.0001,12,100\n", later = "0.002,0.0105,0.5,-0.003,0.0002,13,100\n";
  std::ofstream(file) << core::seal_text(header + good + later);
  const std::vector<ForceBlock> blocks = read_force_blocks(file);
  ASSERT_EQ(blocks.size(), 2u);
  EXPECT_EQ(blocks[0].fx, -0.002);
  EXPECT_EQ(blocks[1].contacts, 13);
  EXPECT_EQ(blocks[1].steps, 100);
  std::ofstream(file) << core::seal_text(header + good + "0.0015,0.0102,fast,-0.002,0.0001,12,100\n" + later);
  try {
    read_force_blocks(file);
    ADD_FAILURE() << "a malformed row was read";
  } catch (const InvalidParameter& e) {
    EXPECT_NE(std::string(e.what()).find("line 4"), std::string::npos) << e.what();
  }
  fs::remove(file);
}
}  // namespace
