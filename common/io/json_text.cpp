#include "io/json_text.h"

#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <string>

#include "core/error.h"

namespace pfc {
namespace {

using json = nlohmann::json;

constexpr int kMaxDepth = 512;

// Length of the valid UTF-8 sequence at p (lead byte >= 0x80; RFC 3629: no
// overlong forms, no surrogates, nothing above U+10FFFF), or 0.
size_t utf8_sequence_length(const unsigned char* p, const unsigned char* end) {
  const unsigned char c = p[0];
  size_t n;
  unsigned lo = 0x80, hi = 0xbf;  // range of the second byte
  if (c >= 0xc2 && c <= 0xdf) {
    n = 2;
  } else if (c >= 0xe0 && c <= 0xef) {
    n = 3;
    if (c == 0xe0) lo = 0xa0;
    if (c == 0xed) hi = 0x9f;
  } else if (c >= 0xf0 && c <= 0xf4) {
    n = 4;
    if (c == 0xf0) lo = 0x90;
    if (c == 0xf4) hi = 0x8f;
  } else {
    return 0;
  }
  if (static_cast<size_t>(end - p) < n || p[1] < lo || p[1] > hi) return 0;
  for (size_t i = 2; i < n; ++i)
    if (p[i] < 0x80 || p[i] > 0xbf) return 0;
  return n;
}

class Parser {
 public:
  Parser(const char* text, size_t size) : begin_(text), p_(text), end_(text + size) {}

  json document() {
    skip_space();
    json v = value(0);
    skip_space();
    if (p_ != end_) fail("unexpected text after the JSON value");
    return v;
  }

 private:
  const char* begin_;
  const char* p_;
  const char* end_;

  [[noreturn]] void fail(const std::string& what) const { fail_at(p_, what); }
  [[noreturn]] void fail_at(const char* at, const std::string& what) const {
    long line = 1;
    const char* line_start = begin_;
    for (const char* q = begin_; q < at; ++q) {
      if (*q == '\n') {
        ++line;
        line_start = q + 1;
      }
    }
    throw Error("line " + std::to_string(line) + ", column " +
                std::to_string(at - line_start + 1) + ": " + what);
  }
  std::string what_is_here() const {
    if (p_ == end_) return "the end of the text";
    const unsigned char c = static_cast<unsigned char>(*p_);
    if (c >= 0x21 && c < 0x7f) return std::string("'") + static_cast<char>(c) + "'";
    char buf[8];
    std::snprintf(buf, sizeof buf, "0x%02x", c);
    return std::string("byte ") + buf;
  }

  void skip_space() {
    while (p_ != end_ && (*p_ == ' ' || *p_ == '\n' || *p_ == '\r' || *p_ == '\t')) ++p_;
  }

  json value(int depth) {
    if (p_ == end_) fail("expected a value, found the end of the text");
    switch (*p_) {
      case '{': return object(depth + 1);
      case '[': return array(depth + 1);
      case '"': {
        json s(json::value_t::string);
        string_into(s.get_ref<std::string&>());
        return s;
      }
      case 't': literal("true"); return json(true);
      case 'f': literal("false"); return json(false);
      case 'n': literal("null"); return json(nullptr);
      default:
        if (*p_ == '-' || (*p_ >= '0' && *p_ <= '9')) return number();
        fail("expected a value, found " + what_is_here());
    }
  }

  void literal(const char* word) {
    const size_t n = std::strlen(word);
    if (static_cast<size_t>(end_ - p_) < n || std::memcmp(p_, word, n) != 0)
      fail(std::string("invalid literal (expected '") + word + "')");
    p_ += n;
  }

  json object(int depth) {
    if (depth > kMaxDepth) fail("nesting deeper than " + std::to_string(kMaxDepth) + " levels");
    ++p_;  // '{'
    json obj(json::value_t::object);
    auto& members = obj.get_ref<json::object_t&>();
    skip_space();
    if (p_ != end_ && *p_ == '}') {
      ++p_;
      return obj;
    }
    std::string key;
    for (;;) {
      if (p_ == end_ || *p_ != '"') fail("expected a string key, found " + what_is_here());
      key.clear();
      string_into(key);
      skip_space();
      if (p_ == end_ || *p_ != ':') fail("expected ':' after an object key, found " + what_is_here());
      ++p_;
      skip_space();
      members[key] = value(depth);
      skip_space();
      if (p_ != end_ && *p_ == ',') {
        ++p_;
        skip_space();
        continue;
      }
      if (p_ != end_ && *p_ == '}') {
        ++p_;
        return obj;
      }
      fail("expected ',' or '}' in an object, found " + what_is_here());
    }
  }

  json array(int depth) {
    if (depth > kMaxDepth) fail("nesting deeper than " + std::to_string(kMaxDepth) + " levels");
    ++p_;  // '['
    json arr(json::value_t::array);
    auto& items = arr.get_ref<json::array_t&>();
    skip_space();
    if (p_ != end_ && *p_ == ']') {
      ++p_;
      return arr;
    }
    for (;;) {
      items.push_back(value(depth));
      skip_space();
      if (p_ != end_ && *p_ == ',') {
        ++p_;
        skip_space();
        continue;
      }
      if (p_ != end_ && *p_ == ']') {
        ++p_;
        return arr;
      }
      fail("expected ',' or ']' in an array, found " + what_is_here());
    }
  }

