#pragma once
// The `gnnav serve` protocol: the runtime behind JSON lines, one request per line and one
// response per line, in order (docs/serve.md). A library of its own so that the command, the
// fuzz target and the soak test drive the very same code.
#include <cstdio>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "gnnav/runtime/label_mapper.h"

namespace gnnav::serve {

struct ServeOptions {
  std::string model;                   // the .safetensors from gnnav train (required)
  std::string vectors;                 // word-vector cache for zero-shot label mapping; empty: none
  runtime::LabelMapperOptions labels;  // how detector labels map (alias lists, AI2-THOR 5.0 names)
  bool allow_save = true;              // save_memory may write files (the fuzz target turns it off)
};

class ServeProtocol {
 public:
  // Loads the model; throws gnnav::Error when it cannot.
  explicit ServeProtocol(const ServeOptions& options);
  ~ServeProtocol();
  ServeProtocol(const ServeProtocol&) = delete;
  ServeProtocol& operator=(const ServeProtocol&) = delete;

  // Answers one request line (without its newline). Never throws for a bad request: the
  // answer is then {"ok":false,"error":...}. Always one line of JSON.
  std::string handle(std::string_view line);

 private:
  class Impl;
  std::unique_ptr<Impl> impl_;
};

// Why serve_stream returned.
enum class StreamEnd { kInputClosed, kOutputClosed };

// Reads requests from `in` until it closes and answers each on `out`, flushing after every
// answer. Lines are read in bounded pieces: one longer than max_line bytes is skipped and
// refused, so an endless line cannot exhaust memory. A last line cut off by the end of input is
// answered with an error. Returns kOutputClosed as soon as an answer cannot be written (the
// client is gone); the caller should ignore SIGPIPE so that this is an error, not a signal.
StreamEnd serve_stream(ServeProtocol& protocol, std::FILE* in, std::FILE* out,
                       std::size_t max_line = std::size_t{1} << 20);

}  // namespace gnnav::serve
