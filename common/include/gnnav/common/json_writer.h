#pragma once
// A small streaming JSON writer for reports and summaries (simdjson, our parser, only reads).
// Keys keep the order they are written in, so reports diff cleanly. Numbers are printed in the
// shortest form that reads back to the same value (std::to_chars): a double 0.1 as 0.1, and a
// float 0.9 as 0.9, not as the double it widens to (0.89999997615814209). NaN and Inf, which
// JSON cannot hold, become null.
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace gnnav {

class JsonWriter {
 public:
  explicit JsonWriter(int indent = 2) : indent_(indent) {}

  JsonWriter& begin_object();
  JsonWriter& end_object();
  JsonWriter& begin_array();
  JsonWriter& end_array();
  JsonWriter& key(std::string_view k);

  JsonWriter& value(std::string_view s);
  JsonWriter& value(const char* s) { return value(std::string_view(s)); }
  JsonWriter& value(const std::string& s) { return value(std::string_view(s)); }
  JsonWriter& value(bool b);
  JsonWriter& value(double d);
  JsonWriter& value(float f);
  JsonWriter& value(int64_t i);
  JsonWriter& value(uint64_t u);
  JsonWriter& value(int i) { return value(static_cast<int64_t>(i)); }
  JsonWriter& value(unsigned u) { return value(static_cast<uint64_t>(u)); }
  JsonWriter& value(long long i) { return value(static_cast<int64_t>(i)); }
  JsonWriter& value(unsigned long long u) { return value(static_cast<uint64_t>(u)); }
  JsonWriter& null();
  // Inserts already-serialised JSON as a value (e.g. a config produced elsewhere).
  JsonWriter& raw(std::string_view json);

  template <class T>
  JsonWriter& field(std::string_view k, const T& v) {
    key(k);
    return value(v);
  }

  // The document; valid once every object and array is closed.
  const std::string& str() const { return out_; }

  static void escape_to(std::string& out, std::string_view s);

 private:
  void before_value();
  void newline();
  std::string out_;
  std::vector<bool> first_;  // per open container: nothing written in it yet
  std::vector<bool> is_object_;
  bool after_key_ = false;
  int indent_;
};

}  // namespace gnnav