  static bool is_digit(char c) { return c >= '0' && c <= '9'; }

  json number() {
    const char* start = p_;
    const bool negative = *p_ == '-';
    if (negative) ++p_;
    if (p_ == end_ || !is_digit(*p_)) fail("invalid number: expected a digit after '-'");
    if (*p_ == '0') {
      ++p_;
    } else {
      while (p_ != end_ && is_digit(*p_)) ++p_;
    }
    const char* int_end = p_;
    bool is_float = false;
    if (p_ != end_ && *p_ == '.') {
      ++p_;
      if (p_ == end_ || !is_digit(*p_)) fail("invalid number: expected a digit after '.'");
      while (p_ != end_ && is_digit(*p_)) ++p_;
      is_float = true;
    }
    if (p_ != end_ && (*p_ == 'e' || *p_ == 'E')) {
      ++p_;
      if (p_ != end_ && (*p_ == '+' || *p_ == '-')) ++p_;
      if (p_ == end_ || !is_digit(*p_)) fail("invalid number: expected a digit in the exponent");
      while (p_ != end_ && is_digit(*p_)) ++p_;
      is_float = true;
    }
    if (!is_float) {
      // Exact 64-bit integers where they fit, as nlohmann reads them.
      std::uint64_t u = 0;
      bool overflow = false;
      for (const char* q = negative ? start + 1 : start; q < int_end; ++q) {
        const unsigned d = static_cast<unsigned>(*q - '0');
        if (u > (UINT64_MAX - d) / 10) {
          overflow = true;
          break;
        }
        u = u * 10 + d;
      }
      if (!overflow) {
        if (!negative) return json(static_cast<json::number_unsigned_t>(u));
        if (u <= static_cast<std::uint64_t>(INT64_MAX) + 1)
          return json(static_cast<json::number_integer_t>(u == static_cast<std::uint64_t>(INT64_MAX) + 1
                                                              ? INT64_MIN
                                                              : -static_cast<std::int64_t>(u)));
      }
    }
    double d = 0;
    const auto res = std::from_chars(start, p_, d);
    if (res.ec == std::errc::result_out_of_range) {
      // Underflow reads as the nearest double (0 or subnormal), overflow is refused.
      const std::string copy(start, p_);
      d = std::strtod(copy.c_str(), nullptr);
    } else if (res.ec != std::errc() || res.ptr != p_) {
      fail_at(start, "invalid number '" + std::string(start, p_) + "'");
    }
    if (!std::isfinite(d)) fail_at(start, "number '" + std::string(start, p_) + "' is out of the range of double");
    return json(d);
  }

  static int hex_value(char c) {
    if (c >= '0' && c <= '9') return c - '0';
    if (c >= 'a' && c <= 'f') return c - 'a' + 10;
    if (c >= 'A' && c <= 'F') return c - 'A' + 10;
    return -1;
  }
  unsigned hex4() {  // after "\u"
    if (end_ - p_ < 4) fail("truncated \\u escape");
    unsigned v = 0;
    for (int i = 0; i < 4; ++i) {
      const int h = hex_value(p_[i]);
      if (h < 0) fail("invalid \\u escape (expected four hex digits)");
      v = v * 16 + static_cast<unsigned>(h);
    }
    p_ += 4;
    return v;
  }
  static void append_utf8(unsigned cp, std::string& out) {
    if (cp < 0x80) {
      out += static_cast<char>(cp);
    } else if (cp < 0x800) {
      out += static_cast<char>(0xc0 | (cp >> 6));
      out += static_cast<char>(0x80 | (cp & 0x3f));
    } else if (cp < 0x10000) {
      out += static_cast<char>(0xe0 | (cp >> 12));
      out += static_cast<char>(0x80 | ((cp >> 6) & 0x3f));
      out += static_cast<char>(0x80 | (cp & 0x3f));
    } else {
      out += static_cast<char>(0xf0 | (cp >> 18));
      out += static_cast<char>(0x80 | ((cp >> 12) & 0x3f));
      out += static_cast<char>(0x80 | ((cp >> 6) & 0x3f));
      out += static_cast<char>(0x80 | (cp & 0x3f));
    }
  }

