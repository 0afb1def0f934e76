#include "gnnav/train/word_vector_import.h"

#include <simdjson.h>

#include <cstdlib>
#include <fstream>

#include "gnnav/common/error.h"

namespace gnnav::train {

namespace {

models::WordVectors from_wink_json(const std::string& path) {
  simdjson::dom::parser parser;
  simdjson::dom::element doc;
  if (auto e = parser.load(path).get(doc); e)
    throw Error(path + ": not readable as JSON word vectors: " + simdjson::error_message(e));
  int64_t dim = 0;
  if (doc["dimensions"].get_int64().get(dim) || dim <= 0 || dim > 4096)
    throw Error(path + ": expected a positive \"dimensions\" (the wink-embeddings layout)");
  simdjson::dom::object vectors;
  if (doc["vectors"].get_object().get(vectors)) throw Error(path + ": expected a \"vectors\" object");
  std::vector<std::string> words;
  std::vector<float> values;
  for (auto [word, arr] : vectors) {
    simdjson::dom::array a;
    if (arr.get_array().get(a) || static_cast<int64_t>(a.size()) < dim)
      throw Error(path + ": vector of \"" + std::string(word) + "\" has fewer than " + std::to_string(dim) +
                  " numbers");
    int64_t k = 0;
    for (simdjson::dom::element x : a) {
      if (k++ >= dim) break;
      double v;
      if (x.get_double().get(v)) throw Error(path + ": vector of \"" + std::string(word) + "\" holds a non-number");
      values.push_back(static_cast<float>(v));
    }
    words.emplace_back(word);
  }
  return models::WordVectors::from_rows(static_cast<int>(dim), std::move(words), std::move(values));
}

models::WordVectors from_glove_text(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw Error(path + ": cannot open");
  std::vector<std::string> words;
  std::vector<float> values;
  std::string line;
  size_t line_no = 0;
  int dim = -1;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.empty()) continue;
    const size_t sp = line.find(' ');
    if (sp == std::string::npos || sp == 0)
      throw Error(path + ": line " + std::to_string(line_no) + ": expected a word and numbers");
    const char* p = line.c_str() + sp;
    int count = 0;
    while (*p != '\0') {
      char* end = nullptr;
      const float v = std::strtof(p, &end);
      if (end == p) {
        while (*p == ' ' || *p == '\r') ++p;
        if (*p == '\0') break;
        throw Error(path + ": line " + std::to_string(line_no) + ": column " + std::to_string(p - line.c_str() + 1) +
                    ": expected a number");
      }
      values.push_back(v);
      ++count;
      p = end;
    }
    if (dim < 0) dim = count;
    if (count != dim || dim == 0)
      throw Error(path + ": line " + std::to_string(line_no) + ": " + std::to_string(count) + " numbers, expected " +
                  std::to_string(dim));
    words.push_back(line.substr(0, sp));
  }
  if (words.empty()) throw Error(path + ": no vectors");
  return models::WordVectors::from_rows(dim, std::move(words), std::move(values));
}

}  // namespace

models::WordVectors import_word_vectors(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(path + ": cannot open");
  char c = 0;
  while (in.get(c) && (c == ' ' || c == '\n' || c == '\r' || c == '\t')) {
  }
  in.close();
  return c == '{' ? from_wink_json(path) : from_glove_text(path);
}

}  // namespace gnnav::train
