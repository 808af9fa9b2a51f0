#include <gtest/gtest.h>

#include <cmath>

#include "results/results.hpp"

using namespace symgrasp;
using namespace symgrasp::results;

TEST(Json, RoundTripsThroughTheParserKeepingOrderAndTypes) {
  Json doc = Json::object();
  doc["b"] = 1.5;
  doc["a"] = "text with \"quotes\", commas\nand a newline";
  doc["flag"] = true;
  doc["none"] = Json();
  doc["nan"] = std::nan("");  // written as null
  doc["list"] = Json(Json::Array{1, "two", false});
  doc["exact"] = 0.1 + 0.2;  // shortest representation that reads back exactly
  const Json back = Json::parse(doc.dump(), "test");
  EXPECT_EQ(back.as_object()[0].first, "b");  // insertion order kept
  EXPECT_EQ(back.find("a")->as_string(), doc.find("a")->as_string());
  EXPECT_TRUE(back.find("flag")->as_bool());
  EXPECT_TRUE(back.find("none")->is_null());
  EXPECT_TRUE(back.find("nan")->is_null());
  EXPECT_EQ(back.find("list")->as_array()[1].as_string(), "two");
  EXPECT_EQ(back.find("exact")->as_number(), 0.1 + 0.2);
  EXPECT_EQ(back.dump(), doc.dump());  // NaN was already written as null
}

TEST(Json, ReadsYamlConfigsAsJsonWithTheirTypes) {
  // results.json echoes the config file: quoted scalars stay strings, plain ones are typed.
  const Json c = Json::parse_yaml("a: 1\nb: \"2\"\nc: [x, true]\nd: {e: 2.5}\n", "t.yaml");
  EXPECT_EQ(c.dump(0), R"({"a":1,"b":"2","c":["x", true],"d":{"e":2.5}})");
}

TEST(Json, MalformedTextIsAnInputErrorWithPosition) {
  try {
    Json::parse("{\"a\": [1, 2}", "broken.json");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("broken.json:1:"), std::string::npos) << e.what();
  }
}

TEST(Tables, CsvQuotesWhatNeedsQuotingAndEmptiesMissingValues) {
  TrialRecord r;
  r.set("object", "a,b");
  r.set("value", 2.5);
  r.set("nan", std::nan(""));
  r.status = "failed";
  r.reason = "said \"no\"";
  EXPECT_EQ(to_csv({r}, {"object", "value", "nan", "absent"}),
            "object,value,nan,absent,status,reason\n\"a,b\",2.5,,,failed,\"said \"\"no\"\"\"\n");
}

TEST(Summary, StatisticsOverOkRecordsOnly) {
  std::vector<TrialRecord> rs(4);
  rs[0].set("x", 1.0);
  rs[1].set("x", 3.0);
  rs[2].set("x", 100.0);
  rs[2].status = "failed";
  rs[3].set("x", true);
  EXPECT_DOUBLE_EQ(summarize(rs, "all", "x", "mean").value, (1.0 + 3.0 + 1.0) / 3);
  EXPECT_DOUBLE_EQ(summarize(rs, "all", "x", "median").value, 1.0);
  EXPECT_DOUBLE_EQ(summarize(rs, "all", "x", "max").value, 3.0);
  EXPECT_EQ(summarize(rs, "all", "x", "count").value, 3.0);
  EXPECT_TRUE(std::isnan(summarize(rs, "all", "y", "mean").value));
}

TEST(Registry, EveryMetricHasAUniqueNameAndDescription) {
  for (const auto& m : metric_registry()) {
    EXPECT_FALSE(m.description.empty()) << m.name;
    EXPECT_EQ(find_metric(m.name), &m);
    EXPECT_GE(m.default_tolerance, 0.0);
  }
  EXPECT_EQ(find_metric("accuracy_mm")->better, Better::kLower);
  EXPECT_EQ(find_metric("fscore_5mm")->better, Better::kHigher);
  EXPECT_TRUE(find_metric("load_ms")->timing);
}

