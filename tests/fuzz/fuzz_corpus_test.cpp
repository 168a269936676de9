// Every committed input of fuzz/corpus/<target>/ (the seeds and the inputs the fuzzers once
// crashed on) run through its reader under the ordinary build and the sanitizer build: each must
// hold the readers' contract (a value or an InputError; targets.hpp). With clang, scripts/fuzz.sh
// fuzzes onwards from the same corpus.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <string>

#include "manta/common/files.hpp"
#include "targets.hpp"
#include "test_support.hpp"

namespace fs = std::filesystem;

class FuzzCorpus : public testing::TestWithParam<const char*> {};

TEST_P(FuzzCorpus, EveryCommittedInputHoldsTheReadersContract) {
  ::setenv("MANTA_FUZZ_SET", manta::test::sourcePath("data/vehicles/nps_auv2.json").c_str(), 1);
  const auto read = manta::fuzz::target(GetParam());
  ASSERT_NE(read, nullptr);
  const fs::path dir = manta::test::sourcePath(std::string("fuzz/corpus/") + GetParam());
  ASSERT_TRUE(fs::is_directory(dir)) << dir;
  int inputs = 0;
  for (const auto& e : fs::directory_iterator(dir)) {
    SCOPED_TRACE(e.path().string());
    EXPECT_NO_THROW(read(manta::readTextFile(e.path())));
    ++inputs;
  }
  EXPECT_GE(inputs, 1);
}

INSTANTIATE_TEST_SUITE_P(Readers, FuzzCorpus,
                         testing::Values("coefficient_set", "vehicle_file", "captive_matrix", "case", "captive_csv",
                                         "foam_forces", "trial_csv"));
