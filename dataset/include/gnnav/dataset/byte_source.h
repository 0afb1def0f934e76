#pragma once
// Where the bytes of an input come from: a plain file, a gzip stream, the one JSON entry of an
// official .zip, or memory (the embedded sample). Everything is read sequentially in chunks, so
// the whole input is never resident at once, compressed or not.
#include <cstdint>
#include <memory>
#include <string>

namespace gnnav::dataset {

class ByteSource {
 public:
  virtual ~ByteSource() = default;
  // Reads up to `capacity` bytes; 0 means the end. Throws gnnav::Error on I/O or codec errors.
  virtual size_t read(char* out, size_t capacity) = 0;
  // For progress: how far through the input we are, and its total, in the same unit (bytes on
  // disk for compressed inputs, since their decompressed size may be unknown).
  virtual uint64_t progress_done() const = 0;
  virtual uint64_t progress_total() const = 0;
  // How positions are described in messages ("" for plain files, " of the decompressed JSON").
  virtual std::string offset_note() const { return ""; }
  // The name used in messages.
  virtual const std::string& name() const = 0;
};

// Opens `path`, choosing the decoder by content (gzip and zip magic numbers), not only by the
// extension. Throws gnnav::Error naming the file when it cannot be opened or is an empty zip.
std::unique_ptr<ByteSource> open_byte_source(const std::string& path);

// A source over bytes owned elsewhere (which must outlive the source).
std::unique_ptr<ByteSource> memory_byte_source(const char* data, size_t size, std::string name);

}  // namespace gnnav::dataset
