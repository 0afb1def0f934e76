#pragma once
// The fast path of the Visual Genome reader: one image read with simdjson's On-Demand API.
//
// The DOM parser materialises every value of an image (boxes, ids, merged ids) before the reader
// looks at the five strings it counts; that tape was the largest cost of the parse. This reader
// walks the image once, unescapes only the names, predicates and synsets, and checks every other
// value in place (a number's grammar, a literal's spelling) without converting it.
//
// It is a fast path, not a second definition of the format. It accepts an image only when the
// image is well formed and every relationship in it is usable; for anything else (a syntax
// error, a record the DOM reader would skip, a duplicate key, an escaped key, a number it does
// not check by itself) it returns false, and the caller re-reads the image with the DOM reader,
// whose messages, skip counts and interning order stay the one definition. So the two paths give
// the same table byte for byte by construction.
#include <cstddef>
#include <memory>
#include <string_view>
#include <vector>

namespace gnnav::dataset {

// One accepted image's relationships, as views into the reader's buffers (valid until the next
// read()). The synsets keep the order in which the DOM reader would intern them.
struct ImageRecords {
  struct Row {
    std::string_view subject, object, predicate;
    std::string_view subject_synset, object_synset;  // empty: none
    bool object_synset_first = false;                // the "object" key came before "subject"
  };
  std::vector<Row> rows;
};

class OnDemandImageReader {
 public:
  OnDemandImageReader();
  ~OnDemandImageReader();
  OnDemandImageReader(const OnDemandImageReader&) = delete;
  OnDemandImageReader& operator=(const OnDemandImageReader&) = delete;

  // Reads the image in p[0, len); `capacity` ≥ len + simdjson::SIMDJSON_PADDING bytes are
  // readable from p. True when the image is accepted (records() holds it); false means "ask the
  // DOM reader", never that the input is wrong.
  bool read(const char* p, size_t len, size_t capacity);
  const ImageRecords& records() const { return records_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  ImageRecords records_;
};

// True when `token` is a JSON number the fast path may accept without converting it: the JSON
// grammar, at most 18 integer digits and no exponent (longer ones go to the DOM reader, which
// knows simdjson's limits).
bool is_plain_json_number(std::string_view token);
// The same answer, faster, for a token with 16 readable bytes from token.data() on (inside a
// simdjson-padded buffer, as the reader's tokens are).
bool is_plain_json_number_padded(std::string_view token);

}  // namespace gnnav::dataset
