#include "gnnav/common/json_value.h"

#include <cstdio>

#include <cmath>
#include <cstdlib>
#include <set>

#include "gnnav/common/error.h"

namespace gnnav {

const JsonValue* JsonValue::find(std::string_view key) const {
  for (const auto& [k, v] : object_)
    if (k == key) return &v;
  return nullptr;
}

class JsonParser {
 public:
  JsonParser(std::string_view t, const std::string& name, uint64_t base) : t_(t), name_(name), base_(base) {}

  JsonValue document() {
    JsonValue v = value(0);
    space();
    if (p_ != t_.size()) fail("unexpected content after the JSON value");
    return v;
  }

 private:
  static constexpr int kMaxDepth = 64;

  [[noreturn]] void fail(const std::string& what) const {
    throw Error(name_ + ": byte " + std::to_string(base_ + p_) + ": " + what);
  }
  void space() {
    while (p_ < t_.size() && (t_[p_] == ' ' || t_[p_] == '\n' || t_[p_] == '\r' || t_[p_] == '\t')) ++p_;
  }
  bool eat(char c) {
    space();
    if (p_ < t_.size() && t_[p_] == c) {
      ++p_;
      return true;
    }
    return false;
  }
  void expect(char c) {
    if (!eat(c)) fail(std::string("expected '") + c + "'");
  }

  JsonValue value(int depth) {
    if (depth > kMaxDepth) fail("nesting too deep");
    space();
    if (p_ >= t_.size()) fail("unexpected end of input, expected a value");
    JsonValue v;
    v.offset_ = base_ + p_;
    const char c = t_[p_];
    if (c == '{') {
      ++p_;
      v.type_ = JsonValue::Type::kObject;
      std::set<std::string> keys;
      if (eat('}')) return v;
      do {
        space();
        if (p_ >= t_.size() || t_[p_] != '"') fail("expected a string key");
        std::string k = string();
        if (!keys.insert(k).second) fail("duplicate key \"" + k + "\"");
        expect(':');
        v.object_.emplace_back(std::move(k), value(depth + 1));
      } while (eat(','));
      expect('}');
    } else if (c == '[') {
      ++p_;
      v.type_ = JsonValue::Type::kArray;
      if (eat(']')) return v;
      do v.array_.push_back(value(depth + 1));
      while (eat(','));
      expect(']');
    } else if (c == '"') {
      v.type_ = JsonValue::Type::kString;
      v.string_ = string();
    } else if (t_.substr(p_, 4) == "true") {
      v.type_ = JsonValue::Type::kBool;
      v.bool_ = true;
      p_ += 4;
    } else if (t_.substr(p_, 5) == "false") {
      v.type_ = JsonValue::Type::kBool;
      p_ += 5;
    } else if (t_.substr(p_, 4) == "null") {
      p_ += 4;
    } else if (c == '-' || (c >= '0' && c <= '9')) {
      v.type_ = JsonValue::Type::kNumber;
      v.number_ = number();
    } else {
      const unsigned char u = static_cast<unsigned char>(c);
      if (u >= 0x20 && u < 0x7F) fail(std::string("unexpected character '") + c + "'");
      char hexbyte[8];
      std::snprintf(hexbyte, sizeof hexbyte, "0x%02X", u);
      fail(std::string("unexpected byte ") + hexbyte);
    }
    return v;
  }

  double number() {
    const size_t start = p_;
    if (t_[p_] == '-') ++p_;
    auto digits = [&] {
      size_t d = p_;
      while (p_ < t_.size() && t_[p_] >= '0' && t_[p_] <= '9') ++p_;
      if (p_ == d) fail("expected a digit");
    };
    if (p_ < t_.size() && t_[p_] == '0')
      ++p_;
    else
      digits();
    if (p_ < t_.size() && t_[p_] == '.') {
      ++p_;
      digits();
    }
    if (p_ < t_.size() && (t_[p_] == 'e' || t_[p_] == 'E')) {
      ++p_;
      if (p_ < t_.size() && (t_[p_] == '+' || t_[p_] == '-')) ++p_;
      digits();
    }
    const std::string s(t_.substr(start, p_ - start));
    const double d = std::strtod(s.c_str(), nullptr);
    if (!std::isfinite(d)) fail("number out of range");
    return d;
  }

