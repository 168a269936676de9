#include "manta/coefficients/coefficient_set.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <iterator>
#include <regex>

#include "manta/common/json_table.hpp"
#include "test_support.hpp"

using namespace manta::coefficients;
using manta::InputError;
using manta::test::sourcePath;

TEST(CoefficientSet, ShippedSetsReadAndKeepRoddysMassProperties) {
  const auto s = manta::test::suboff();
  // Roddy 1990 Table 1: m' = 0.018296, x'G m' = -0.127467e-4 on L_BP = 4.261 m.
  EXPECT_NEAR(s.massPrime(), 0.018296, 1e-9);
  EXPECT_NEAR(s.massPrime() * s.mass.cg[0] / s.reference.length, -0.127467e-4, 1e-12);
  EXPECT_DOUBLE_EQ(s.reference.length, 4.261);
  EXPECT_DOUBLE_EQ(s.reference.originAftOfNose, 2.013);
  EXPECT_FALSE(s.estimates.empty());  // every filled gap is listed
  const auto n = manta::test::nps();
  EXPECT_NEAR(n.massPrime(), 0.071343, 1e-6);
  EXPECT_EQ(n.propulsion.model, PropulsionModel::NpsEpsilon);
}

TEST(CoefficientSet, JsonRoundTripIsExact) {
  const auto s = manta::test::nps();
  const auto t = parseCoefficientSet(toJson(s), "roundtrip");
  ASSERT_EQ(s.coefficients.size(), t.coefficients.size());
  for (const auto& [k, c] : s.coefficients) EXPECT_EQ(c.value, t.get(k)) << k;
  EXPECT_EQ(s.strips.size(), t.strips.size());
  EXPECT_EQ(s.mass.inertia.Ixy, t.mass.inertia.Ixy);
  EXPECT_EQ(toJson(s), toJson(t));
}

// A fit's covariance and U_num travel in the set file exactly; a covariance that is not one (a pair
// that differs read from either side, a correlation beyond 1) is refused by its key.
TEST(CoefficientSet, FitCovarianceRoundTripsAndIsChecked) {
  auto s = manta::test::nps();
  s.sourceFile = "cov.json";
  auto& yv = s.coefficients.at("Yv");
  auto& yr = s.coefficients.at("Yr");
  yv.stderr_ = 1e-3;
  yr.stderr_ = 2e-3;
  yv.covariance = {{"Yv", 1e-6}, {"Yr", -1.2e-6}};
  yr.covariance = {{"Yr", 4e-6}, {"Yv", -1.2e-6}};
  yv.uNum = 5e-4;
  yv.uNumMethod = "GCI";
  const auto t = parseCoefficientSet(toJson(s), "cov.json");
  EXPECT_EQ(t.coefficients.at("Yv").covariance, yv.covariance);
  EXPECT_EQ(t.coefficients.at("Yr").covariance, yr.covariance);
  EXPECT_EQ(*t.coefficients.at("Yv").uNum, 5e-4);
  auto bad = s;
  bad.coefficients.at("Yr").covariance["Yv"] = -1.1e-6;
  try {
    bad.validate();
    ADD_FAILURE() << "an asymmetric covariance was accepted";
  } catch (const InputError& e) {
    EXPECT_TRUE(std::regex_search(e.what(), std::regex("coefficients\\.Y[vr]\\.covariance\\.Y[rv]: .* differs")))
        << e.what();
  }
  bad = s;
  bad.coefficients.at("Yv").covariance["Yr"] = bad.coefficients.at("Yr").covariance["Yv"] = -3e-6;  // |rho| = 1.5
  EXPECT_THROW(bad.validate(), InputError);
  bad = s;
  bad.coefficients.at("Yv").covariance["Yv"] = 4e-6;  // not stderr^2
  EXPECT_THROW(bad.validate(), InputError);
}

namespace {
void expectError(const std::string& file, const std::string& keyRegex) {
  try {
    readCoefficientSet(sourcePath("tests/app/bad_input/" + file));
    ADD_FAILURE() << file << " was accepted";
  } catch (const InputError& e) {
    EXPECT_TRUE(std::regex_search(e.what(), std::regex(file + ": " + keyRegex))) << e.what();
  }
}
}  // namespace

TEST(CoefficientSet, BadInputNamesFileKeyAndReason) {
  expectError("missing_mass.json", "mass_properties\\.mass: missing");
  expectError("negative_length.json", "reference\\.length: must be positive");
  expectError("nan_value.json", "coefficients\\.Yv\\.value: expected a finite number");
  expectError("unknown_coefficient.json", "coefficients\\.Yvv_typo: unknown coefficient name");
  expectError("unknown_key.json", "reference\\.lenght: unknown key");
}

TEST(CoefficientSet, UnphysicalValuesAreRejected) {
  auto s = manta::test::nps();
  s.sourceFile = "x.json";
  s.mass.inertia.Ixx = 1e6;  // larger than Iyy + Izz
  EXPECT_THROW(s.validate(), InputError);
  s = manta::test::nps();
  s.strips[3].dx *= 2;  // overlap
  EXPECT_THROW(s.validate(), InputError);
}

// A key given twice is refused with its path, not resolved silently in favour of the last one
// (a second "mass" turned SUBOFF's G_h = -0.443 into +1.577); in arrays the element is named.
TEST(CoefficientSetFile, DuplicateKeysAreRefusedWithTheirPath) {
  auto refuses = [](const std::string& text, const std::string& key) {
    try {
      manta::parseJsonStrict(text, "dup.json");
      ADD_FAILURE() << "accepted: " << text;
    } catch (const InputError& e) {
      EXPECT_EQ(e.key(), key) << e.what();
      EXPECT_NE(std::string(e.what()).find("duplicate key"), std::string::npos);
    }
  };
  refuses(R"({"a": 1, "a": 2})", "a");
  refuses(R"({"m": {"mass": 1, "x": [1, 2], "mass": 2}})", "m.mass");
  refuses(R"({"e": [{"k": 1}, {"k": 2, "k": 3}]})", "e[1].k");
  refuses(R"({"e": [[1, {"a": 0}], {"b": 1, "b": 1}]})", "e[1].b");
  EXPECT_NO_THROW(manta::parseJsonStrict(R"({"a": {"k": 1}, "b": {"k": 2}, "c": [{"k": 1}, {"k": 1}]})", "ok.json"));
  std::ifstream in(manta::test::sourcePath("data/vehicles/suboff_roddy1990.json"));
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  text.replace(text.find("\"mass_properties\": {"), 20, "\"mass_properties\": {\"mass\": 1.0, ");
  EXPECT_THROW(parseCoefficientSet(text, "dup.json"), InputError);
}
