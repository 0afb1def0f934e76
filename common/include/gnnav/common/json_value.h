#pragma once
// A small, strict JSON reader, beside the writer (json_writer.h): the model file's header and
// config, the serve protocol's requests, and the reports one command reads back from another
// (report_schema.h). The runtime links no
// JSON library (its core depends on Eigen only), and these documents are a few kilobytes, so a
// plain recursive-descent parser is the right size: it checks everything, limits nesting and
// sizes, and every error names the byte offset.
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace gnnav {

class JsonValue {
 public:
  enum class Type { kNull, kBool, kNumber, kString, kArray, kObject };
  Type type() const { return type_; }
  bool is(Type t) const { return type_ == t; }
  bool boolean() const { return bool_; }
  double number() const { return number_; }
  const std::string& string() const { return string_; }
  const std::vector<JsonValue>& array() const { return array_; }
  // Members in document order (duplicate keys are an error when parsing).
  const std::vector<std::pair<std::string, JsonValue>>& object() const { return object_; }
  const JsonValue* find(std::string_view key) const;
  // A member a schema requires (report readers): throws gnnav::Error("NAME: byte N: missing key
  // \"KEY\"" or "... \"KEY\" is not a number") naming the document and where the object starts.
  const JsonValue& required(std::string_view key, const std::string& name) const;
  double required_number(std::string_view key, const std::string& name) const;
  uint64_t offset() const { return offset_; }  // where the value starts in the document

  // Throws gnnav::Error("NAME: byte N: ...") on anything that is not a single JSON value.
  // `base` is added to every offset (the document's position in its file).
  static JsonValue parse(std::string_view text, const std::string& name, uint64_t base = 0);

 private:
  friend class JsonParser;
  Type type_ = Type::kNull;
  bool bool_ = false;
  double number_ = 0;
  std::string string_;
  std::vector<JsonValue> array_;
  std::vector<std::pair<std::string, JsonValue>> object_;
  uint64_t offset_ = 0;
};

}  // namespace gnnav
