#include "gnnav/train/training_curve.h"

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cstdio>

#include "gnnav/common/atomic_output.h"
#include "gnnav/common/error.h"

namespace gnnav::train {

void write_training_curve(const std::filesystem::path& png, const std::vector<CurvePoint>& pts,
                          const std::string& title) {
  const int w = 900, h = 540, left = 80, right = 80, top = 70, bottom = 60;
  cv::Mat img(h, w, CV_8UC3, cv::Scalar(255, 255, 255));
  const cv::Scalar axis(60, 60, 60), loss_color(200, 80, 30), auc_color(40, 140, 40), grid(225, 225, 225);
  const int pw = w - left - right, ph = h - top - bottom;
  const int max_epoch = pts.empty() ? 1 : std::max(1, pts.back().epoch);
  double max_loss = 1e-9;
  for (const auto& p : pts) max_loss = std::max(max_loss, p.loss);
  auto x_of = [&](int e) { return left + static_cast<int>(static_cast<double>(e) / max_epoch * pw); };
  auto y_loss = [&](double l) { return top + ph - static_cast<int>(l / max_loss * ph); };
  auto y_auc = [&](double a) { return top + ph - static_cast<int>(a * ph); };
  for (int i = 0; i <= 10; ++i) {
    const int y = top + ph * i / 10;
    cv::line(img, {left, y}, {left + pw, y}, grid, 1);
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.2f", max_loss * (10 - i) / 10.0);
    cv::putText(img, buf, {8, y + 4}, cv::FONT_HERSHEY_SIMPLEX, 0.4, loss_color, 1, cv::LINE_AA);
    std::snprintf(buf, sizeof buf, "%.1f", (10 - i) / 10.0);
    cv::putText(img, buf, {left + pw + 10, y + 4}, cv::FONT_HERSHEY_SIMPLEX, 0.4, auc_color, 1, cv::LINE_AA);
  }
  cv::rectangle(img, {left, top}, {left + pw, top + ph}, axis, 1);
  for (size_t i = 1; i < pts.size(); ++i) {
    cv::line(img, {x_of(pts[i - 1].epoch), y_loss(pts[i - 1].loss)}, {x_of(pts[i].epoch), y_loss(pts[i].loss)},
             loss_color, 2, cv::LINE_AA);
    cv::line(img, {x_of(pts[i - 1].epoch), y_auc(pts[i - 1].val_auc)}, {x_of(pts[i].epoch), y_auc(pts[i].val_auc)},
             auc_color, 2, cv::LINE_AA);
  }
  cv::putText(img, title, {left, 32}, cv::FONT_HERSHEY_SIMPLEX, 0.6, axis, 1, cv::LINE_AA);
  cv::putText(img, "epoch", {left + pw / 2 - 20, h - 18}, cv::FONT_HERSHEY_SIMPLEX, 0.5, axis, 1, cv::LINE_AA);
  char last[32];
  std::snprintf(last, sizeof last, "%d", max_epoch);
  cv::putText(img, "0", {left - 4, top + ph + 20}, cv::FONT_HERSHEY_SIMPLEX, 0.45, axis, 1, cv::LINE_AA);
  cv::putText(img, last, {left + pw - 12, top + ph + 20}, cv::FONT_HERSHEY_SIMPLEX, 0.45, axis, 1, cv::LINE_AA);
  // The legend sits above the plot, in the header band, where no curve can be under it.
  cv::line(img, {left, top - 14}, {left + 24, top - 14}, loss_color, 2, cv::LINE_AA);
  cv::putText(img, "training loss (left axis)", {left + 30, top - 10}, cv::FONT_HERSHEY_SIMPLEX, 0.45, loss_color, 1,
              cv::LINE_AA);
  cv::line(img, {left + 260, top - 14}, {left + 284, top - 14}, auc_color, 2, cv::LINE_AA);
  cv::putText(img, "validation AUC (right axis)", {left + 290, top - 10}, cv::FONT_HERSHEY_SIMPLEX, 0.45, auc_color, 1,
              cv::LINE_AA);
  std::vector<uchar> bytes;
  if (!cv::imencode(".png", img, bytes)) throw Error(png.string() + ": cannot encode the training curve as PNG");
  write_file_atomically(png, std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()));
}

void write_training_curve_csv(const std::filesystem::path& csv, const std::vector<CurvePoint>& pts) {
  std::string out = "epoch,loss,val_auc\n";
  char line[96];
  for (const auto& p : pts) {
    std::snprintf(line, sizeof line, "%d,%.9g,%.9g\n", p.epoch, p.loss, p.val_auc);
    out += line;
  }
  write_file_atomically(csv, out);
}

}  // namespace gnnav::train
