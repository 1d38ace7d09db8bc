#pragma once
// JSON text to and from nlohmann::json, for the large intermediate files
// between stages (megabytes of numbers). nlohmann's own parser reads a
// character at a time through strtod; this one is a strict RFC 8259 recursive
// descent parser with std::from_chars, several times faster, and builds the
// same values: integers without fraction or exponent are number_unsigned
// (>= 0) or number_integer (< 0), or number_float when they do not fit in 64
// bits; duplicate keys keep the last value.
#include <string>

#include <nlohmann/json.hpp>

namespace pfc {

// Parses one JSON value (surrounded by optional whitespace) from
// [text, text + size). Refuses (pfc::Error "line L, column C: what") invalid
// JSON, invalid UTF-8 in strings, numbers outside the range of double, and
// nesting deeper than 512 levels.
nlohmann::json parse_json_text(const char* text, size_t size);
inline nlohmann::json parse_json_text(const std::string& text) {
  return parse_json_text(text.data(), text.size());
}

// Appends `value` as compact JSON (no spaces) to `out`: numbers in the
// shortest form that reads back to the same double (a float with an integral
// value keeps a ".0"), strings escaped as nlohmann does. Throws pfc::Error on
// a non-finite number (JSON has none) or a string that is not valid UTF-8.
// (nlohmann's dump() writes some doubles, 1 in 120 to 1 in 2,700 in pfc's
// files, with a 17th digit that is needless or not the nearest, so its bytes
// differ: docs/MEASURED.md.)
void append_json_compact(const nlohmann::json& value, std::string& out);

}  // namespace pfc
