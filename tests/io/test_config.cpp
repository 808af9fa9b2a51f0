#include <gtest/gtest.h>

#include "io/io.hpp"

using namespace symgrasp;

namespace {
std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(Config, ReadsTypedValuesWithDefaults) {
  const auto c = io::ConfigSection::load_string("seed: 7\nname: x\nsensor: {fx: 500.5, holes: true}\nlist: [1, 2.5]\n", "t.yaml");
  EXPECT_EQ(c.integer("seed", 1, "seed"), 7);
  EXPECT_EQ(c.integer("trials", 3, "trials"), 3);  // absent: default
  const auto s = c.section("sensor", "sensor");
  EXPECT_DOUBLE_EQ(s.number("fx", 525, "fx"), 500.5);
  EXPECT_TRUE(s.boolean("holes", false, "holes"));
  EXPECT_EQ(c.numbers("list", {}, "list"), (std::vector<double>{1, 2.5}));
  EXPECT_EQ(c.string("name", "", "name"), "x");
  EXPECT_NO_THROW(c.check_no_unknown_keys());
}

TEST(Config, UnknownKeyNamesFileLineColumnAndKnownKeys) {
  const auto c = io::ConfigSection::load_string("seed: 7\nsensor:\n  fx: 500\n  fz: 3\n", "t.yaml");
  c.integer("seed", 1, "seed");
  c.section("sensor", "sensor").number("fx", 525, "fx");
  const std::string msg = error_of([&] { c.check_no_unknown_keys(); });
  EXPECT_NE(msg.find("t.yaml:4:3"), std::string::npos) << msg;
  EXPECT_NE(msg.find("sensor.fz"), std::string::npos) << msg;
  EXPECT_NE(msg.find("fx"), std::string::npos) << msg;  // lists what is known there
}

TEST(Config, WrongTypesAndValuesNameTheKeyAndPosition) {
  const auto c = io::ConfigSection::load_string("seed: seven\ntrials: -2\nratio: 2.5\nmode: fast\nflag: maybe\n", "t.yaml");
  std::string msg = error_of([&] { c.integer("seed", 1, "seed"); });
  EXPECT_NE(msg.find("t.yaml:1:1"), std::string::npos) << msg;
  EXPECT_NE(msg.find("expected an integer"), std::string::npos) << msg;
  msg = error_of([&] { c.integer("trials", 1, "trials", 1, 100); });
  EXPECT_NE(msg.find("t.yaml:2:1: key 'trials'"), std::string::npos) << msg;
  msg = error_of([&] { c.number("ratio", 0.5, "ratio", 0.0, 1.0); });
  EXPECT_NE(msg.find("outside"), std::string::npos) << msg;
  msg = error_of([&] { c.string("mode", "slow", "mode", {"slow", "exact"}); });
  EXPECT_NE(msg.find("not one of"), std::string::npos) << msg;
  msg = error_of([&] { c.boolean("flag", false, "flag"); });
  EXPECT_NE(msg.find("true or false"), std::string::npos) << msg;
}

TEST(Config, SyntaxErrorsAndEmptyFilesAreInputErrors) {
  std::string msg = error_of([] { io::ConfigSection::load_string("a: [1, 2\nb: 3\n", "bad.yaml"); });
  EXPECT_NE(msg.find("bad.yaml:"), std::string::npos) << msg;
  EXPECT_NE(msg.find("syntax"), std::string::npos) << msg;
  msg = error_of([] { io::ConfigSection::load_string("", "empty.yaml"); });
  EXPECT_NE(msg.find("empty.yaml"), std::string::npos) << msg;
  msg = error_of([] { io::ConfigSection::load_string("- a\n- b\n", "list.yaml"); });
  EXPECT_NE(msg.find("mapping"), std::string::npos) << msg;
  msg = error_of([] { io::ConfigSection::load_file("/nonexistent/x.yaml"); });
  EXPECT_NE(msg.find("/nonexistent/x.yaml"), std::string::npos) << msg;
}

TEST(Config, ListItemsAreCheckedForUnknownKeysToo) {
  const auto c = io::ConfigSection::load_string("objects:\n  - soda_can\n  - {name: cup, mesh: cup.obj, colour: red}\n", "t.yaml");
  const auto items = c.list("objects", "objects");
  ASSERT_EQ(items.size(), 2u);
  EXPECT_EQ(items[0].scalar().value(), "soda_can");
  EXPECT_EQ(items[1].string("name", "", "name"), "cup");
  EXPECT_EQ(items[1].file_path("mesh", "", "mesh").filename(), "cup.obj");
  const std::string msg = error_of([&] { c.check_no_unknown_keys(); });
  EXPECT_NE(msg.find("objects[1].colour"), std::string::npos) << msg;
  EXPECT_NE(msg.find("t.yaml:3:"), std::string::npos) << msg;
}

TEST(Config, KeepsItsTextForTheEcho) {
  const std::string yaml = "a: 1\nb: \"2\"\nc: [x, true]\n";
  EXPECT_EQ(io::ConfigSection::load_string(yaml, "t.yaml").text(), yaml);
}

TEST(Config, DuplicateKeysSecondDocumentsAndComplexKeysAreRefused) {
  // yaml-cpp's node API keeps the first of two equal keys and drops the second without a word.
  std::string msg = error_of([] { io::ConfigSection::load_string("seed: 1\nsensor: {fx: 1}\nseed: 2\n", "t.yaml"); });
  EXPECT_NE(msg.find("t.yaml:3:1: key 'seed' appears twice in one mapping (first at line 1)"), std::string::npos) << msg;
  msg = error_of([] { io::ConfigSection::load_string("a:\n  b: 1\n  c: 2\n  b: 3\n", "t.yaml"); });
  EXPECT_NE(msg.find("t.yaml:4:3: key 'b'"), std::string::npos) << msg;
  // The same key in two list items, or in two mappings, is not a duplicate.
  EXPECT_NO_THROW(io::ConfigSection::load_string("l: [{name: a}, {name: b}]\nm: {name: c}\n", "t.yaml"));
  msg = error_of([] { io::ConfigSection::load_string("a: 1\n---\nb: 2\n", "t.yaml"); });
  EXPECT_NE(msg.find("t.yaml:2:1: a second YAML document"), std::string::npos) << msg;
  msg = error_of([] { io::ConfigSection::load_string("[a, b]: 1\n", "t.yaml"); });
  EXPECT_NE(msg.find("a key must be a plain name, found a list"), std::string::npos) << msg;
  // Aliases are values, not keys; an alias as a value is fine.
  EXPECT_NO_THROW(io::ConfigSection::load_string("a: &x [1, 2]\nb: *x\n", "t.yaml"));
}
