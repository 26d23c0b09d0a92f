// Every input in the fuzz corpora (the seeds, and each crash the fuzzers found, kept as
// regression-*) through the same target code, in the ordinary test build: under the asan
// preset a reader's undefined behaviour or leak fails here too, without clang.
#include <gtest/gtest.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

extern "C" int fuzz_scene_entry(const std::uint8_t*, std::size_t);
extern "C" int fuzz_field_table_entry(const std::uint8_t*, std::size_t);
extern "C" int fuzz_force_record_entry(const std::uint8_t*, std::size_t);
extern "C" int fuzz_binary_entry(const std::uint8_t*, std::size_t);

namespace {
namespace fs = std::filesystem;

int run_corpus(const std::string& name, int (*entry)(const std::uint8_t*, std::size_t)) {
  int inputs = 0;
  for (const auto& file : fs::directory_iterator(fs::path(ADDEDMASS_FUZZ_CORPUS) / name)) {
    std::ifstream in(file.path(), std::ios::binary);
    const std::vector<char> bytes((std::istreambuf_iterator<char>(in)), {});
    entry(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size());
    ++inputs;
  }
  return inputs;
}

TEST(FuzzCorpus, SceneInputsAreParsedOrRefused) { EXPECT_GT(run_corpus("scene", fuzz_scene_entry), 0); }
TEST(FuzzCorpus, FieldTableInputsAreParsedOrRefused) { EXPECT_GT(run_corpus("field_table", fuzz_field_table_entry), 0); }
TEST(FuzzCorpus, ForceRecordInputsAreParsedOrRefused) { EXPECT_GT(run_corpus("force_record", fuzz_force_record_entry), 0); }
TEST(FuzzCorpus, BedAndCheckpointInputsAreReadOrRefused) { EXPECT_GT(run_corpus("binary", fuzz_binary_entry), 0); }
}  // namespace
