#include "gnnav/dataset/vg_reader.h"

#include <simdjson.h>

#include <algorithm>
#include <cctype>
#include <cstring>
#include <functional>
#include <memory>
#include <thread>

#include "gnnav/common/error.h"
#include "gnnav/common/progress.h"
#include "gnnav/dataset/json_array_splitter.h"
#include "gnnav/dataset/ondemand_image_reader.h"
#include "gnnav/names/name_normalizer.h"
#include "image_queue.h"
#include "ondemand_scalars.h"

namespace gnnav::dataset {

using simdjson::error_code;

const char* skip_reason_name(SkipReason r) {
  switch (r) {
    case SkipReason::kImageNotObject: return "image_not_object";
    case SkipReason::kImageWithoutRelationships: return "image_without_relationships";
    case SkipReason::kRelationshipNotObject: return "relationship_not_object";
    case SkipReason::kMissingSubject: return "missing_subject";
    case SkipReason::kMissingObject: return "missing_object";
    case SkipReason::kMissingPredicate: return "missing_predicate";
    case SkipReason::kSubjectNotObject: return "subject_not_object";
    case SkipReason::kObjectNotObject: return "object_not_object";
    case SkipReason::kSubjectWithoutName: return "subject_without_name";
    case SkipReason::kObjectWithoutName: return "object_without_name";
    case SkipReason::kNameNotString: return "name_not_string";
    case SkipReason::kPredicateNotString: return "predicate_not_string";
    case SkipReason::kEmptyName: return "empty_name";
    case SkipReason::kEmptyPredicate: return "empty_predicate";
    case SkipReason::kCount: break;
  }
  return "unknown";
}

unsigned vg_threads(unsigned requested) {
  return requested != 0 ? requested : std::min(4u, std::max(1u, std::thread::hardware_concurrency()));
}

uint64_t SkipCounts::total() const {
  uint64_t t = 0;
  for (uint64_t n : by_reason) t += n;
  return t;
}

void SkipCounts::merge(const SkipCounts& o) {
  for (size_t i = 0; i < by_reason.size(); ++i) by_reason[i] += o.by_reason[i];
}

namespace {

bool is_space_between_images(char c) { return c == ' ' || c == '\n' || c == '\r' || c == '\t'; }

// Offset of the first byte that is not valid UTF-8 (len if all valid): simdjson says only that
// the element is invalid, and a user wants to know where.
size_t first_invalid_utf8(const unsigned char* s, size_t len) {
  size_t i = 0;
  while (i < len) {
    unsigned char c = s[i];
    if (c < 0x80) {
      ++i;
      continue;
    }
    size_t n;
    uint32_t cp;
    if ((c & 0xe0) == 0xc0) {
      n = 2;
      cp = c & 0x1f;
    } else if ((c & 0xf0) == 0xe0) {
      n = 3;
      cp = c & 0x0f;
    } else if ((c & 0xf8) == 0xf0) {
      n = 4;
      cp = c & 0x07;
    } else
      return i;
    if (i + n > len) return i;
    for (size_t k = 1; k < n; ++k) {
      if ((s[i + k] & 0xc0) != 0x80) return i;
      cp = (cp << 6) | (s[i + k] & 0x3f);
    }
    if ((n == 2 && cp < 0x80) || (n == 3 && cp < 0x800) || (n == 4 && (cp < 0x10000 || cp > 0x10ffff)) ||
        (cp >= 0xd800 && cp <= 0xdfff))
      return i;
    i += n;
  }
  return len;
}

// Where in `p[0, len)` simdjson's On-Demand front end first fails when it visits every value:
// the DOM parser, used for speed, only says that the element is invalid, and a user wants the
// byte. Runs only on the error path.
class JsonErrorLocator {
 public:
  JsonErrorLocator(const char* p, size_t len) : p_(p), len_(len), last_(p) {}

  size_t locate(size_t capacity) {
    if (parser_.iterate(p_, len_, capacity).get(doc_)) return 0;
    simdjson::ondemand::value root;
    if (doc_.get_value().get(root)) return where();
    walk(root);
    return where();
  }

 private:
  // How far the document has been read (the last place known, when simdjson cannot say).
  size_t where() {
    const char* loc = nullptr;
    if (!doc_.current_location().get(loc) && loc != nullptr && loc >= p_ && loc <= p_ + len_) last_ = loc;
    return static_cast<size_t>(last_ - p_);
  }

