#include "gnnav/models/safetensors.h"

#include <algorithm>
#include <bit>
#include <cstring>

#include "gnnav/common/error.h"
#include "gnnav/common/hash.h"
#include "gnnav/common/json_value.h"
#include "gnnav/common/json_writer.h"

namespace gnnav::models {

static_assert(std::endian::native == std::endian::little, "safetensors data is little-endian");

size_t dtype_size(std::string_view d) {
  if (d == "F64" || d == "I64" || d == "U64") return 8;
  if (d == "F32" || d == "I32" || d == "U32") return 4;
  if (d == "F16" || d == "BF16" || d == "I16" || d == "U16") return 2;
  if (d == "U8" || d == "I8" || d == "BOOL") return 1;
  return 0;
}

int64_t TensorView::elements() const {
  int64_t n = 1;
  for (int64_t s : shape) n *= s;
  return n;
}

std::string serialize_safetensors(const std::vector<TensorToWrite>& tensors,
                                  const std::map<std::string, std::string>& metadata) {
  JsonWriter j(0);
  j.begin_object();
  if (!metadata.empty()) {
    j.key("__metadata__").begin_object();
    for (const auto& [k, v] : metadata) j.field(k, v);
    j.end_object();
  }
  uint64_t offset = 0;
  for (const auto& t : tensors) {
    j.key(t.name).begin_object().field("dtype", t.dtype).key("shape").begin_array();
    for (int64_t s : t.shape) j.value(s);
    j.end_array()
        .key("data_offsets")
        .begin_array()
        .value(offset)
        .value(offset + t.data.size())
        .end_array()
        .end_object();
    offset += t.data.size();
  }
  j.end_object();
  std::string header = j.str();
  while ((8 + header.size()) % 8 != 0) header.push_back(' ');
  const uint64_t n = header.size();
  std::string out(8, '\0');
  std::memcpy(out.data(), &n, 8);
  out += header;
  out.reserve(out.size() + offset);
  for (const auto& t : tensors) out.append(t.data);
  return out;
}

SafetensorsFile parse_safetensors(std::string_view bytes, const std::string& name) {
  auto fail = [&](uint64_t at, const std::string& what) {
    throw Error(name + ": byte " + std::to_string(at) + ": " + what);
  };
  if (bytes.size() < 8) fail(0, "file too short for the 8-byte header length (truncated?)");
  uint64_t n = 0;
  std::memcpy(&n, bytes.data(), 8);
  if (n < 2 || n > bytes.size() - 8 || n > (uint64_t{100} << 20))
    fail(0, "header length " + std::to_string(n) + " does not fit in the file of " + std::to_string(bytes.size()) +
                " bytes");
  const JsonValue h = JsonValue::parse(bytes.substr(8, n), name, 8);
  if (!h.is(JsonValue::Type::kObject)) fail(8, "the header must be a JSON object");
  SafetensorsFile f;
  f.data_offset = 8 + n;
  const std::string_view data = bytes.substr(8 + n);
  std::vector<std::pair<uint64_t, uint64_t>> ranges;
  for (const auto& [key, v] : h.object()) {
    const uint64_t at = v.offset();
    if (key == "__metadata__") {
      if (!v.is(JsonValue::Type::kObject)) fail(at, "__metadata__ must be an object");
      for (const auto& [mk, mv] : v.object()) {
        if (!mv.is(JsonValue::Type::kString)) fail(mv.offset(), "__metadata__ values must be strings");
        f.metadata[mk] = mv.string();
      }
      continue;
    }
    if (!v.is(JsonValue::Type::kObject)) fail(at, "tensor " + key + ": expected an object");
    const JsonValue *dt = v.find("dtype"), *shape = v.find("shape"), *offs = v.find("data_offsets");
    if (dt == nullptr || !dt->is(JsonValue::Type::kString)) fail(at, "tensor " + key + ": missing string \"dtype\"");
    const size_t width = dtype_size(dt->string());
    if (width == 0) fail(dt->offset(), "tensor " + key + ": unknown dtype \"" + dt->string() + "\"");
    if (shape == nullptr || !shape->is(JsonValue::Type::kArray) || shape->array().size() > 8)
      fail(at, "tensor " + key + ": \"shape\" must be an array of at most 8 sizes");
    if (offs == nullptr || !offs->is(JsonValue::Type::kArray) || offs->array().size() != 2)
      fail(at, "tensor " + key + ": \"data_offsets\" must be [begin, end]");
    TensorView t;
    t.dtype = dt->string();
    uint64_t elements = 1;
    for (const JsonValue& s : shape->array()) {
      if (!s.is(JsonValue::Type::kNumber) || s.number() < 0 || s.number() > 1e12 ||
          s.number() != static_cast<double>(static_cast<int64_t>(s.number())))
        fail(s.offset(), "tensor " + key + ": a shape entry must be a non-negative integer");
      t.shape.push_back(static_cast<int64_t>(s.number()));
      elements *= static_cast<uint64_t>(t.shape.back());
      if (elements > (uint64_t{1} << 40)) fail(s.offset(), "tensor " + key + ": too many elements");
    }
    uint64_t o[2];
    for (int i = 0; i < 2; ++i) {
      const JsonValue& x = offs->array()[static_cast<size_t>(i)];
      // Range first: converting a double outside uint64's range is undefined behaviour.
      if (!x.is(JsonValue::Type::kNumber) || !(x.number() >= 0 && x.number() <= 1e15) ||
          x.number() != static_cast<double>(static_cast<uint64_t>(x.number())))
        fail(x.offset(), "tensor " + key + ": data offsets must be non-negative integers");
      o[i] = static_cast<uint64_t>(x.number());
    }
    if (o[1] < o[0] || o[1] > data.size())
      fail(offs->offset(), "tensor " + key + ": data_offsets [" + std::to_string(o[0]) + ", " + std::to_string(o[1]) +
                               "] lie outside the " + std::to_string(data.size()) + " data bytes");
    if (o[1] - o[0] != elements * width)
      fail(offs->offset(), "tensor " + key + ": " + std::to_string(o[1] - o[0]) + " bytes for a shape of " +
                               std::to_string(elements) + " " + t.dtype + " elements");
    t.data = data.substr(o[0], o[1] - o[0]);
    ranges.emplace_back(o[0], o[1]);
    f.tensors.emplace(key, std::move(t));
  }
  std::sort(ranges.begin(), ranges.end());
  uint64_t expect = 0;
  for (const auto& [b, e] : ranges) {
    if (b < expect) fail(f.data_offset + b, "tensor data ranges overlap");
    if (b > expect) fail(f.data_offset + expect, "a gap in the tensor data");
    expect = e;
  }
  if (expect != data.size()) fail(f.data_offset + expect, "bytes after the last tensor");
  return f;
}

void read_f32_tensor(const SafetensorsFile& f, const std::string& name, const std::string& tensor, int64_t rows,
                     int64_t cols, float* out, uint64_t& hash) {
  const auto it = f.tensors.find(tensor);
  if (it == f.tensors.end()) throw Error(name + ": missing tensor " + tensor);
  const TensorView& t = it->second;
  if (t.dtype != "F32") throw Error(name + ": tensor " + tensor + " is " + t.dtype + ", expected F32");
  if (t.shape != std::vector<int64_t>{rows, cols})
    throw Error(name + ": tensor " + tensor + " has the wrong shape (expected [" + std::to_string(rows) + ", " +
                std::to_string(cols) + "])");
  std::memcpy(out, t.data.data(), t.data.size());
  hash = fnv1a64(t.data, hash);
}

}  // namespace gnnav::models
