// libFuzzer target: the `gnnav serve` protocol. The input is a stream of request lines, fed to
// a fresh server with the tiny fixture model (GNNAV_FUZZ_MODEL) through the same stream loop
// the command uses, with a small line limit so oversized lines are exercised too. Every answer
// must be exactly one line of JSON with "ok".
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "gnnav/common/json_value.h"
#include "gnnav/serve/serve_protocol.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const char* model = std::getenv("GNNAV_FUZZ_MODEL");
  if (model == nullptr) {
    std::fprintf(stderr, "set GNNAV_FUZZ_MODEL to a model file (tests/fixtures/models/tiny.safetensors)\n");
    std::abort();
  }
  gnnav::serve::ServeOptions options;
  options.model = model;
  options.allow_save = false;  // save_memory would write wherever a fuzzed path points
  gnnav::serve::ServeProtocol protocol(options);
  std::FILE* in = fmemopen(const_cast<uint8_t*>(data), size, "r");
  if (size == 0 || in == nullptr) {
    if (in != nullptr) std::fclose(in);
    return 0;
  }
  char* out_buf = nullptr;
  size_t out_size = 0;
  std::FILE* out = open_memstream(&out_buf, &out_size);
  gnnav::serve::serve_stream(protocol, in, out, 4096);
  std::fclose(in);
  std::fclose(out);
  const std::string answers(out_buf, out_size);
  std::free(out_buf);
  size_t begin = 0;
  while (begin < answers.size()) {
    const size_t end = answers.find('\n', begin);
    if (end == std::string::npos) std::abort();  // an answer without its newline
    const auto v = gnnav::JsonValue::parse(answers.substr(begin, end - begin), "answer");
    if (v.find("ok") == nullptr) std::abort();
    begin = end + 1;
  }
  return 0;
}
