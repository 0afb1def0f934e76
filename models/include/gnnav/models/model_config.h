#pragma once
// The model's shape and hyper-parameters that the forward pass needs. Defaults are the paper's
// and PyTorch Geometric's: a two-layer GAT encoder (100 -> 8 heads x 8, concatenated, ELU;
// -> 1 head x 64, averaged) and an MLP link predictor on h_u (*) h_v (64 -> 64, ReLU, -> 1).
// gnnav adds an optional graded support head beside the link predictor (support_hidden).
// Stored as JSON in the model file's metadata, so a file always says how to run it.
#include <string>
#include <string_view>
#include <vector>

namespace gnnav::models {

struct GatLayerConfig {
  int heads = 8;       // H
  int channels = 8;    // F, features per head
  bool concat = true;  // true: [N, H*F]; false: mean over heads, [N, F]
  bool elu = true;     // ELU after the bias
};

struct ModelConfig {
  // Node features: GloVe vectors of the category names, a learned embedding per category, or
  // both side by side.
  enum class Features { kGlove, kLearned, kGloveAndLearned };
  Features features = Features::kGlove;
  int glove_dim = 100;   // width of the GloVe part
  int learned_dim = 64;  // width of the learned part (kLearned, kGloveAndLearned)
  int num_nodes = 0;     // rows of the learned embedding (the vocabulary size)

  std::vector<GatLayerConfig> layers = {{8, 8, true, true}, {1, 64, false, false}};
  float negative_slope = 0.2f;     // LeakyReLU in the attention scores
  float feature_dropout = 0.0f;    // dropout on each GAT layer's input (training only)
  float attention_dropout = 0.0f;  // dropout on the attention coefficients (training only)
  bool self_loops = true;          // softmax over incoming edges and the node itself

  enum class Predictor { kMlp, kDot };
  Predictor predictor = Predictor::kMlp;
  int predictor_hidden = 64;
  // The graded support head (gat_model.h, score_support): how strongly a target goes with each
  // candidate, as a softmax over the candidates, trained on support-relationship counts. Its
  // hidden width; 0: no head (the paper's model; files made before the head load as this).
  int support_hidden = 0;
  float support_dropout = 0.0f;  // dropout on the support head's inputs (training only)
  bool has_support_head() const { return support_hidden > 0; }

  int input_dim() const;   // width of the node features fed to the first layer
  int output_dim() const;  // width of the encoder's output
  bool uses_glove() const { return features != Features::kLearned; }
  bool uses_learned() const { return features != Features::kGlove; }

  std::string to_json() const;
  // Throws gnnav::Error naming `name` and the byte offset on a malformed or invalid config.
  static ModelConfig from_json(std::string_view json, const std::string& name);
  // Throws gnnav::Error when sizes are out of range (zero heads, negative dropout, ...).
  void validate() const;
};

const char* features_name(ModelConfig::Features f);

}  // namespace gnnav::models
