// Replays every file of test/fuzz/corpus/ through the fuzz harness (fuzz_tracker.cpp, compiled
// without libFuzzer): one test case per file, so a regression names the input that found it.
// A broken invariant aborts the process (the harness's FUZZ_CHECK); the sanitizer build turns
// memory errors and undefined behaviour into aborts too.
#include <dirent.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

extern "C" int LLVMFuzzerInitialize(int* argc, char*** argv);
extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size);

namespace {

const std::string kCorpus = SHT_FUZZ_CORPUS;

std::vector<std::string> corpusFiles() {
  std::vector<std::string> names;
  if (DIR* dir = opendir(kCorpus.c_str())) {
    while (const dirent* entry = readdir(dir)) {
      const std::string name = entry->d_name;
      if (name != "." && name != ".." && name != "README.md") names.push_back(name);
    }
    closedir(dir);
  }
  std::sort(names.begin(), names.end());
  return names;
}

class FuzzCorpus : public ::testing::TestWithParam<std::string> {
 protected:
  static void SetUpTestSuite() { LLVMFuzzerInitialize(nullptr, nullptr); }
};

TEST_P(FuzzCorpus, ReplaysCleanly) {
  std::ifstream file(kCorpus + "/" + GetParam(), std::ios::binary);
  ASSERT_TRUE(file.good()) << GetParam();
  const std::vector<uint8_t> bytes((std::istreambuf_iterator<char>(file)),
                                   std::istreambuf_iterator<char>());
  EXPECT_LE(bytes.size(), 1024u) << "corpus files are kept under 1 KiB";
  EXPECT_EQ(LLVMFuzzerTestOneInput(bytes.data(), bytes.size()), 0);
}

INSTANTIATE_TEST_SUITE_P(Corpus, FuzzCorpus, ::testing::ValuesIn(corpusFiles()),
                         [](const ::testing::TestParamInfo<std::string>& info) {
                           std::string n = info.param;
                           for (char& c : n) {
                             if (!isalnum(static_cast<unsigned char>(c))) c = '_';
                           }
                           return n;
                         });

// An empty or missing corpus folder would make the suite above vacuous.
TEST(FuzzCorpusFolder, HoldsInputs) { EXPECT_GE(corpusFiles().size(), 5u) << kCorpus; }

// The empty input and a one-byte input decode to defaults and must pass too.
TEST(FuzzCorpusFolder, EmptyAndTinyInputs) {
  LLVMFuzzerInitialize(nullptr, nullptr);
  EXPECT_EQ(LLVMFuzzerTestOneInput(nullptr, 0), 0);
  const uint8_t one = 1;
  EXPECT_EQ(LLVMFuzzerTestOneInput(&one, 1), 0);
}

}  // namespace
