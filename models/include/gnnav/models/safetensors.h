#pragma once
// The safetensors format (Hugging Face): an 8-byte little-endian header length N, N bytes of
// JSON header, then the raw little-endian row-major tensor data.
//   {"__metadata__": {"key": "string value", ...},
//    "tensor.name": {"dtype": "F32", "shape": [rows, cols], "data_offsets": [begin, end]}, ...}
// Offsets are relative to the end of the header; tensors tile the data with no gaps or
// overlaps. Readers elsewhere (Python's json + numpy, the safetensors library) read our files.
#include <cstdint>
#include <map>
#include <string>
#include <string_view>
#include <vector>

namespace gnnav::models {

struct TensorView {
  std::string dtype;  // "F32", "F64", "I32", "I64", "U8", ...
  std::vector<int64_t> shape;
  std::string_view data;  // into the file's bytes
  int64_t elements() const;
};

struct SafetensorsFile {
  std::map<std::string, std::string> metadata;
  std::map<std::string, TensorView> tensors;
  uint64_t data_offset = 0;  // where the tensor data starts in the file
};

struct TensorToWrite {
  std::string name, dtype;
  std::vector<int64_t> shape;
  std::string_view data;  // exactly elements * dtype size bytes
};

// The file's bytes. Tensors are written in the order given; the header is padded with spaces
// to a multiple of 8 bytes so the data is aligned.
std::string serialize_safetensors(const std::vector<TensorToWrite>& tensors,
                                  const std::map<std::string, std::string>& metadata);

// Parses and validates the header against the file: the length, the JSON, known dtypes,
// shapes against sizes, offsets inside the data, no overlaps or gaps. Throws gnnav::Error
// ("NAME: byte N: ...") on any problem; the views point into `bytes`.
SafetensorsFile parse_safetensors(std::string_view bytes, const std::string& name);

size_t dtype_size(std::string_view dtype);  // 0 when unknown

// Copies the F32 tensor `tensor` of shape [rows, cols] into `out` and folds its bytes into the
// FNV-1a checksum `hash` (how gnnav's model files checksum their data). Throws gnnav::Error
// ("NAME: ...") when it is missing, of another dtype or of another shape.
void read_f32_tensor(const SafetensorsFile& file, const std::string& name, const std::string& tensor, int64_t rows,
                     int64_t cols, float* out, uint64_t& hash);

}  // namespace gnnav::models
