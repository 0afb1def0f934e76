#include "gnnav/models/word_vectors.h"

#include <cmath>
#include <cstring>

#include "gnnav/common/atomic_output.h"
#include "gnnav/common/error.h"
#include "gnnav/common/hash.h"
#include "gnnav/common/random.h"

namespace gnnav::models {

namespace {
constexpr char kMagic[8] = {'G', 'N', 'N', 'A', 'V', 'W', 'V', '1'};
constexpr size_t kHeader = 32;
}  // namespace

void WordVectors::build_index() {
  index_.clear();
  index_.reserve(words_.size());
  double norm_sum = 0;
  for (uint32_t i = 0; i < words_.size(); ++i) {
    index_.emplace(words_[i], i);
    double n = 0;
    for (int k = 0; k < dim_; ++k) n += double(vectors_[size_t(i) * dim_ + k]) * vectors_[size_t(i) * dim_ + k];
    norm_sum += std::sqrt(n);
  }
  mean_norm_ = words_.empty() ? 1.0f : static_cast<float>(norm_sum / static_cast<double>(words_.size()));
}

WordVectors WordVectors::from_rows(int dim, std::vector<std::string> words, std::vector<float> vectors) {
  if (dim <= 0 || vectors.size() != words.size() * static_cast<size_t>(dim))
    throw Error("word vectors: sizes do not match");
  WordVectors w;
  w.dim_ = dim;
  w.words_ = std::move(words);
  w.vectors_ = std::move(vectors);
  const std::string bytes = w.serialize();
  std::memcpy(&w.hash_, bytes.data() + 24, 8);
  w.source_ = "memory";
  w.build_index();
  return w;
}

std::string WordVectors::serialize() const {
  std::string body(reinterpret_cast<const char*>(vectors_.data()), vectors_.size() * sizeof(float));
  std::vector<uint64_t> offsets{0};
  std::string blob;
  for (const auto& s : words_) {
    blob += s;
    offsets.push_back(blob.size());
  }
  body.append(reinterpret_cast<const char*>(offsets.data()), offsets.size() * 8);
  body += blob;
  std::string out(kHeader, '\0');
  std::memcpy(out.data(), kMagic, 8);
  const uint32_t version = 1, d = static_cast<uint32_t>(dim_);
  const uint64_t count = words_.size(), h = fnv1a64(body);
  std::memcpy(out.data() + 8, &version, 4);
  std::memcpy(out.data() + 12, &d, 4);
  std::memcpy(out.data() + 16, &count, 8);
  std::memcpy(out.data() + 24, &h, 8);
  return out + body;
}

WordVectors WordVectors::load(const std::filesystem::path& path) {
  const std::string bytes = read_whole_file(path);
  const std::string name = path.string();
  auto fail = [&](uint64_t at, const std::string& what) {
    throw Error(name + ": byte " + std::to_string(at) + ": " + what);
  };
  if (bytes.size() < kHeader || std::memcmp(bytes.data(), kMagic, 8) != 0)
    fail(0, "not a gnnav word-vector file (magic \"GNNAVWV1\"); make one with `gnnav embeddings import`");
  uint32_t version = 0, dim = 0;
  uint64_t count = 0, h = 0;
  std::memcpy(&version, bytes.data() + 8, 4);
  std::memcpy(&dim, bytes.data() + 12, 4);
  std::memcpy(&count, bytes.data() + 16, 8);
  std::memcpy(&h, bytes.data() + 24, 8);
  if (version != 1) fail(8, "version " + std::to_string(version) + ", this gnnav reads version 1");
  if (dim == 0 || dim > 4096) fail(12, "bad dimension " + std::to_string(dim));
  const uint64_t vec_bytes = count * dim * 4, off_bytes = (count + 1) * 8;
  if (count > (uint64_t{1} << 32) || kHeader + vec_bytes + off_bytes > bytes.size())
    fail(16, "word count does not fit the file (truncated?)");
  if (fnv1a64(std::string_view(bytes).substr(kHeader)) != h) fail(24, "hash mismatch: the file is corrupted");
  WordVectors w;
  w.dim_ = static_cast<int>(dim);
  w.hash_ = h;
  w.source_ = name;
  w.vectors_.resize(count * dim);
  std::memcpy(w.vectors_.data(), bytes.data() + kHeader, vec_bytes);
  const char* op = bytes.data() + kHeader + vec_bytes;
  const uint64_t blob_at = kHeader + vec_bytes + off_bytes, blob_len = bytes.size() - blob_at;
  w.words_.reserve(count);
  uint64_t prev = 0;
  for (uint64_t i = 0; i <= count; ++i) {
    uint64_t o;
    std::memcpy(&o, op + i * 8, 8);
    if ((i == 0 && o != 0) || o < prev || o > blob_len) fail(kHeader + vec_bytes + i * 8, "bad word offset");
    if (i > 0) w.words_.emplace_back(bytes.data() + blob_at + prev, o - prev);
    prev = o;
  }
  w.build_index();
  return w;
}

const float* WordVectors::find(std::string_view word) const {
  auto it = index_.find(word);
  return it == index_.end() ? nullptr : vectors_.data() + static_cast<size_t>(it->second) * dim_;
}

std::vector<std::string> WordVectors::tokens(std::string_view name) {
  std::vector<std::string> out;
  std::string cur;
  auto flush = [&] {
    if (!cur.empty()) out.push_back(cur);
    cur.clear();
  };
  for (size_t i = 0; i < name.size(); ++i) {
    const char c = name[i];
    if (c == ' ' || c == '-' || c == '_' || c == '\t' || c == '/') {
      flush();
      continue;
    }
    const bool upper = c >= 'A' && c <= 'Z';
    if (upper && !cur.empty()) {
      const char prev = name[i - 1];
      const bool next_lower = i + 1 < name.size() && name[i + 1] >= 'a' && name[i + 1] <= 'z';
      if ((prev >= 'a' && prev <= 'z') || (prev >= '0' && prev <= '9') || ((prev >= 'A' && prev <= 'Z') && next_lower))
        flush();
    }
    cur.push_back(upper ? static_cast<char>(c - 'A' + 'a') : c);
  }
  flush();
  return out;
}

bool WordVectors::phrase_vector(std::string_view name, float* out) const {
  std::fill(out, out + dim_, 0.0f);
  int found = 0;
  for (const std::string& t : tokens(name)) {
    const float* v = find(t);
    if (v == nullptr && t.size() > 3 && t.back() == 's') v = find(std::string_view(t).substr(0, t.size() - 1));
    if (v == nullptr) continue;
    for (int k = 0; k < dim_; ++k) out[k] += v[k];
    ++found;
  }
  if (found > 0) {
    for (int k = 0; k < dim_; ++k) out[k] /= static_cast<float>(found);
    return true;
  }
  // Fallback: a random direction fixed by the name, at the typical length.
  Rng rng(fnv1a64(name));
  double n = 0;
  for (int k = 0; k < dim_; ++k) {
    // Box-Muller from two uniforms gives a Gaussian component; the direction is uniform.
    const double u1 = std::max(rng.uniform_double(), 1e-300), u2 = rng.uniform_double();
    out[k] = static_cast<float>(std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586 * u2));
    n += double(out[k]) * out[k];
  }
  const float scale = mean_norm_ / static_cast<float>(std::sqrt(std::max(n, 1e-30)));
  for (int k = 0; k < dim_; ++k) out[k] *= scale;
  return false;
}

Matrix<float> WordVectors::features(const std::vector<std::string>& names, std::vector<std::string>* missing) const {
  Matrix<float> x(static_cast<Eigen::Index>(names.size()), dim_);
  for (size_t i = 0; i < names.size(); ++i) {
    if (!phrase_vector(names[i], x.row(static_cast<Eigen::Index>(i)).data()) && missing != nullptr)
      missing->push_back(names[i]);
    const float n = x.row(static_cast<Eigen::Index>(i)).norm();
    if (n > 0) x.row(static_cast<Eigen::Index>(i)) /= n;
  }
  return x;
}

}  // namespace gnnav::models
