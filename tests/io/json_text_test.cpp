// Tests of common/io/json_text.h: the fast JSON reader and writer agree with
// nlohmann's on values and types, round-trip every double exactly, and refuse
// what RFC 8259 refuses.
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <random>
#include <string>

#include <catch2/catch.hpp>

#include "core/error.h"
#include "io/json_text.h"

using nlohmann::json;

namespace {

// Equal values and equal types all the way down (json's == calls 1 and 1.0 equal).
bool same(const json& a, const json& b) {
  if (a.type() != b.type()) return false;
  if (a.is_number_float()) {
    const double x = a.get<double>(), y = b.get<double>();
    return std::memcmp(&x, &y, sizeof x) == 0;
  }
  if (a.is_array()) {
    if (a.size() != b.size()) return false;
    for (size_t i = 0; i < a.size(); ++i)
      if (!same(a[i], b[i])) return false;
    return true;
  }
  if (a.is_object()) {
    if (a.size() != b.size()) return false;
    for (auto it = a.begin(); it != a.end(); ++it)
      if (!b.contains(it.key()) || !same(it.value(), b[it.key()])) return false;
    return true;
  }
  return a == b;
}

std::string compact(const json& v) {
  std::string out;
  pfc::append_json_compact(v, out);
  return out;
}

}  // namespace

TEST_CASE("json_text: valid documents read as nlohmann reads them", "[json_text]") {
  const char* texts[] = {
      "0", "-0", "17", "-17", "18446744073709551615", "18446744073709551616", "-9223372036854775808",
      "-9223372036854775809", "1.5", "-0.0", "1e3", "1E-3", "2.5e+300", "4.9e-324", "1e-400",
      "0.1", "123456789012345678901234567890", "true", "false", "null", "\"\"",
      "\"a\\\"b\\\\c\\/d\\b\\f\\n\\r\\t\"", "\"\\u00e9\\u20ac\\ud83d\\ude00\"", "\"caf\xc3\xa9 \xe2\x82\xac \xf0\x9f\x98\x80\"",
      "[]", "{}", " [ 1 , 2 ,\n3 ] ", "{\"b\": [1, {\"c\": null}], \"a\": -2.25}", "{\"k\": 1, \"k\": 2}",
      "[[[[[]]]]]", "\t{\r\n\"x\"\t:\r\n[true,false]}\n"};
  for (const char* t : texts) {
    INFO(t);
    const json ours = pfc::parse_json_text(t, std::strlen(t));
    const json theirs = json::parse(t);
    CHECK(same(ours, theirs));
  }
}

TEST_CASE("json_text: invalid documents are refused, as nlohmann refuses them", "[json_text]") {
  const char* texts[] = {
      "", " ", "01", "-", "1.", ".5", "+1", "1e", "1e+", "0x10", "1.5.2", "Infinity", "NaN", "1e999",
      "-1e400", "tru", "nul", "falsey", "\"abc", "\"a\nb\"", "\"\\x\"", "\"\\u12\"", "\"\\u12g4\"",
      "\"\\ud83d\"", "\"\\ude00\"", "\"\\ud83d\\u0041\"", "\"\xff\"", "\"\xc0\xaf\"", "\"\xe0\x80\xaf\"",
      "\"\xed\xa0\x80\"", "\"\xf4\x90\x80\x80\"", "\"\xc3\"", "[1,]", "[,1]", "[1 2]", "{\"a\" 1}",
      "{\"a\":1,}", "{a:1}", "{\"a\":}", "[1]]", "[1] x", "{\"a\":1}{", "[", "{", "/* c */ 1"};
  for (const char* t : texts) {
    INFO(t);
    CHECK_THROWS_AS(pfc::parse_json_text(t, std::strlen(t)), pfc::Error);
    CHECK_THROWS(json::parse(t));
  }
}

TEST_CASE("json_text: errors name the line and column, and deep nesting is refused", "[json_text]") {
  const std::string text = "[1,\n  2,,3]";
  try {
    pfc::parse_json_text(text);
    FAIL("no error");
  } catch (const pfc::Error& e) {
    CHECK(std::string(e.what()).rfind("line 2, column 5: ", 0) == 0);
  }
  const std::string deep = std::string(600, '[') + std::string(600, ']');
  CHECK_THROWS_WITH(pfc::parse_json_text(deep), Catch::Contains("nesting deeper than 512"));
  const std::string ok = std::string(500, '[') + std::string(500, ']');
  CHECK_NOTHROW(pfc::parse_json_text(ok));
  // A NUL byte inside the text is not the end of it.
  const std::string nul("[1]\0", 4);
  CHECK_THROWS_AS(pfc::parse_json_text(nul), pfc::Error);
}

TEST_CASE("json_text: every double and integer round-trips exactly and keeps its type", "[json_text]") {
  std::mt19937_64 rng(12345);
  json doc = json::array();
  for (int i = 0; i < 20000; ++i) {
    std::uint64_t bits = rng();
    double d;
    std::memcpy(&d, &bits, sizeof d);
    if (!std::isfinite(d)) continue;
    doc.push_back(d);
  }
  std::uniform_real_distribution<double> unit(0, 1);
  for (int i = 0; i < 5000; ++i) doc.push_back(unit(rng) * 1000);
  for (double d : {0.0, -0.0, 1.0, -3.0, 1e20, 1e21, 1e-7, 5e-324, std::numeric_limits<double>::max(),
                   std::numeric_limits<double>::min(), 0.1, 100.0})
    doc.push_back(d);
  // Integers >= 0 read back as unsigned (nlohmann's rule), so they are made so.
  for (std::int64_t v : {std::int64_t{-1}, std::numeric_limits<std::int64_t>::min()}) doc.push_back(v);
  for (std::uint64_t v : {std::uint64_t{0}, std::uint64_t{7}, std::numeric_limits<std::uint64_t>::max()})
    doc.push_back(v);
  doc.push_back(json{{"s", "tab\there \"quoted\" \\ \x01 caf\xc3\xa9"}, {"t", true}, {"n", nullptr}});

  const std::string text = compact(doc);
  const json back = pfc::parse_json_text(text);
  CHECK(same(back, doc));
  // nlohmann reads our text to the same values, and we read nlohmann's.
  CHECK(same(json::parse(text), doc));
  CHECK(same(pfc::parse_json_text(doc.dump()), doc));
}

TEST_CASE("json_text: the writer refuses what JSON cannot hold", "[json_text]") {
  std::string out;
  CHECK_THROWS_AS(pfc::append_json_compact(json(std::nan("")), out), pfc::Error);
  CHECK_THROWS_AS(pfc::append_json_compact(json::array({1.0, HUGE_VAL}), out), pfc::Error);
  CHECK_THROWS_AS(pfc::append_json_compact(json(std::string("\xff")), out), pfc::Error);
  CHECK(compact(json::array({1.0, 2, -3, "x"})) == "[1.0,2,-3,\"x\"]");
  CHECK(compact(json{{"b", 1}, {"a", json::object()}}) == "{\"a\":{},\"b\":1}");
}
