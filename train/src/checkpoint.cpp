#include "gnnav/train/checkpoint.h"

#include <bit>
#include <charconv>
#include <cstring>

#include "gnnav/common/atomic_output.h"
#include "gnnav/common/error.h"
#include "gnnav/common/hash.h"
#include "gnnav/common/json_value.h"
#include "gnnav/common/json_writer.h"
#include "gnnav/models/safetensors.h"

namespace gnnav::train {
namespace {
constexpr const char* kVersion = "1";
const char* const kTensors[] = {"params", "best", "adam_m", "adam_v"};
}  // namespace

std::filesystem::path checkpoint_path(const std::filesystem::path& dir) { return dir / "checkpoint.safetensors"; }

void save_checkpoint(const std::filesystem::path& dir, const TrainingState& s) {
  std::filesystem::create_directories(dir);
  const std::vector<float>* data[] = {&s.params, &s.best, &s.adam_m, &s.adam_v};
  std::vector<models::TensorToWrite> tensors;
  uint64_t h = 0xcbf29ce484222325ull;
  for (size_t i = 0; i < 4; ++i) {
    tensors.push_back({kTensors[i],
                       "F32",
                       {1, static_cast<int64_t>(data[i]->size())},
                       std::string_view(reinterpret_cast<const char*>(data[i]->data()), data[i]->size() * 4)});
    h = fnv1a64(tensors.back().data, h);
  }
  JsonWriter log(0);
  log.begin_array();
  for (const auto& e : s.log)
    log.begin_array().value(e.epoch).value(e.loss).value(e.val_auc).value(e.seconds).end_array();
  log.end_array();
  std::map<std::string, std::string> meta = {{"gnnav_kind", "training_checkpoint"},
                                             {"gnnav_format_version", kVersion},
                                             {"epoch", std::to_string(s.epoch)},
                                             {"stopped", s.stopped ? "1" : "0"},
                                             {"adam_t", std::to_string(s.adam_t)},
                                             {"best_auc_bits", hex64(std::bit_cast<uint64_t>(s.best_auc))},
                                             {"since_best", std::to_string(s.since_best)},
                                             {"best_epoch", std::to_string(s.best_epoch)},
                                             {"log", log.str()},
                                             {"fingerprint", s.fingerprint},
                                             {"gnnav_checksum", hex64(h)}};
  for (size_t i = 0; i < 4; ++i) meta["rng" + std::to_string(i)] = hex64(s.rng[i]);
  write_file_atomically(checkpoint_path(dir), models::serialize_safetensors(tensors, meta));
}

std::optional<TrainingState> load_checkpoint(const std::filesystem::path& dir) {
  const auto path = checkpoint_path(dir);
  if (!std::filesystem::exists(path)) return std::nullopt;
  const std::string name = path.string();
  const std::string bytes = read_whole_file(path);
  const auto f = models::parse_safetensors(bytes, name);
  auto fail = [&](const std::string& what) -> void { throw Error(name + ": " + what); };
  auto meta = [&](const char* key) -> const std::string& {
    const auto it = f.metadata.find(key);
    if (it == f.metadata.end()) fail(std::string("not a gnnav training checkpoint: no ") + key);
    return it->second;
  };
  if (meta("gnnav_kind") != "training_checkpoint") fail("not a training checkpoint");
  if (meta("gnnav_format_version") != kVersion)
    fail("checkpoint version " + meta("gnnav_format_version") + ", this gnnav reads " + kVersion);
  auto integer = [&](const char* key) {
    const std::string& v = meta(key);
    long long out = 0;
    const auto [p, ec] = std::from_chars(v.data(), v.data() + v.size(), out);
    if (ec != std::errc() || p != v.data() + v.size()) fail(std::string("bad integer ") + key);
    return out;
  };
  auto hex = [&](const std::string& key) {
    const std::string& v = meta(key.c_str());
    uint64_t out = 0;
    const auto [p, ec] = std::from_chars(v.data(), v.data() + v.size(), out, 16);
    if (ec != std::errc() || p != v.data() + v.size()) fail("bad hex " + key);
    return out;
  };
  TrainingState s;
  s.epoch = static_cast<int>(integer("epoch"));
  s.stopped = integer("stopped") != 0;
  s.adam_t = static_cast<long>(integer("adam_t"));
  s.since_best = static_cast<int>(integer("since_best"));
  s.best_epoch = static_cast<int>(integer("best_epoch"));
  s.best_auc = std::bit_cast<double>(hex("best_auc_bits"));  // bit for bit: early stopping compares it
  for (size_t i = 0; i < 4; ++i) s.rng[i] = hex("rng" + std::to_string(i));
  s.fingerprint = meta("fingerprint");
  const auto log = JsonValue::parse(meta("log"), name + " (log)");
  if (!log.is(JsonValue::Type::kArray)) fail("bad log");
  for (const auto& e : log.array()) {
    if (!e.is(JsonValue::Type::kArray) || e.array().size() != 4) fail("bad log entry");
    for (const auto& x : e.array())
      if (!x.is(JsonValue::Type::kNumber)) fail("bad log entry");
    s.log.push_back(
        {static_cast<int>(e.array()[0].number()), e.array()[1].number(), e.array()[2].number(), e.array()[3].number()});
  }
  std::vector<float>* out[] = {&s.params, &s.best, &s.adam_m, &s.adam_v};
  uint64_t h = 0xcbf29ce484222325ull;
  for (size_t i = 0; i < 4; ++i) {
    const auto it = f.tensors.find(kTensors[i]);
    if (it == f.tensors.end() || it->second.dtype != "F32" || it->second.shape.size() != 2 || it->second.shape[0] != 1)
      fail(std::string("missing or malformed tensor ") + kTensors[i]);
    out[i]->resize(static_cast<size_t>(it->second.shape[1]));
    std::memcpy(out[i]->data(), it->second.data.data(), it->second.data.size());
    h = fnv1a64(it->second.data, h);
  }
  if (hex64(h) != meta("gnnav_checksum")) fail("checksum mismatch: the checkpoint is corrupted");
  return s;
}

}  // namespace gnnav::train
