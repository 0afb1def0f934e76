#pragma once
// The training-curve picture written next to the model: training loss and validation AUC per
// epoch, on one chart with two y axes, as PNG (OpenCV).
#include <filesystem>
#include <string>
#include <vector>

namespace gnnav::train {

struct CurvePoint {
  int epoch;
  double loss, val_auc;
};

// Atomic write. Throws gnnav::Error if the PNG cannot be encoded or written.
void write_training_curve(const std::filesystem::path& png, const std::vector<CurvePoint>& points, const std::string& title);

}  // namespace gnnav::train
