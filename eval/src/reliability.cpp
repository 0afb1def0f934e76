#include "gnnav/eval/reliability.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "gnnav/common/atomic_output.h"
#include "gnnav/common/error.h"

namespace gnnav::eval {

void Reliability::add(double share, bool came_true) {
  const int n = bins();
  const int b = std::clamp(static_cast<int>(std::floor(share * n)), 0, n - 1);
  ++count_[static_cast<size_t>(b)];
  share_[static_cast<size_t>(b)] += share;
  hits_[static_cast<size_t>(b)] += came_true ? 1.0 : 0.0;
}

size_t Reliability::pairs() const {
  size_t n = 0;
  for (size_t c : count_) n += c;
  return n;
}

double Reliability::ece() const {
  const double n = static_cast<double>(pairs());
  if (n == 0) return 0;
  double e = 0;
  for (int b = 0; b < bins(); ++b) e += static_cast<double>(count(b)) / n * std::abs(frequency(b) - confidence(b));
  return e;
}

void Reliability::to_json(JsonWriter& j) const {
  j.begin_object().field("ece", ece()).field("pairs", static_cast<uint64_t>(pairs())).key("bins").begin_array();
  for (int b = 0; b < bins(); ++b)
    j.begin_object()
        .field("lo", static_cast<double>(b) / bins())
        .field("hi", static_cast<double>(b + 1) / bins())
        .field("count", static_cast<uint64_t>(count(b)))
        .field("confidence", confidence(b))
        .field("frequency", frequency(b))
        .end_object();
  j.end_array().end_object();
}

void write_reliability_chart(const std::string& png, const std::vector<std::pair<std::string, Reliability>>& curves) {
  const int side = 360, left = 60, top = 40, w = left + side + 200, h = top + side + 50;
  cv::Mat img(h, w, CV_8UC3, cv::Scalar(255, 255, 255));
  const cv::Scalar axis(60, 60, 60), grid(225, 225, 225);
  const cv::Scalar colors[] = {{40, 140, 40},  {90, 90, 200},  {200, 120, 40},
                               {150, 60, 150}, {30, 160, 200}, {120, 120, 120}};
  auto at = [&](double x, double y) {
    return cv::Point(left + static_cast<int>(x * side), top + side - static_cast<int>(y * side));
  };
  for (int i = 0; i <= 4; ++i) {
    cv::line(img, at(0, i / 4.0), at(1, i / 4.0), grid, 1);
    cv::putText(img, std::to_string(25 * i) + "%", at(0, i / 4.0) + cv::Point(-42, 4), cv::FONT_HERSHEY_SIMPLEX, 0.4,
                axis, 1, cv::LINE_AA);
  }
  cv::rectangle(img, at(0, 1), at(1, 0), axis, 1);
  cv::line(img, at(0, 0), at(1, 1), axis, 1, cv::LINE_AA);
  cv::putText(img, "frequency against share, per bin", {left, top - 14}, cv::FONT_HERSHEY_SIMPLEX, 0.5, axis, 1,
              cv::LINE_AA);
  for (size_t k = 0; k < curves.size(); ++k) {
    const Reliability& r = curves[k].second;
    const cv::Scalar c = colors[k % std::size(colors)];
    cv::Point last(-1, -1);
    for (int b = 0; b < r.bins(); ++b) {
      if (r.count(b) == 0) continue;
      const cv::Point p = at(r.confidence(b), r.frequency(b));
      cv::circle(img, p, 3, c, cv::FILLED, cv::LINE_AA);
      if (last.x >= 0) cv::line(img, last, p, c, 2, cv::LINE_AA);
      last = p;
    }
    char label[96];
    std::snprintf(label, sizeof label, "%s (ECE %.3f)", curves[k].first.c_str(), r.ece());
    cv::putText(img, label, {left + side + 16, top + 20 + 22 * static_cast<int>(k)}, cv::FONT_HERSHEY_SIMPLEX, 0.45, c,
                1, cv::LINE_AA);
  }
  std::vector<uchar> bytes;
  if (!cv::imencode(".png", img, bytes)) throw Error(png + ": cannot encode the reliability diagram as PNG");
  write_file_atomically(png, std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()));
}

}  // namespace gnnav::eval