  // Visits `v` and everything in it; false at the first error.
  bool walk(simdjson::ondemand::value v) {
    namespace od = simdjson::ondemand;
    where();
    od::json_type t;
    if (v.type().get(t)) return false;
    switch (t) {
      case od::json_type::object: return walk_object(v);
      case od::json_type::array: return walk_array(v);
      case od::json_type::number: {
        double d;
        return !v.get_double().get(d);
      }
      default: return valid_string_or_literal(v, t);
    }
  }

  bool walk_object(simdjson::ondemand::value v) {
    simdjson::ondemand::object o;
    if (v.get_object().get(o)) return false;
    for (auto f : o) {
      simdjson::ondemand::field field;
      if (std::move(f).get(field)) return false;
      std::string_view key;
      if (field.unescaped_key().get(key)) return false;
      if (!walk(field.value())) return false;
    }
    return true;
  }

  bool walk_array(simdjson::ondemand::value v) {
    simdjson::ondemand::array a;
    if (v.get_array().get(a)) return false;
    for (auto e : a) {
      simdjson::ondemand::value ev;
      if (std::move(e).get(ev)) return false;
      if (!walk(ev)) return false;
    }
    return true;
  }

  const char* p_;
  size_t len_;
  const char* last_;
  simdjson::ondemand::parser parser_;
  simdjson::ondemand::document doc_;
};

size_t locate_json_error(const char* p, size_t len, size_t capacity) {
  return JsonErrorLocator(p, len).locate(capacity);
}

// False when the name would normalise to nothing ("", "  ", "..."): decided here, where the
// byte offset is known, so that --strict can point at it. Cheap unless the name is odd.
bool has_word(std::string_view s) {
  bool ascii = true;
  for (char c : s) {
    if (std::isalnum(static_cast<unsigned char>(c))) return true;
    if (static_cast<unsigned char>(c) >= 0x80) ascii = false;
  }
  return !ascii && !names::clean_text(s).empty();
}

class ImageParser {
 public:
  ImageParser(const ByteSource& source, const VgReadOptions& options, RelationshipTable& table)
      : source_(source), options_(options), table_(table) {}

  void parse(const char* p, size_t len, size_t capacity, uint64_t offset, uint64_t image_index) {
    elem_offset_ = offset;
    image_index_ = image_index;
    if (options_.parser == VgReadOptions::JsonParser::kOnDemand && fast_.read(p, len, capacity) && commit_fast_path())
      return;
    ++table_.images;
    image_id_ = -1;
    simdjson::dom::element doc;
    error_code e = parser_.parse(p, len, false).get(doc);
    if (e) {
      if (e == simdjson::UTF8_ERROR) {
        size_t at = first_invalid_utf8(reinterpret_cast<const unsigned char*>(p), len);
        fail(offset + at, "invalid UTF-8 (JSON text must be UTF-8)");
      }
      fail(offset + locate_json_error(p, len, capacity), std::string("invalid JSON: ") + simdjson::error_message(e));
    }
    simdjson::dom::object image;
    if (doc.get_object().get(image)) {
      skip(SkipReason::kImageNotObject, offset, "image #" + std::to_string(image_index_) + " is not a JSON object");
      return;
    }
    simdjson::dom::array rels;
    bool has_relationships = false;
    for (auto [key, value] : image) {
      if (key == "relationships") {
        has_relationships = !value.get_array().get(rels);
      } else if (key == "image_id" || key == "id") {
        int64_t id;
        if (!value.get_int64().get(id)) image_id_ = id;
      }
    }
    if (!has_relationships) {
      skip(SkipReason::kImageWithoutRelationships, offset,
           "image #" + std::to_string(image_index_) + " has no \"relationships\" array");
      return;
    }
    uint64_t index = 0;
    for (simdjson::dom::element r : rels) parse_relationship(r, index++);
  }

 private:
  // Adds the image the On-Demand reader accepted, interning in the DOM path's order (each
  // relationship's synsets in key order, then subject, object, predicate), so that both paths
  // number the strings alike. False, with nothing added, when a name would be skipped.
  bool commit_fast_path() {
    const std::vector<ImageRecords::Row>& rows = fast_.records().rows;
    for (const ImageRecords::Row& r : rows)
      if (!has_word(r.subject) || !has_word(r.object) || !has_word(r.predicate)) return false;
    ++table_.images;
    table_.relationships += rows.size();
    intern_image(rows);
    for (size_t i = 0; i < rows.size(); ++i)
      table_.rows.push_back(RawRelationship{batch_.name_ids[2 * i], batch_.name_ids[2 * i + 1], batch_.predicate_ids[i],
                                            batch_.subject_synsets[i], batch_.object_synsets[i]});
    return true;
  }

