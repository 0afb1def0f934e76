#pragma once
// The training curve written next to the model: training loss and validation AUC per epoch, on
// one chart with two y axes, as PNG (OpenCV), and the same numbers as CSV beside it.
#include <filesystem>
#include <string>
#include <vector>

namespace gnnav::train {

struct CurvePoint {
  int epoch;
  double loss, val_auc;
};

// Atomic write. Throws gnnav::Error if the PNG cannot be encoded or written.
void write_training_curve(const std::filesystem::path& png, const std::vector<CurvePoint>& points,
                          const std::string& title);
// The same points as CSV (epoch,loss,val_auc), for plotting elsewhere. Atomic write.
void write_training_curve_csv(const std::filesystem::path& csv, const std::vector<CurvePoint>& points);

}  // namespace gnnav::train
