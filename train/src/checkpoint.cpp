#include "gnnav/train/checkpoint.h"

#include <array>
#include <bit>
#include <charconv>
#include <cstring>
#include <map>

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
constexpr uint64_t kChecksumBasis = 0xcbf29ce484222325ull;  // FNV-1a's offset basis

// The state's tensors, in kTensors' order.
std::array<const std::vector<float>*, 4> checkpoint_tensors(const TrainingState& s) {
  return {&s.params.values, &s.best, &s.adam.m, &s.adam.v};
}

std::string checkpoint_log_json(const std::vector<EpochLog>& entries) {
  JsonWriter log(0);
  log.begin_array();
  for (const auto& e : entries)
    log.begin_array().value(e.epoch).value(e.loss).value(e.val_auc).value(e.seconds).end_array();
  log.end_array();
  return log.str();
}

// A checkpoint's metadata, read with the file's name in every error.
class CheckpointMetadata {
 public:
  CheckpointMetadata(const std::map<std::string, std::string>& m, const std::string& name) : m_(m), name_(name) {}
  [[noreturn]] void fail(const std::string& what) const { throw Error(name_ + ": " + what); }
  const std::string& text(const std::string& key) const {
    const auto it = m_.find(key);
    if (it == m_.end()) fail("not a gnnav training checkpoint: no " + key);
    return it->second;
  }
  long long integer(const std::string& key) const {
    const std::string& v = text(key);
    long long out = 0;
    const auto [p, ec] = std::from_chars(v.data(), v.data() + v.size(), out);
    if (ec != std::errc() || p != v.data() + v.size()) fail("bad integer " + key);
    return out;
  }
  uint64_t hex(const std::string& key) const {
    const std::string& v = text(key);
    uint64_t out = 0;
    const auto [p, ec] = std::from_chars(v.data(), v.data() + v.size(), out, 16);
    if (ec != std::errc() || p != v.data() + v.size()) fail("bad hex " + key);
    return out;
  }

 private:
  const std::map<std::string, std::string>& m_;
  const std::string& name_;
};

std::vector<EpochLog> read_checkpoint_log(const CheckpointMetadata& meta, const std::string& name) {
  const auto log = JsonValue::parse(meta.text("log"), name + " (log)");
  if (!log.is(JsonValue::Type::kArray)) meta.fail("bad log");
  std::vector<EpochLog> out;
  for (const auto& e : log.array()) {
    if (!e.is(JsonValue::Type::kArray) || e.array().size() != 4) meta.fail("bad log entry");
    for (const auto& x : e.array())
      if (!x.is(JsonValue::Type::kNumber)) meta.fail("bad log entry");
    out.push_back(
        {static_cast<int>(e.array()[0].number()), e.array()[1].number(), e.array()[2].number(), e.array()[3].number()});
  }
  return out;
}

// Reads the four tensors into the state and checks them against the stored checksum.
void read_checkpoint_tensors(const models::SafetensorsFile& f, const CheckpointMetadata& meta, TrainingState& s) {
  std::vector<float>* out[] = {&s.params.values, &s.best, &s.adam.m, &s.adam.v};
  uint64_t h = kChecksumBasis;
  for (size_t i = 0; i < 4; ++i) {
    const auto it = f.tensors.find(kTensors[i]);
    if (it == f.tensors.end() || it->second.dtype != "F32" || it->second.shape.size() != 2 || it->second.shape[0] != 1)
      meta.fail(std::string("missing or malformed tensor ") + kTensors[i]);
    out[i]->resize(static_cast<size_t>(it->second.shape[1]));
    std::memcpy(out[i]->data(), it->second.data.data(), it->second.data.size());
    h = fnv1a64(it->second.data, h);
  }
  if (hex64(h) != meta.text("gnnav_checksum")) meta.fail("checksum mismatch: the checkpoint is corrupted");
}

}  // namespace

std::filesystem::path checkpoint_path(const std::filesystem::path& dir) { return dir / "checkpoint.safetensors"; }

void save_checkpoint(const std::filesystem::path& dir, const TrainingState& s) {
  std::filesystem::create_directories(dir);
  const auto data = checkpoint_tensors(s);
  std::vector<models::TensorToWrite> tensors;
  uint64_t h = kChecksumBasis;
  for (size_t i = 0; i < 4; ++i) {
    tensors.push_back({kTensors[i],
                       "F32",
                       {1, static_cast<int64_t>(data[i]->size())},
                       std::string_view(reinterpret_cast<const char*>(data[i]->data()), data[i]->size() * 4)});
    h = fnv1a64(tensors.back().data, h);
  }
  std::map<std::string, std::string> meta = {{"gnnav_kind", "training_checkpoint"},
                                             {"gnnav_format_version", kVersion},
                                             {"epoch", std::to_string(s.epoch)},
                                             {"stopped", s.stopped ? "1" : "0"},
                                             {"adam_t", std::to_string(s.adam.t)},
                                             {"best_auc_bits", hex64(std::bit_cast<uint64_t>(s.best_auc))},
                                             {"since_best", std::to_string(s.since_best)},
                                             {"best_epoch", std::to_string(s.best_epoch)},
                                             {"log", checkpoint_log_json(s.log)},
                                             {"fingerprint", s.fingerprint},
                                             {"gnnav_checksum", hex64(h)}};
  const auto rng = s.rng.state();
  for (size_t i = 0; i < 4; ++i) meta["rng" + std::to_string(i)] = hex64(rng[i]);
  write_file_atomically(checkpoint_path(dir), models::serialize_safetensors(tensors, meta));
}

bool load_checkpoint(const std::filesystem::path& dir, TrainingState& s) {
  const auto path = checkpoint_path(dir);
  if (!std::filesystem::exists(path)) return false;
  const std::string name = path.string();
  const std::string bytes = read_whole_file(path);
  const auto f = models::parse_safetensors(bytes, name);
  const CheckpointMetadata meta(f.metadata, name);
  if (meta.text("gnnav_kind") != "training_checkpoint") meta.fail("not a training checkpoint");
  if (meta.text("gnnav_format_version") != kVersion)
    meta.fail("checkpoint version " + meta.text("gnnav_format_version") + ", this gnnav reads " + kVersion);
  s.epoch = static_cast<int>(meta.integer("epoch"));
  s.stopped = meta.integer("stopped") != 0;
  s.adam.t = static_cast<long>(meta.integer("adam_t"));
  s.since_best = static_cast<int>(meta.integer("since_best"));
  s.best_epoch = static_cast<int>(meta.integer("best_epoch"));
  s.best_auc = std::bit_cast<double>(meta.hex("best_auc_bits"));  // bit for bit: early stopping compares it
  std::array<uint64_t, 4> rng{};
  for (size_t i = 0; i < 4; ++i) rng[i] = meta.hex("rng" + std::to_string(i));
  s.rng = Rng::from_state(rng);
  s.fingerprint = meta.text("fingerprint");
  s.log = read_checkpoint_log(meta, name);
  read_checkpoint_tensors(f, meta, s);
  return true;
}

}  // namespace gnnav::train
