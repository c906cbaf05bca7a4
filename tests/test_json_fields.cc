// The one parse point of every JSON input: its nesting bound, and the excerpts error messages quote.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "models/input_error.h"
#include "models/json_fields.h"

namespace isu {
namespace {

std::string nested(int depth) { return std::string(depth, '[') + std::string(depth, ']'); }

TEST(JsonFields, NestingUpToTheBoundParsesAndBeyondIsNamed) {
  EXPECT_NO_THROW(parse_json_text(nested(kMaxJsonNesting), "f.json"));
  try {
    parse_json_text(nested(kMaxJsonNesting + 1), "f.json");
    FAIL() << "65 levels must be refused";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("f.json"), std::string::npos) << m;
    EXPECT_NE(m.find("nested 65 deep"), std::string::npos) << m;
    EXPECT_NE(m.find("at most 64"), std::string::npos) << m;
  }
}

TEST(JsonFields, BracketsInsideStringsDoNotCount) {
  // An escaped quote does not end the string: a count that took it for the end would see 100 braces.
  const std::string text =
      R"({"comment": ")" + std::string(500, '[') + R"(\")" + std::string(100, '{') + R"(", "x": [1]})";
  const auto j = parse_json_text(text, "f.json");
  EXPECT_EQ(j.at("x").at(0).get<int>(), 1);
  EXPECT_EQ(j.at("comment").get<std::string>().size(), 601u);
}

TEST(JsonFields, ExcerptsStayShortAndWholeCharacters) {
  EXPECT_EQ(excerpt(std::string(80, 'x')), std::string(80, 'x'));
  EXPECT_EQ(excerpt(std::string(81, 'x')), std::string(30, 'x') + "..." + std::string(40, 'x'));
  EXPECT_EQ(json_excerpt(nlohmann::json::parse("[1,2,3]")), "[1,2,3]");
  const auto long_array = nlohmann::json(std::vector<int>(500, 1));
  EXPECT_EQ(json_excerpt(long_array).size(), 73u);
  EXPECT_EQ(json_excerpt(long_array).substr(30, 3), "...");
  // A long path keeps its file name.
  const std::string path = "/" + std::string(120, 'f') + "/the-instrument.json";
  EXPECT_EQ(excerpt(path).substr(excerpt(path).size() - 19), "the-instrument.json");
  // 30 square-root signs (3 bytes each) and the quotes: each cut backs off to a whole character.
  std::string roots;
  for (int i = 0; i < 30; ++i) roots += "\xE2\x88\x9A";
  const std::string e = json_excerpt(nlohmann::json(roots));
  const std::size_t dots = e.find("...");
  ASSERT_NE(dots, std::string::npos) << e;
  EXPECT_EQ((dots - 1) % 3, 0u) << e;                  // the opening quote, then whole 3-byte characters
  EXPECT_EQ((e.size() - dots - 3 - 1) % 3, 0u) << e;  // whole characters, then the closing quote
}

}  // namespace
}  // namespace isu
