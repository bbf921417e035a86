// The strict JSON reader behind the `monitor` fuzz target must reject what a lenient one
// lets through; otherwise that target would pass lines no strict consumer can read.
#include <gtest/gtest.h>

#include <string>
#include <string_view>

#include "tests/fuzz/strict_json.hpp"

namespace curtain::fuzz {
namespace {

bool accepted(std::string_view text) {
  std::string error;
  return parse_strict_json(text, error).has_value();
}

TEST(StrictJson, ReadsAMonitorLine) {
  std::string error;
  const auto j = parse_strict_json(
      R"({"t": 0.016, "kind": "sample", "raw": [0.5, -2e-3, null], "accepted": false, "user": "a\\x07\"\u00e9\ud83d\ude00"})",
      error);
  ASSERT_TRUE(j) << error;
  EXPECT_EQ(j->member("kind")->text, "sample");
  EXPECT_EQ(j->member("raw")->items.size(), 3u);
  EXPECT_DOUBLE_EQ(j->member("raw")->items[1].number, -2e-3);
  EXPECT_EQ(j->member("user")->text, "a\\x07\"\xc3\xa9\xf0\x9f\x98\x80");
}

TEST(StrictJson, RejectsWhatALenientReaderTakes) {
  for (const std::string_view bad : {
           R"({"a": 1} x)",    R"({"a": 1}{})",       R"({"a": nan})",      R"({"a": NaN})",
           R"({"a": inf})",    R"({"a": -Infinity})", R"({"a": 1e999})",    R"({"a": +1})",
           R"({"a": 01})",     R"({"a": .5})",        R"({"a": 1.})",       R"({"a": 0x10})",
           R"({"a": "\x41"})", R"({"a": "\u12"})",    R"({"a": "\ud800"})", R"({"a": "\udc00"})",
           R"({"a": "b)",      R"({"a": 1,})",        R"([1, 2,])",         R"({"a": 1, "a": 2})",
           R"({a: 1})",        R"({"a" 1})",          R"({"a": tru})",      "",
       }) {
    EXPECT_FALSE(accepted(bad)) << bad;
  }
  EXPECT_FALSE(accepted(std::string("{\"a\": \"b\nc\"}")));
  EXPECT_FALSE(accepted(std::string("{\"a\": \"b\x01\"}")));
  EXPECT_FALSE(accepted(std::string("{\"a\": \"\xff\"}")));
  EXPECT_FALSE(accepted(std::string("{\"a\": \"\xc0\xaf\"}")));      // overlong '/'
  EXPECT_FALSE(accepted(std::string("{\"a\": \"\xed\xa0\x80\"}")));  // a surrogate in UTF-8
  EXPECT_FALSE(accepted(std::string("{\"a\":\f1}")));
}

}  // namespace
}  // namespace curtain::fuzz
