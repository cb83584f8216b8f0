#include "sonar/core/json_reader.hpp"

#include <gtest/gtest.h>

#include "sonar/core/error.hpp"
#include "test_util.hpp"

namespace sonar::core {
namespace {

using sonar::test::errorOf;

TEST(JsonReader, ErrorsNameFileAndField) {
  const auto j = nlohmann::json::parse(R"({"objects": [{}, {}, {}, {"size": [1, -2, 3]}]})");
  const JsonReader r(j, "house.json");
  EXPECT_EQ(errorOf([&] { r.field("objects").at(3).field("size").lengths3(); }),
            "house.json: objects[3].size: expected 3 positive numbers of at most 400 m");
  EXPECT_EQ(errorOf([&] { r.field("rooms"); }), "house.json: rooms: missing field");
  EXPECT_EQ(errorOf([&] { r.field("objects").at(0).field("id"); }),
            "house.json: objects[0].id: missing field");
  EXPECT_EQ(errorOf([&] { r.rejectUnknownKeys({"rooms"}); }), "house.json: objects: unknown field");
}

TEST(JsonReader, TypeChecks) {
  const auto j = nlohmann::json::parse(
      R"({"a": "x", "b": 1.5, "c": [1, 2], "big": 4294967296, "huge": 18446744073709551615,
          "low": -2147483648})");
  const JsonReader r(j, "f.json");
  EXPECT_EQ(errorOf([&] { r.field("a").number(); }), "f.json: a: expected a number");
  EXPECT_EQ(errorOf([&] { r.field("b").integer(); }), "f.json: b: expected an integer");
  // Integers an int cannot hold are rejected, not cut to another value.
  EXPECT_EQ(errorOf([&] { r.field("big").integer(); }), "f.json: big: expected an integer");
  EXPECT_EQ(errorOf([&] { r.field("huge").integer(); }), "f.json: huge: expected an integer");
  EXPECT_EQ(r.field("low").integer(), -2147483648LL);
  EXPECT_EQ(errorOf([&] { r.field("c").point3(); }),
            "f.json: c: expected 3 numbers within 200 m of the origin");
  EXPECT_DOUBLE_EQ(r.field("b").positiveNumber(), 1.5);
}

TEST(JsonReader, IntegerInTakesOnlyIntegersWithinTheRange) {
  using nlohmann::json;
  EXPECT_EQ(integerIn(json(0), 0, 255), 0);
  EXPECT_EQ(integerIn(json(255), 0, 255), 255);
  EXPECT_EQ(integerIn(json(-7), -7, -1), -7);
  EXPECT_FALSE(integerIn(json(256), 0, 255));
  EXPECT_FALSE(integerIn(json(-1), 0, 255));
  EXPECT_FALSE(integerIn(json(3.0), 0, 255));   // a float, even a whole one
  EXPECT_FALSE(integerIn(json(1e30), 0, 255));  // what reached get<int> in the results fuzzer
  EXPECT_FALSE(integerIn(json("3"), 0, 255));
  EXPECT_FALSE(integerIn(json(18446744073709551615ULL), 0, 255));  // reads as −1 as a long long
  EXPECT_FALSE(integerIn(json(18446744073709551615ULL), -5, -1));
  EXPECT_EQ(integerIn(json(4294967296LL), 0, 1LL << 40), 4294967296LL);
}

// Found by the procthor fuzzer: a room vertex at 3.4e24 m overflowed the navigation grid's int
// cell count. Points and sizes of a house are bounded where they are read.
TEST(JsonReader, PointsAndLengthsAreBounded) {
  const auto j = nlohmann::json::parse(
      R"({"near": [-200, 199.5, 0], "far": [0, 3.4e24], "z": 200.5, "big": [1, 401, 1],
          "wide": 400, "flat": [1, 0, 1]})");
  const JsonReader r(j, "f.json");
  EXPECT_EQ(r.field("near").point3(), Eigen::Vector3d(-200, 199.5, 0));
  EXPECT_EQ(errorOf([&] { r.field("far").point2(); }),
            "f.json: far: expected 2 numbers within 200 m of the origin");
  EXPECT_EQ(errorOf([&] { r.field("z").coordinate(); }),
            "f.json: z: expected a coordinate within 200 m of the origin");
  EXPECT_EQ(errorOf([&] { r.field("big").lengths3(); }),
            "f.json: big: expected 3 positive numbers of at most 400 m");
  EXPECT_EQ(errorOf([&] { r.field("flat").lengths3(); }),
            "f.json: flat: expected 3 positive numbers of at most 400 m");
  EXPECT_EQ(r.field("wide").length(), 400.0);
  EXPECT_EQ(errorOf([&] { r.field("near").length(); }), "f.json: near: expected a positive number");
}

TEST(JsonReader, ReadFileReportsSyntaxErrors) {
  const std::string path = ::testing::TempDir() + "/bad.json";
  writeFileAtomic(path, "{\"a\": [1, 2,,]}");
  EXPECT_NE(errorOf([&] { readJsonFile(path); }).find("bad.json: invalid JSON at byte"),
            std::string::npos);
  EXPECT_NE(errorOf([&] { readJsonFile(path + ".missing"); }).find("cannot open file"),
            std::string::npos);
}

// Found by dataset_fuzzer: nlohmann reports a number beyond a double's range as out_of_range,
// not parse_error, and the reader let it escape as an uncaught exception.
TEST(JsonReader, ANumberTooLargeForADoubleIsAnInputError) {
  const std::string path = ::testing::TempDir() + "/huge.json";
  writeFileAtomic(path, "{\"sofa\": 1e3085}");
  EXPECT_EQ(errorOf([&] { readJsonFile(path); }),
            path + ": invalid JSON: a number is too large for a double");
  EXPECT_EQ(errorOf([&] { parseJsonText("[-1e400]", "x.json"); }),
            "x.json: invalid JSON: a number is too large for a double");
  EXPECT_EQ(parseJsonText("[1e300]", "x.json")[0].get<double>(), 1e300);
}

}  // namespace
}  // namespace sonar::core
