#include "vsrrt/pipeline/path_drawing.h"

#include <optional>

#include <opencv2/imgproc.hpp>

#include "vsrrt/common/error.h"

namespace vsrrt {

std::vector<Vector3> PlannedTipPath(const RobotModel& model, const std::string& tip_link, const Trajectory& trajectory,
                                    double rate_hz) {
  std::vector<Vector3> path;
  if (trajectory.empty()) return path;
  for (const TrajectoryPoint& sample : trajectory.Sample(rate_hz)) path.push_back(model.LinkPose(sample.q, tip_link).translation());
  return path;
}

ImageU8 DrawPlannedPath(ImageU8 view, const CameraIntrinsics& K, const Pose& X_WC, const RobotModel& model,
                        const std::string& tip_link, const VectorX& start, const Pose& goal_X_WT,
                        const Trajectory& trajectory, double rate_hz) {
  if (view.channels != 3 || view.width != K.width || view.height != K.height)
    Throw("path drawing: the view is {}x{}x{}, expected {}x{}x3", view.width, view.height, view.channels, K.width,
          K.height);
  const Pose X_CW = X_WC.inverse();
  cv::Mat image(view.height, view.width, CV_8UC3, view.data.data());  // RGB order: colours below are (r, g, b).
  const auto project = [&](const Vector3& p_W) -> std::optional<cv::Point2d> {
    const auto uv = K.Project(X_CW * p_W);
    if (!uv) return std::nullopt;
    return cv::Point2d((*uv).x(), (*uv).y());
  };
  const auto to_px = [](const cv::Point2d& p) { return cv::Point(cvRound(p.x * 16), cvRound(p.y * 16)); };
  std::optional<cv::Point2d> previous;
  for (const Vector3& p_W : PlannedTipPath(model, tip_link, trajectory, rate_hz)) {
    const auto p = project(p_W);
    if (p && previous) cv::line(image, to_px(*previous), to_px(*p), cv::Scalar(255, 220, 0), 2, cv::LINE_AA, 4);
    previous = p;
  }
  if (const auto p = project(model.LinkPose(start, tip_link).translation()))
    cv::circle(image, to_px(*p), 6 * 16, cv::Scalar(0, 200, 0), cv::FILLED, cv::LINE_AA, 4);
  if (const auto p = project(goal_X_WT.translation()))
    cv::drawMarker(image, cv::Point(cvRound(p->x), cvRound(p->y)), cv::Scalar(230, 0, 0), cv::MARKER_TILTED_CROSS, 16, 3,
                   cv::LINE_AA);
  return view;
}

}  // namespace vsrrt