  // Interns an accepted image's strings, each interner's in the order the DOM path meets them,
  // a batch per interner (StringInterner::intern_batch: the interners are independent, so the
  // ids are those of interning row by row).
  void intern_image(const std::vector<ImageRecords::Row>& rows) {
    ImageBatch& b = batch_;
    b.names.clear();
    b.predicates.clear();
    b.synsets.clear();
    b.subject_synsets.resize(rows.size());
    b.object_synsets.resize(rows.size());
    // A side's synset goes into the batch, its slot noting where (kNoSynset when it has none).
    const bool synsets = options_.read_synsets;
    const auto add_synset = [&b, synsets](std::string_view syn, uint32_t& slot) {
      slot = syn.empty() || !synsets ? RawRelationship::kNoSynset : static_cast<uint32_t>(b.synsets.size());
      if (slot != RawRelationship::kNoSynset) b.synsets.push_back(syn);
    };
    for (size_t i = 0; i < rows.size(); ++i) {
      const ImageRecords::Row& r = rows[i];
      b.names.insert(b.names.end(), {r.subject, r.object});
      b.predicates.push_back(r.predicate);
      if (r.object_synset_first) add_synset(r.object_synset, b.object_synsets[i]);
      add_synset(r.subject_synset, b.subject_synsets[i]);
      if (!r.object_synset_first) add_synset(r.object_synset, b.object_synsets[i]);
    }
    b.name_ids.resize(b.names.size());
    b.predicate_ids.resize(b.predicates.size());
    b.synset_ids.resize(b.synsets.size());
    table_.names.intern_batch(b.names.data(), b.names.size(), b.name_ids.data());
    table_.predicates.intern_batch(b.predicates.data(), b.predicates.size(), b.predicate_ids.data());
    table_.synsets.intern_batch(b.synsets.data(), b.synsets.size(), b.synset_ids.data());
    for (std::vector<uint32_t>* side : {&b.subject_synsets, &b.object_synsets})
      for (uint32_t& slot : *side)
        if (slot != RawRelationship::kNoSynset) slot = b.synset_ids[slot];
  }

  void parse_relationship(simdjson::dom::element rv, uint64_t index) {
    ++table_.relationships;
    simdjson::dom::object rel;
    if (rv.get_object().get(rel)) {
      skip(SkipReason::kRelationshipNotObject, what(index, "is not a JSON object"));
      return;
    }
    std::string_view subject, object, predicate;
    uint32_t subject_synset = RawRelationship::kNoSynset, object_synset = RawRelationship::kNoSynset;
    bool has_subject = false, has_object = false, has_predicate = false;
    SkipReason problem = SkipReason::kCount;
    for (auto [key, value] : rel) {
      if (key == "predicate") {
        if (value.get_string().get(predicate))
          problem = std::min(problem, SkipReason::kPredicateNotString);
        else
          has_predicate = true;
      } else if (key == "subject" || key == "object") {
        const bool is_subject = key == "subject";
        SkipReason r =
            parse_entity(value, is_subject, is_subject ? subject : object, is_subject ? subject_synset : object_synset);
        (is_subject ? has_subject : has_object) = true;
        if (r != SkipReason::kCount) problem = std::min(problem, r);
      }
    }
    if (!has_subject) problem = std::min(problem, SkipReason::kMissingSubject);
    if (!has_object) problem = std::min(problem, SkipReason::kMissingObject);
    if (!has_predicate && problem != SkipReason::kPredicateNotString)
      problem = std::min(problem, SkipReason::kMissingPredicate);
    if (problem == SkipReason::kCount) {
      if (!has_word(subject) || !has_word(object))
        problem = SkipReason::kEmptyName;
      else if (!has_word(predicate))
        problem = SkipReason::kEmptyPredicate;
    }
    if (problem != SkipReason::kCount) {
      skip(problem, what(index, std::string("cannot be used: ") + skip_reason_name(problem)));
      return;
    }
    table_.rows.push_back(RawRelationship{table_.names.intern(subject), table_.names.intern(object),
                                          table_.predicates.intern(predicate), subject_synset, object_synset});
  }

