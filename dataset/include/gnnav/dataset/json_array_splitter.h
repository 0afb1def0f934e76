#pragma once
// Finds the elements of a top-level JSON array in a byte stream, incrementally, so that a 700 MB
// relationships.json can be parsed one image at a time in a small rolling buffer.
//
// Why not simdjson alone: simdjson parses a whole document at once (its structural index would
// be larger than the file itself), and the iterate_many of Debian 12's simdjson 3.0.1 cannot
// stream the comma-separated elements of an array. So this scanner only tracks what it must,
// string state and bracket depth, and hands each element's byte range to simdjson, which does
// the real validation. On x86-64 it looks at 64 bytes at a time (AVX2's compares, a carry-less
// multiply for the string mask and POPCNT in the default x86-64-v3 build; SSE2 in a baseline
// one) and skips every block that cannot hold a top-level comma; blocks with backslashes take
// the byte-wise path. It runs on the thread the parsers wait for, so its speed is wall time.
//
// It checks the top-level shape only ('[' first, elements separated by commas, ']' last,
// nothing after). A range it hands out may still be invalid JSON inside; simdjson says so.
#include <cstddef>
#include <cstdint>
#include <functional>

#include "gnnav/common/error.h"

namespace gnnav::dataset {

// A top-level structure error; the message starts with "byte N:" and the caller adds the file.
class JsonStructureError : public Error {
 public:
  using Error::Error;
};

class JsonArraySplitter {
 public:
  // Called with the absolute byte range [begin, end) of one element, untrimmed, and whether the
  // range ends at the closing ']'. A range of only whitespace before ']' means an empty array
  // (when it is the first) or a trailing comma.
  using ElementFn = std::function<void(uint64_t begin, uint64_t end, bool at_close)>;

  // Scans `data[0, len)`, the stream's bytes at absolute offsets [offset, offset + len). Calls
  // follow one another without gaps. Throws JsonStructureError on a top-level structure error.
  void scan(const char* data, size_t len, uint64_t offset, const ElementFn& on_element);

  // After the last byte: throws if the array was never opened or not closed.
  void finish(uint64_t total_bytes) const;

  // Where the element being scanned begins: bytes from here on must stay available.
  uint64_t pending_begin() const { return elem_begin_; }
  bool closed() const { return phase_ == Phase::kAfter; }
  uint64_t elements() const { return elements_; }

 private:
  enum class Phase : uint8_t { kBefore, kInArray, kAfter };
  // Handles one byte outside a string at absolute offset `pos`.
  void structural(char c, uint64_t pos, const ElementFn& on_element);
  void scalar(const char* data, size_t from, size_t to, uint64_t offset, const ElementFn& on_element);

  Phase phase_ = Phase::kBefore;
  bool in_string_ = false;
  bool escaped_ = false;
  uint64_t depth_ = 0;
  uint64_t elem_begin_ = 0;
  uint64_t elements_ = 0;
  uint64_t open_offset_ = 0;
};

}  // namespace gnnav::dataset