namespace {
Baseline baseline_of(double accuracy, double fscore, double tol) {
  Baseline b;
  b.entries.push_back({{"all", "accuracy_mm", "mean", accuracy, 10}, tol});
  b.entries.push_back({{"all", "fscore_5mm", "mean", fscore, 10}, 0.01});
  b.entries.push_back({{"all", "load_ms", "mean", 5.0, 10}, 0.0});
  return b;
}
std::vector<SummaryEntry> measured(double accuracy, double fscore, double load_ms) {
  return {{"all", "accuracy_mm", "mean", accuracy, 10}, {"all", "fscore_5mm", "mean", fscore, 10},
          {"all", "load_ms", "mean", load_ms, 10}};
}
}  // namespace

TEST(Check, RegressionOnlyBeyondToleranceInTheWorseDirection) {
  const Baseline b = baseline_of(2.0, 0.90, 0.05);
  EXPECT_FALSE(check_against_baseline(b, measured(2.04, 0.895, 50.0)).regressed());  // within; timing ignored
  EXPECT_TRUE(check_against_baseline(b, measured(2.06, 0.90, 5.0)).regressed());     // accuracy worse
  EXPECT_TRUE(check_against_baseline(b, measured(2.0, 0.88, 5.0)).regressed());      // F-score lower
  const CheckReport better = check_against_baseline(b, measured(1.5, 0.95, 5.0));   // both better
  EXPECT_FALSE(better.regressed());
  EXPECT_TRUE(better.improved());
  EXPECT_NE(better.table().find("improved: update the baseline"), std::string::npos);
  EXPECT_TRUE(check_against_baseline(b, {}).regressed());  // metrics missing from the results
}

TEST(Check, BaselineFileRoundTrip) {
  const Baseline b = make_baseline("ci-x", "benchmarks/ci-x.yaml", measured(2.0, 0.9, 5.0), "test");
  const fs::path p = fs::temp_directory_path() / "symgrasp_test_baseline.json";
  write_file_atomic(p.string(), baseline_to_json(b).dump());
  const Baseline back = read_baseline(p);
  ASSERT_EQ(back.entries.size(), 3u);
  EXPECT_EQ(back.entries[0].summary.key(), "all/accuracy_mm/mean");
  EXPECT_DOUBLE_EQ(back.entries[0].tolerance, find_metric("accuracy_mm")->default_tolerance);
  EXPECT_EQ(back.name, "ci-x");
}

// Files from others: strict JSON, bounded depth; what is written is valid UTF-8 whatever the bytes.
TEST(JsonSafety, ParsesStrictlyWithBoundedDepthAndWritesValidUtf8) {
  using symgrasp::results::Json;
  EXPECT_THROW(Json::parse("{\"a\": &x [1], \"b\": *x}", "t"), symgrasp::InputError);   // YAML aliases
  EXPECT_THROW(Json::parse("{\"a\": 1, // comment\n}", "t"), symgrasp::InputError);
  EXPECT_THROW(Json::parse(std::string(200, '[') + std::string(200, ']'), "t"), symgrasp::InputError);
  EXPECT_NO_THROW(Json::parse(std::string(60, '[') + std::string(60, ']'), "t"));
  const Json j = Json::parse("{\"z\": 1, \"a\": [true, null, \"x\"]}", "t");
  ASSERT_TRUE(j.is_object());
  EXPECT_EQ(j.as_object().front().first, "z");  // order kept
  EXPECT_TRUE(std::isnan(j.find("a")->as_array()[1].as_number()));
  // A name with byte 0xFF (Latin-1 ÿ) and a valid two-byte sequence (é).
  const std::string dumped = Json(std::string("a\xff" "b\xc3\xa9")).dump();
  EXPECT_EQ(dumped, "\"a\\ufffdb\xc3\xa9\"");
  EXPECT_EQ(Json::parse(dumped, "t").as_string(), "a\xef\xbf\xbd" "b\xc3\xa9");
  // Typed fields name the source and the key.
  try {
    symgrasp::results::json_number(j, "z2", "file.json:3");
    FAIL();
  } catch (const symgrasp::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("file.json:3: field 'z2': expected a value, missing"), std::string::npos) << e.what();
  }
  EXPECT_THROW(symgrasp::results::json_string(j, "z", "f"), symgrasp::InputError);
}