  // Reads {"name": ..., "names": [...], "synsets": [...]}; returns kCount when usable.
  SkipReason parse_entity(simdjson::dom::element v, bool is_subject, std::string_view& name, uint32_t& synset) {
    simdjson::dom::object obj;
    if (v.get_object().get(obj)) return is_subject ? SkipReason::kSubjectNotObject : SkipReason::kObjectNotObject;
    bool has_name = false, bad_type = false;
    for (auto [key, value] : obj) {
      if (key == "name") {
        std::string_view s;
        if (value.get_string().get(s)) {
          bad_type = true;
        } else if (!has_name) {
          name = s;
          has_name = true;
        }
      } else if (key == "names") {
        simdjson::dom::array names;
        if (value.get_array().get(names)) {
          bad_type = true;
          continue;
        }
        for (simdjson::dom::element n : names) {
          std::string_view s;
          if (n.get_string().get(s))
            bad_type = true;
          else if (!has_name) {
            name = s;
            has_name = true;
          }
        }
      } else if (key == "synsets") {
        simdjson::dom::array syn;
        if (value.get_array().get(syn)) continue;  // optional; a malformed list is ignored
        for (simdjson::dom::element sv : syn) {
          std::string_view s;
          if (!sv.get_string().get(s) && !s.empty() && synset == RawRelationship::kNoSynset && options_.read_synsets)
            synset = table_.synsets.intern(s);
        }
      }
    }
    if (!has_name) {
      if (bad_type) return SkipReason::kNameNotString;
      return is_subject ? SkipReason::kSubjectWithoutName : SkipReason::kObjectWithoutName;
    }
    return SkipReason::kCount;
  }

  std::string what(uint64_t index, const std::string& problem) const {
    std::string s = "relationship #" + std::to_string(index) + " of image #" + std::to_string(image_index_);
    if (image_id_ >= 0) s += " (image_id " + std::to_string(image_id_) + ")";
    return s + " " + problem;
  }

  void skip(SkipReason r, const std::string& message) { skip(r, elem_offset_, message); }
  void skip(SkipReason r, uint64_t offset, const std::string& message) {
    if (options_.strict) fail(offset, message + " (--strict; the image starts here)");
    table_.skipped.add(r);
  }

  [[noreturn]] void fail(uint64_t offset, const std::string& message) const {
    throw Error(source_.name() + ": byte " + std::to_string(offset) + source_.offset_note() + ": " + message);
  }

  const ByteSource& source_;
  const VgReadOptions& options_;
  RelationshipTable& table_;
  // One image's strings for the interners, and their ids (reused from image to image).
  struct ImageBatch {
    std::vector<std::string_view> names, predicates, synsets;
    std::vector<uint32_t> name_ids, predicate_ids, synset_ids, subject_synsets, object_synsets;
  };
  OnDemandImageReader fast_;
  ImageBatch batch_;
  simdjson::dom::parser parser_;
  uint64_t elem_offset_ = 0;
  uint64_t image_index_ = 0;
  int64_t image_id_ = -1;
};

// Reads one source's images through a rolling buffer and parses them in parallel, each thread
// into its own table (merged at the end): the buffer fills a step at a time, the splitter finds
// the step's images, and they go to the threads at once (image_queue.h); the buffer moves on
// when it is full and every image in it is parsed.
class VgStreamReader {
 public:
  VgStreamReader(ByteSource& source, const VgReadOptions& options, RelationshipTable& table)
      : source_(source),
        table_(table),
        threads_(vg_threads(options.threads)),
        partial_(threads_ - 1),
        progress_("reading " + source.name(), source.progress_total()) {
    parsers_.push_back(std::make_unique<ImageParser>(source, options, table));
    for (auto& t : partial_) parsers_.push_back(std::make_unique<ImageParser>(source, options, t));
    if (source.offset_note().empty()) {
      // Visual Genome averages about 310 bytes per relationship; reserving up front saves the
      // page faults and copies of growing a 45 MB vector (plain files only: compressed sizes lie).
      // The first table gets room for every thread's rows, which are appended to it at the end:
      // growing it then copied its 22 MB (untouched capacity costs no memory).
      table.rows.reserve(table.rows.size() + source.progress_total() / 280);
      for (auto& t : partial_) t.rows.reserve(source.progress_total() / 280 / threads_);
    }
    if (!options.progress) progress_.set_enabled(false);
    // A plain file smaller than the buffer gets a buffer its size: faulting in 16 MB for five
    // images was most of a small command's time.
    capacity_ = std::max<size_t>(options.buffer_bytes, 4096);
    if (source.offset_note().empty() && source.progress_total() > 0)
      capacity_ = std::max<size_t>(4096, std::min<uint64_t>(capacity_, source.progress_total() + 1));
    allocate(capacity_);
  }

