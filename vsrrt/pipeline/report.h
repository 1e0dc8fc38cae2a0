#pragma once
// The run report: one self-contained HTML page (images as PNG data URIs, charts as inline SVG, no
// external CSS, scripts, fonts or links) that says what a `vsrrt run` did, stage by stage.

#include <string>

#include <nlohmann/json.hpp>

#include "vsrrt/common/image.h"

namespace vsrrt {

/// The pictures of a run. Any may be empty (its stage was not reached): its section then says so.
struct ReportFigures {
  ImageU8 overview;         ///< The scene from the overview camera (RGB).
  ImageU8 pedestal_rgb;     ///< What the pedestal RGB-D camera saw (RGB).
  ImageU8 segmentation;     ///< The segmentation with the obstacle boxes drawn.
  ImageU8 path;             ///< The planned end-effector path over the pedestal view.
  ImageU8 servo_frames;     ///< Start / middle / end live images with matches (DrawServoFrames).
  ImageU8 wrist_reference;  ///< The wrist camera's reference (goal) image.
  ImageU8 wrist_open_loop;  ///< The wrist camera after the open-loop execution.
  ImageU8 wrist_final;      ///< The wrist camera after the servo.
};

/// Renders the report of a run as HTML. `run` is the run record (run.json): `status` ("success" or
/// "<stage>: <reason>"), `seed`, `scene`, the numbers (`obstacles_detected`, `planner`, `planning_time_s`,
/// `path_length_rad`, `execution_time_s`, `open_loop_position_error_mm`, `open_loop_orientation_error_deg`,
/// `servo_status`, `servo_iterations`, `final_position_error_mm`, `final_orientation_error_deg`,
/// `collisions`, `wall_time_s`), `parameters` (object), `stages` ([{name, status, time_s, message}]) and
/// `servo_history` (equal-length arrays `iteration`, `mean_error_px`, `normalized_error`,
/// `position_error_mm`, `orientation_error_deg`, `matches`, `inliers`; null where an image had no
/// matches). Any field may be missing or of another type: it is then shown as not recorded. Sections,
/// each an element with a fixed id: summary, numbers, scene, segmentation, path, servo, errors, stages,
/// parameters. Every string from `run` is HTML-escaped.
/// Does not throw on odd input: an image that cannot be encoded (e.g. 2 channels) is noted in its section.
std::string RenderReportHtml(const nlohmann::json& run, const ReportFigures& figures);

/// Renders the report and writes it to `path` atomically (whole or not at all).
/// @throws vsrrt::Error naming the path when it cannot be written.
void WriteReport(const std::string& path, const nlohmann::json& run, const ReportFigures& figures);

}  // namespace vsrrt