  void string_into(std::string& out) {
    ++p_;  // opening quote
    for (;;) {
      const char* run = p_;
      while (p_ != end_) {
        const unsigned char c = static_cast<unsigned char>(*p_);
        if (c == '"' || c == '\\' || c < 0x20 || c >= 0x80) break;
        ++p_;
      }
      out.append(run, p_);
      if (p_ == end_) fail("unterminated string");
      const unsigned char c = static_cast<unsigned char>(*p_);
      if (c == '"') {
        ++p_;
        return;
      }
      if (c < 0x20) fail("control character in a string (must be escaped)");
      if (c >= 0x80) {
        const size_t n = utf8_sequence_length(reinterpret_cast<const unsigned char*>(p_),
                                              reinterpret_cast<const unsigned char*>(end_));
        if (n == 0) fail("invalid UTF-8 in a string");
        out.append(p_, n);
        p_ += n;
        continue;
      }
      // A backslash escape.
      ++p_;
      if (p_ == end_) fail("unterminated string");
      const char e = *p_++;
      switch (e) {
        case '"': out += '"'; break;
        case '\\': out += '\\'; break;
        case '/': out += '/'; break;
        case 'b': out += '\b'; break;
        case 'f': out += '\f'; break;
        case 'n': out += '\n'; break;
        case 'r': out += '\r'; break;
        case 't': out += '\t'; break;
        case 'u': {
          unsigned cp = hex4();
          if (cp >= 0xdc00 && cp <= 0xdfff) fail("lone low surrogate in a \\u escape");
          if (cp >= 0xd800 && cp <= 0xdbff) {
            if (end_ - p_ < 2 || p_[0] != '\\' || p_[1] != 'u')
              fail("high surrogate not followed by a low surrogate");
            p_ += 2;
            const unsigned low = hex4();
            if (low < 0xdc00 || low > 0xdfff) fail("high surrogate not followed by a low surrogate");
            cp = 0x10000 + ((cp - 0xd800) << 10) + (low - 0xdc00);
          }
          append_utf8(cp, out);
          break;
        }
        default:
          --p_;
          fail("invalid escape '\\" + std::string(1, e) + "' in a string");
      }
    }
  }
};

bool valid_utf8(const std::string& s) {
  const auto* p = reinterpret_cast<const unsigned char*>(s.data());
  const auto* end = p + s.size();
  while (p < end) {
    if (*p < 0x80) {
      ++p;
      continue;
    }
    const size_t n = utf8_sequence_length(p, end);
    if (n == 0) return false;
    p += n;
  }
  return true;
}

void append_string(const std::string& s, std::string& out) {
  if (!valid_utf8(s)) throw Error("internal error: a string that is not valid UTF-8 in the output");
  static const char* hex = "0123456789abcdef";
  out += '"';
  for (const char ch : s) {
    const unsigned char c = static_cast<unsigned char>(ch);
    switch (c) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\b': out += "\\b"; break;
      case '\f': out += "\\f"; break;
      case '\n': out += "\\n"; break;
      case '\r': out += "\\r"; break;
      case '\t': out += "\\t"; break;
      default:
        if (c < 0x20) {
          out += "\\u00";
          out += hex[c >> 4];
          out += hex[c & 15];
        } else {
          out += ch;
        }
    }
  }
  out += '"';
}

void append_double(double d, std::string& out) {
  if (!std::isfinite(d))
    throw Error("internal error: a non-finite number in the output (refusing to write null)");
  char buf[32];
  const auto res = std::to_chars(buf, buf + sizeof buf, d);
  const char* end = res.ptr;
  out.append(buf, static_cast<size_t>(end - buf));
  // Keep it a float when read back: "3" -> "3.0" (to_chars writes "1e+20" with its 'e').
  if (std::memchr(buf, '.', static_cast<size_t>(end - buf)) == nullptr &&
      std::memchr(buf, 'e', static_cast<size_t>(end - buf)) == nullptr)
    out += ".0";
}

template <class T>
void append_integer(T v, std::string& out) {
  char buf[24];
  const auto res = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, static_cast<size_t>(res.ptr - buf));
}

}  // namespace

nlohmann::json parse_json_text(const char* text, size_t size) { return Parser(text, size).document(); }

void append_json_compact(const nlohmann::json& value, std::string& out) {
  switch (value.type()) {
    case json::value_t::null:
    case json::value_t::discarded: out += "null"; return;
    case json::value_t::boolean: out += value.get<bool>() ? "true" : "false"; return;
    case json::value_t::number_integer: append_integer(value.get<json::number_integer_t>(), out); return;
    case json::value_t::number_unsigned: append_integer(value.get<json::number_unsigned_t>(), out); return;
    case json::value_t::number_float: append_double(value.get<double>(), out); return;
    case json::value_t::string: append_string(value.get_ref<const std::string&>(), out); return;
    case json::value_t::array: {
      out += '[';
      bool first = true;
      for (const auto& x : value.get_ref<const json::array_t&>()) {
        if (!first) out += ',';
        first = false;
        append_json_compact(x, out);
      }
      out += ']';
      return;
    }
    case json::value_t::object: {
      out += '{';
      bool first = true;
      for (const auto& [k, x] : value.get_ref<const json::object_t&>()) {
        if (!first) out += ',';
        first = false;
        append_string(k, out);
        out += ':';
        append_json_compact(x, out);
      }
      out += '}';
      return;
    }
    case json::value_t::binary: throw Error("internal error: binary data in a JSON output");
  }
}

}  // namespace pfc