  // Reads, splits and parses the whole stream, then merges the threads' tables.
  void read_all() {
    // A plain file of under 1 MB is parsed on this thread alone: starting a worker for it cost
    // more than it saved (the embedded sample, small inputs, the fuzzer's).
    const bool small = source_.offset_note().empty() && source_.progress_total() < (uint64_t{1} << 20);
    ImageQueue queue(small ? 1 : threads_, [this](unsigned k, const ImageQueue::Image& p) {
      parsers_[k]->parse(buf_.get() + p.begin, p.end - p.begin, buf_size_ - p.begin, base_ + p.begin, p.index);
    });
    // One thread parses each step's images at once; more leave the reader a step's worth of
    // backlog, so that the workers parse on while it reads and splits.
    const size_t keep = threads_ > 1 && !small ? kSplitStep : 0;
    while (true) {
      if (len_ == capacity_) {
        release(queue, true);
        queue.drain();
        progress_.update(source_.progress_done());
        make_room();
      }
      // The buffer fills a step at a time, each step split while the kernel's copy of it is
      // still in the core's cache (16 MB at once was split from the shared L3).
      const size_t n = source_.read(buf_.get() + len_, std::min(capacity_ - len_, kSplitStep));
      if (n == 0) break;
      len_ += n;
      // The parser may read the padding after an image's end; beyond len_ it was never written.
      std::memset(buf_.get() + len_, 0, simdjson::SIMDJSON_PADDING);
      split_new_bytes(queue);
      release(queue, false);
      queue.help(keep);
      if (queue.failed()) queue.drain();  // throws: the images after a failed one do not count
    }
    release(queue, true);
    queue.drain();
    try {
      splitter_.finish(scanned_);
    } catch (const JsonStructureError& e) {
      throw Error(source_.name() + ": " + e.what());
    }
    for (const auto& t : partial_) table_.append(t);
    progress_.finish();
  }

 private:
  static constexpr size_t kSplitStep = size_t{1} << 19;  // 512 kB: half of a Zen 4 core's L2

  // The images in the bytes read since the last split, into found_.
  void split_new_bytes(ImageQueue& queue) {
    const size_t from = static_cast<size_t>(scanned_ - base_);
    try {
      splitter_.scan(buf_.get() + from, len_ - from, scanned_,
                     [this](uint64_t begin, uint64_t end, bool at_close) { add_found(begin, end, at_close); });
    } catch (const JsonStructureError& e) {
      release(queue, true);
      queue.drain();  // an error in an earlier image comes first
      throw Error(source_.name() + ": " + e.what());
    } catch (const Error&) {
      release(queue, true);
      queue.drain();
      throw;
    }
    scanned_ = base_ + len_;
  }

  // Hands found_ to the queue: all of it when the buffer is not being written (`all`), else
  // the images whose SIMDJSON_PADDING bytes after the end are read already, as the parser may
  // look at them while the next read() writes past len_.
  void release(ImageQueue& queue, bool all) {
    size_t n = found_.size();
    if (!all)
      while (n > 0 && found_[n - 1].end + simdjson::SIMDJSON_PADDING > len_) --n;
    if (n == 0) return;
    ready_.assign(found_.begin(), found_.begin() + static_cast<std::ptrdiff_t>(n));
    found_.erase(found_.begin(), found_.begin() + static_cast<std::ptrdiff_t>(n));
    queue.add(ready_);
  }

  // A buffer of `capacity` bytes and the padding, keeping the len_ bytes read. Not zeroed: the
  // reads fill it, and zeroing it first was one more pass over every page.
  void allocate(size_t capacity) {
    std::unique_ptr<char[]> grown(new char[capacity + simdjson::SIMDJSON_PADDING]);
    if (len_ > 0) std::memcpy(grown.get(), buf_.get(), len_);
    std::memset(grown.get() + len_, 0, simdjson::SIMDJSON_PADDING);
    buf_ = std::move(grown);
    buf_size_ = capacity + simdjson::SIMDJSON_PADDING;
  }

