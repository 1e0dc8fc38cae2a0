#include "vsrrt/pipeline/servo_figures.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <functional>
#include <string>

#include <fmt/format.h>
#include <opencv2/imgproc.hpp>

#include "vsrrt/common/error.h"

namespace vsrrt {
namespace {

// OpenCV draws in BGR order on a BGR canvas; the output is converted to RGB at the end.
const cv::Scalar kGreen(60, 200, 60), kRed(40, 40, 230), kBlue(220, 120, 30), kOrange(20, 140, 250),
    kGrey(150, 150, 150), kBlack(0, 0, 0), kWhite(255, 255, 255);

cv::Mat ToBgr(const ImageU8& image) {
  const cv::Mat view(image.height, image.width, CV_8UC(image.channels), const_cast<std::uint8_t*>(image.data.data()));
  cv::Mat out;
  cv::cvtColor(view, out, image.channels == 1 ? cv::COLOR_GRAY2BGR : cv::COLOR_RGB2BGR);
  return out;
}

ImageU8 FromBgr(const cv::Mat& bgr) {
  cv::Mat rgb;
  cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
  ImageU8 out(rgb.cols, rgb.rows, 3);
  for (int v = 0; v < rgb.rows; ++v)
    std::copy(rgb.ptr<std::uint8_t>(v), rgb.ptr<std::uint8_t>(v) + rgb.cols * 3,
              out.data.begin() + std::size_t(v) * rgb.cols * 3);
  return out;
}

void Text(cv::Mat& canvas, const std::string& text, cv::Point at, double scale, const cv::Scalar& colour, int thick = 1) {
  cv::putText(canvas, text, at, cv::FONT_HERSHEY_SIMPLEX, scale, colour, thick, cv::LINE_AA);
}

// A panel: axes, ticks, and series over x = iteration.
struct Series {
  std::vector<double> y;
  cv::Scalar colour;
  std::string label;
};

void DrawPanel(cv::Mat& canvas, const cv::Rect& box, const std::string& title, const std::vector<Series>& series,
               bool log_scale, double threshold = NAN) {
  cv::rectangle(canvas, box, kBlack, 1);
  Text(canvas, title, {box.x + 6, box.y - 8}, 0.5, kBlack, 1);
  std::size_t n = 0;
  double lo = INFINITY, hi = -INFINITY;
  for (const Series& s : series) {
    n = std::max(n, s.y.size());
    for (double v : s.y)
      if (std::isfinite(v) && (!log_scale || v > 0)) lo = std::min(lo, v), hi = std::max(hi, v);
  }
  if (std::isfinite(threshold) && threshold > 0) lo = std::min(lo, threshold), hi = std::max(hi, threshold);
  if (!(lo <= hi)) lo = log_scale ? 0.1 : 0, hi = 1;
  if (log_scale) {
    lo = std::pow(10.0, std::floor(std::log10(lo)));
    hi = std::pow(10.0, std::ceil(std::log10(hi)));
    if (hi <= lo) hi = lo * 10;
  } else {
    lo = std::min(lo, 0.0);
    hi = hi > lo ? hi * 1.05 : lo + 1;
  }
  const int x_last = std::max<int>(1, int(n));
  auto X = [&](double i) { return box.x + int(std::lround((i - 1) / std::max(1, x_last - 1) * (box.width - 1))); };
  auto Y = [&](double v) {
    const double t = log_scale ? (std::log10(std::max(v, lo)) - std::log10(lo)) / (std::log10(hi) - std::log10(lo))
                               : (v - lo) / (hi - lo);
    return box.y + box.height - 1 - int(std::lround(std::clamp(t, 0.0, 1.0) * (box.height - 1)));
  };
  // Horizontal grid and labels.
  if (log_scale) {
    for (double v = lo; v <= hi * 1.0001; v *= 10) {
      cv::line(canvas, {box.x, Y(v)}, {box.x + box.width - 1, Y(v)}, cv::Scalar(225, 225, 225), 1);
      Text(canvas, fmt::format("{:g}", v), {box.x - 48, Y(v) + 4}, 0.4, kBlack);
    }
  } else {
    for (int k = 0; k <= 4; ++k) {
      const double v = lo + (hi - lo) * k / 4;
      cv::line(canvas, {box.x, Y(v)}, {box.x + box.width - 1, Y(v)}, cv::Scalar(225, 225, 225), 1);
      Text(canvas, fmt::format("{:.3g}", v), {box.x - 48, Y(v) + 4}, 0.4, kBlack);
    }
  }
  // Iteration ticks: 1, then multiples of a round step (about 5 to 10 ticks).
  const int magnitude = int(std::pow(10.0, std::floor(std::log10(double(x_last)))));
  const double leading = double(x_last) / magnitude;
  const int step = std::max(1, leading < 2 ? magnitude / 5 : leading < 5 ? magnitude / 2 : magnitude);
  std::vector<int> ticks = {1};
  for (int i = step; i <= x_last; i += step)
    if (i != 1) ticks.push_back(i);
  for (int i : ticks) {
    cv::line(canvas, {X(i), box.y + box.height}, {X(i), box.y + box.height + 4}, kBlack, 1);
    Text(canvas, std::to_string(i), {X(i) - 8, box.y + box.height + 18}, 0.4, kBlack);
  }
  if (std::isfinite(threshold) && threshold > 0)
    for (int x = box.x; x < box.x + box.width; x += 12)
      cv::line(canvas, {x, Y(threshold)}, {std::min(x + 6, box.x + box.width - 1), Y(threshold)}, kGrey, 1);
  // Series and legend.
  int legend_y = box.y + 18;
  for (const Series& s : series) {
    for (std::size_t i = 1; i < s.y.size(); ++i)
      if (std::isfinite(s.y[i - 1]) && std::isfinite(s.y[i]))
        cv::line(canvas, {X(double(i)), Y(s.y[i - 1])}, {X(double(i + 1)), Y(s.y[i])}, s.colour, 2, cv::LINE_AA);
    if (s.y.size() == 1) cv::circle(canvas, {X(1), Y(s.y[0])}, 3, s.colour, cv::FILLED);
    Text(canvas, s.label, {box.x + box.width - 230, legend_y}, 0.45, s.colour, 1);
    legend_y += 18;
  }
}

}  // namespace

std::vector<ServoFrame> StartMiddleEnd(const std::vector<ServoFrame>& frames) {
  if (frames.size() <= 3) return frames;
  const int first = frames.front().iteration, last = frames.back().iteration;
  const double middle = 0.5 * (first + last);
  std::size_t best = 1;
  for (std::size_t i = 1; i + 1 < frames.size(); ++i)
    if (std::abs(frames[i].iteration - middle) < std::abs(frames[best].iteration - middle)) best = i;
  return {frames.front(), frames[best], frames.back()};
}

ImageU8 DrawServoFrames(const std::vector<ServoFrame>& frames, const ImageU8& reference) {
  if (frames.empty()) Throw("DrawServoFrames: no frames to draw");
  const int w = reference.width, h = reference.height, caption = 34;
  for (const ServoFrame& f : frames)
    if (f.image.width != w || f.image.height != h)
      Throw("DrawServoFrames: frame of iteration {} is {}x{}, the reference is {}x{}", f.iteration, f.image.width,
            f.image.height, w, h);
  const int gap = 8;
  cv::Mat canvas(caption + 2 * h + gap, int(frames.size()) * (w + gap) - gap, CV_8UC3, kWhite);
  const cv::Mat ref = ToBgr(reference);
  for (std::size_t c = 0; c < frames.size(); ++c) {
    const ServoFrame& f = frames[c];
    const int x0 = int(c) * (w + gap);
    cv::Mat live = ToBgr(f.image), below = ref.clone();
    for (std::size_t i = 0; i < f.current_px.size(); ++i) {
      const bool inlier = int(i) < f.inliers;
      const cv::Point2f p(f.current_px[i].x(), f.current_px[i].y()), q(f.desired_px[i].x(), f.desired_px[i].y());
      const cv::Scalar colour = inlier ? kGreen : kRed;
      cv::circle(live, p, 3, colour, 1, cv::LINE_AA);
      cv::line(live, p, q, colour, 1, cv::LINE_AA);  // the error vector, towards where the point belongs
      cv::circle(below, q, 3, colour, 1, cv::LINE_AA);
    }
    live.copyTo(canvas(cv::Rect(x0, caption, w, h)));
    below.copyTo(canvas(cv::Rect(x0, caption + h + gap, w, h)));
    const char* name = frames.size() == 3 ? (c == 0 ? "start" : c == 1 ? "middle" : "end") : "";
    Text(canvas,
         fmt::format("{}{}iteration {}: {:.2f} px mean error, {} matches ({} inliers)", name, *name ? ": " : "",
                     f.iteration, f.mean_error_px, f.current_px.size(), f.inliers),
         {x0 + 6, 23}, 0.55, kBlack, 1);
  }
  Text(canvas, "live", {6, caption + 20}, 0.6, kWhite, 2);
  Text(canvas, "reference", {6, caption + h + gap + 20}, 0.6, kWhite, 2);
  return FromBgr(canvas);
}

ImageU8 DrawServoErrorCurves(const std::vector<ServoIterationRecord>& history, double convergence_threshold_px,
                             int width, int height) {
  if (history.empty()) Throw("DrawServoErrorCurves: the history is empty");
  if (width < 320 || height < 400) Throw("DrawServoErrorCurves: size {}x{} is below 320x400", width, height);
  cv::Mat canvas(height, width, CV_8UC3, kWhite);
  Series mean{{}, kBlue, "mean error [px]"}, normalized{{}, kOrange, "sum e^2 / n [px^2]"},
      position{{}, kBlue, "position [mm]"}, orientation{{}, kRed, "orientation [deg]"};
  for (const ServoIterationRecord& r : history) {
    const bool measured = r.inliers > 0;
    mean.y.push_back(measured ? r.mean_error_px : NAN);
    normalized.y.push_back(measured ? r.normalized_error : NAN);
    position.y.push_back(r.position_error_mm);
    orientation.y.push_back(r.orientation_error_deg);
  }
  const int left = 64, right = 16, top = 30, bottom = 36, gap = 50;
  const int panel_h = (height - top - bottom - 3 * gap) / 4;
  const int panel_w = width - left - right;
  auto box = [&](int k) { return cv::Rect(left, top + k * (panel_h + gap), panel_w, panel_h); };
  DrawPanel(canvas, box(0), "image error of the matched features (dashed: convergence threshold)", {mean}, true,
            convergence_threshold_px);
  DrawPanel(canvas, box(1), "normalized error (paper): sum of squared errors / features", {normalized}, true);
  DrawPanel(canvas, box(2), "ground truth: hand camera position vs goal", {position}, false);
  DrawPanel(canvas, box(3), "ground truth: hand camera orientation vs goal", {orientation}, false);
  Text(canvas, "iteration", {width / 2 - 30, height - 6}, 0.45, kBlack);
  return FromBgr(canvas);
}

}  // namespace vsrrt