  static void append_utf8(std::string& out, uint32_t cp) {
    if (cp < 0x80)
      out.push_back(static_cast<char>(cp));
    else if (cp < 0x800) {
      out.push_back(static_cast<char>(0xc0 | (cp >> 6)));
      out.push_back(static_cast<char>(0x80 | (cp & 0x3f)));
    } else if (cp < 0x10000) {
      out.push_back(static_cast<char>(0xe0 | (cp >> 12)));
      out.push_back(static_cast<char>(0x80 | ((cp >> 6) & 0x3f)));
      out.push_back(static_cast<char>(0x80 | (cp & 0x3f)));
    } else {
      out.push_back(static_cast<char>(0xf0 | (cp >> 18)));
      out.push_back(static_cast<char>(0x80 | ((cp >> 12) & 0x3f)));
      out.push_back(static_cast<char>(0x80 | ((cp >> 6) & 0x3f)));
      out.push_back(static_cast<char>(0x80 | (cp & 0x3f)));
    }
  }

  uint32_t hex4() {
    if (p_ + 4 > t_.size()) fail("truncated \\u escape");
    uint32_t v = 0;
    for (int i = 0; i < 4; ++i) {
      const char c = t_[p_++];
      v <<= 4;
      if (c >= '0' && c <= '9')
        v |= static_cast<uint32_t>(c - '0');
      else if (c >= 'a' && c <= 'f')
        v |= static_cast<uint32_t>(c - 'a' + 10);
      else if (c >= 'A' && c <= 'F')
        v |= static_cast<uint32_t>(c - 'A' + 10);
      else
        fail("bad hex digit in \\u escape");
    }
    return v;
  }

  std::string string() {
    ++p_;  // opening quote
    std::string out;
    while (true) {
      if (p_ >= t_.size()) fail("unterminated string");
      const unsigned char c = static_cast<unsigned char>(t_[p_]);
      if (c == '"') {
        ++p_;
        return out;
      }
      if (c < 0x20) fail("control character in a string");
      if (c == '\\')
        escape(out);
      else
        utf8_sequence(out, c);
    }
  }

  // One escape after its backslash: a single character from JSON's table, or \uXXXX (with its
  // surrogate pair).
  void escape(std::string& out) {
    if (++p_ >= t_.size()) fail("unterminated escape");
    const char e = t_[p_++];
    static constexpr std::string_view kFrom = "\"\\/bfnrt", kTo = "\"\\/\b\f\n\r\t";
    if (const size_t k = kFrom.find(e); k != std::string_view::npos) {
      out.push_back(kTo[k]);
      return;
    }
    if (e != 'u') fail("bad escape");
    uint32_t cp = hex4();
    if (cp >= 0xd800 && cp < 0xdc00) {
      if (t_.substr(p_, 2) != "\\u") fail("lone surrogate in \\u escape");
      p_ += 2;
      const uint32_t lo = hex4();
      if (lo < 0xdc00 || lo > 0xdfff) fail("bad surrogate pair");
      cp = 0x10000 + ((cp - 0xd800) << 10) + (lo - 0xdc00);
    } else if (cp >= 0xdc00 && cp <= 0xdfff) {
      fail("lone surrogate in \\u escape");
    }
    append_utf8(out, cp);
  }

  // One UTF-8 character starting with byte c, validated as it is copied.
  void utf8_sequence(std::string& out, unsigned char c) {
    size_t n = c < 0x80 ? 1 : (c & 0xe0) == 0xc0 ? 2 : (c & 0xf0) == 0xe0 ? 3 : (c & 0xf8) == 0xf0 ? 4 : 0;
    if (n == 0 || p_ + n > t_.size()) fail("invalid UTF-8");
    for (size_t k = 1; k < n; ++k)
      if ((static_cast<unsigned char>(t_[p_ + k]) & 0xc0) != 0x80) fail("invalid UTF-8");
    out.append(t_.substr(p_, n));
    p_ += n;
  }

  std::string_view t_;
  const std::string& name_;
  uint64_t base_;
  size_t p_ = 0;
};

JsonValue JsonValue::parse(std::string_view text, const std::string& name, uint64_t base) {
  return JsonParser(text, name, base).document();
}

const JsonValue& JsonValue::required(std::string_view key, const std::string& name) const {
  const JsonValue* v = is(Type::kObject) ? find(key) : nullptr;
  if (v == nullptr)
    throw Error(name + ": byte " + std::to_string(offset_) + ": missing key \"" + std::string(key) + "\"" +
                (is(Type::kObject) ? "" : " (not an object)"));
  return *v;
}

double JsonValue::required_number(std::string_view key, const std::string& name) const {
  const JsonValue& v = required(key, name);
  if (!v.is(Type::kNumber))
    throw Error(name + ": byte " + std::to_string(v.offset_) + ": \"" + std::string(key) + "\" is not a number");
  return v.number();
}

}  // namespace gnnav