  // The buffer is full and parsed: drops the bytes the splitter is done with, or grows when one
  // image is larger than the buffer (rather than fail).
  void make_room() {
    const uint64_t keep = splitter_.closed() ? scanned_ : splitter_.pending_begin();
    const size_t drop = static_cast<size_t>(keep - base_);
    if (drop == 0) {
      capacity_ *= 2;
      allocate(capacity_);
    } else {
      std::memmove(buf_.get(), buf_.get() + drop, len_ - drop);
      base_ += drop;
      len_ -= drop;
    }
  }

  // One element the splitter found, trimmed; an empty one is "[]" or a stray comma.
  void add_found(uint64_t begin, uint64_t end, bool at_close) {
    size_t b = static_cast<size_t>(begin - base_), e = static_cast<size_t>(end - base_);
    while (b < e && is_space_between_images(buf_[b])) ++b;
    while (e > b && is_space_between_images(buf_[e - 1])) --e;
    if (b == e) {
      if (at_close && splitter_.elements() == 0) return;  // "[]": reported below as no images
      throw Error(source_.name() + ": byte " + std::to_string(base_ + b) + source_.offset_note() +
                  ": expected an image object, found " + (at_close ? "']' (trailing comma?)" : "','"));
    }
    found_.push_back({b, e, next_index_++});
  }

  ByteSource& source_;
  RelationshipTable& table_;
  const unsigned threads_;
  std::vector<RelationshipTable> partial_;  // the other threads' tables
  std::vector<std::unique_ptr<ImageParser>> parsers_;
  JsonArraySplitter splitter_;
  ProgressBar progress_;
  // buf_ holds stream bytes [base_, base_ + len_), with SIMDJSON_PADDING spare bytes after
  // capacity_ so that any element inside it can be handed to simdjson without a copy.
  size_t capacity_ = 0;
  std::unique_ptr<char[]> buf_;
  size_t buf_size_ = 0;
  uint64_t base_ = 0;
  size_t len_ = 0;
  uint64_t scanned_ = 0;                          // absolute offset up to which the splitter has looked
  std::vector<ImageQueue::Image> found_, ready_;  // split, not yet handed to the queue
  uint64_t next_index_ = 0;
};

}  // namespace

void RelationshipTable::append(const RelationshipTable& o) {
  std::vector<uint32_t> name_map(o.names.size()), pred_map(o.predicates.size()), syn_map(o.synsets.size());
  for (uint32_t i = 0; i < o.names.size(); ++i) name_map[i] = names.intern(o.names.str(i), o.names.count(i));
  for (uint32_t i = 0; i < o.predicates.size(); ++i)
    pred_map[i] = predicates.intern(o.predicates.str(i), o.predicates.count(i));
  for (uint32_t i = 0; i < o.synsets.size(); ++i) syn_map[i] = synsets.intern(o.synsets.str(i), o.synsets.count(i));
  auto syn = [&](uint32_t id) { return id == RawRelationship::kNoSynset ? id : syn_map[id]; };
  // The rows renamed in two halves side by side (a million rows at full scale; each row is
  // written once, so the result does not depend on the split).
  const size_t first = rows.size(), n = o.rows.size();
  rows.resize(first + n);
  const auto rename = [&](size_t from, size_t to) {
    for (size_t i = from; i < to; ++i) {
      const RawRelationship& r = o.rows[i];
      rows[first + i] = {name_map[r.subject], name_map[r.object], pred_map[r.predicate], syn(r.subject_synset),
                         syn(r.object_synset)};
    }
  };
  if (n < 65536) {
    rename(0, n);
  } else {
    std::thread half(rename, n / 2, n);
    rename(0, n / 2);
    half.join();
  }
  images += o.images;
  relationships += o.relationships;
  skipped.merge(o.skipped);
}

void read_vg_relationships(ByteSource& source, const VgReadOptions& options, RelationshipTable& table) {
  const uint64_t images_before = table.images;
  VgStreamReader reader(source, options, table);
  reader.read_all();
  if (table.images == images_before)
    throw Error(source.name() + ": byte 0: the top-level array is empty; expected at least one image");
}

}  // namespace gnnav::dataset
