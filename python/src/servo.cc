// vsrrt.Surf, vsrrt.match and vsrrt.IbvsController (vsrrt/servo).
#include <opencv2/imgproc.hpp>
#include <yaml-cpp/yaml.h>

#include "python/src/conversions.h"
#include "vsrrt/servo/features.h"
#include "vsrrt/servo/ibvs_controller.h"
#include "vsrrt/servo/matcher.h"

namespace vsrrt::python {
namespace {

constexpr int kKeypointColumns = 7;  // x, y, size, angle, response, octave, laplacian_sign

// A grey cv::Mat over the image: the numpy data itself for (H, W); RGB (H, W, 3) converted as
// FeatureExtractor::Extract(ImageU8) converts it.
cv::Mat GreyMat(const ImageView& view) {
  const cv::Mat mat(view.height, view.width, CV_8UC(view.channels), const_cast<std::uint8_t*>(view.data()));
  if (view.channels == 1) return mat;
  cv::Mat grey;
  cv::cvtColor(mat, grey, cv::COLOR_RGB2GRAY);
  return grey;
}

py::array_t<float> KeypointArray(const std::vector<Keypoint>& keypoints) {
  py::array_t<float> a({static_cast<py::ssize_t>(keypoints.size()), static_cast<py::ssize_t>(kKeypointColumns)});
  auto w = a.mutable_unchecked<2>();
  for (std::size_t i = 0; i < keypoints.size(); ++i) {
    const Keypoint& k = keypoints[i];
    const float row[kKeypointColumns] = {k.x, k.y, k.size, k.angle, k.response, float(k.octave), float(k.laplacian_sign)};
    for (int c = 0; c < kKeypointColumns; ++c) w(i, c) = row[c];
  }
  return a;
}

// The descriptors' cv::Mat moved into a numpy array (no copy).
py::array DescriptorArray(cv::Mat descriptors) {
  if (descriptors.empty()) return py::array_t<float>(std::vector<py::ssize_t>{0, 64});
  const std::vector<py::ssize_t> shape{descriptors.rows, descriptors.cols};
  if (descriptors.depth() == CV_8U)
    return OwnedArray<std::uint8_t>(std::move(descriptors), shape, [](cv::Mat& d) { return d.ptr<std::uint8_t>(); });
  return OwnedArray<float>(std::move(descriptors), shape, [](cv::Mat& d) { return d.ptr<float>(); });
}

// Features from descriptors (N, D) float32 (L2) or uint8 (Hamming), with the keypoints' (N, 7) rows when
// given (their Laplacian signs split SURF's matches as the detector's own features do).
Features ToFeatures(py::handle descriptors, py::handle keypoints, const std::string& what, py::object& keep) {
  py::array array = py::array::ensure(descriptors);
  if (!array || array.ndim() != 2) Throw("{}: expected descriptors (N, D)", what);
  Features f;
  if (array.dtype().is(py::dtype::of<float>())) {
    auto a = py::array_t<float, py::array::c_style>::ensure(array);
    keep = a;
    f.descriptors = cv::Mat(int(a.shape(0)), int(a.shape(1)), CV_32F, const_cast<float*>(a.data()));
  } else if (array.dtype().is(py::dtype::of<std::uint8_t>())) {
    auto a = py::array_t<std::uint8_t, py::array::c_style>::ensure(array);
    keep = a;
    f.descriptors = cv::Mat(int(a.shape(0)), int(a.shape(1)), CV_8U, const_cast<std::uint8_t*>(a.data()));
  } else {
    Throw("{}: expected dtype float32 (SURF, SIFT) or uint8 (binary), got {}", what, std::string(py::str(array.dtype())));
  }
  f.keypoints.resize(f.descriptors.rows);
  if (!keypoints.is_none()) {
    const auto k = RealArray(keypoints, what + " keypoints", 2);
    if (k.shape(0) != f.descriptors.rows || k.shape(1) != kKeypointColumns)
      Throw("{} keypoints: expected shape ({}, {}), got ({}, {})", what, f.descriptors.rows, kKeypointColumns, k.shape(0),
            k.shape(1));
    for (int i = 0; i < f.descriptors.rows; ++i) {
      Keypoint& p = f.keypoints[i];
      p.x = float(k.at(i, 0));
      p.y = float(k.at(i, 1));
      p.size = float(k.at(i, 2));
      p.angle = float(k.at(i, 3));
      p.response = float(k.at(i, 4));
      p.octave = int(k.at(i, 5));
      p.laplacian_sign = int(k.at(i, 6));
    }
  }
  return f;
}

ImageU8 CopyImage(py::handle value, const std::string& what) {
  const ImageView view = ToImageView(value, what);
  ImageU8 image(view.width, view.height, view.channels);
  std::copy(view.data(), view.data() + image.data.size(), image.data.begin());
  return image;
}

// vsrrt.IbvsController: the controller on the chain of a robot, q in the robot's full order.
struct IbvsHandle {
  std::unique_ptr<IbvsController> controller;
  VectorX q_full;  ///< The joints off the chain, as last given.
  std::vector<int> indices;
};

}  // namespace

namespace {

// SURF features and their matching.
void BindFeatures(py::module_& m) {
  BindEnum<MatchStatus>(m, "MatchStatus",
                        {MatchStatus::kOk, MatchStatus::kNoKeypoints, MatchStatus::kTooFewMatches, MatchStatus::kNoHomography},
                        "Outcome of matching.");
  BindEnum<ServoStatus>(m, "ServoStatus",
                        {ServoStatus::kRunning, ServoStatus::kConverged, ServoStatus::kTooFewMatches,
                         ServoStatus::kDiverging, ServoStatus::kIterationLimit},
                        "Where a servo run stands.");

  py::class_<FeatureExtractor>(m, "Surf",
                               "SURF keypoints and 64-value descriptors (Bay et al.; this project's implementation, "
                               "the servo's and `vsrrt match --detector surf`'s).")
      .def(py::init([](double hessian_threshold, int n_octaves, int n_octave_layers, bool extended, bool upright,
                       int max_features, bool upsample, int upsample_below_px) {
             FeatureParams p;
             p.detector = "surf";
             p.surf_hessian_threshold = hessian_threshold;
             p.surf_octaves = n_octaves;
             p.surf_octave_layers = n_octave_layers;
             p.surf_extended = extended;
             p.surf_upright = upright;
             p.max_features = max_features;
             p.surf_upsample = upsample;
             p.surf_upsample_below_px = upsample_below_px;
             WithErrorContext("invalid parameter", [&] { p.Validate(); });
             return FeatureExtractor(p);
           }),
           py::arg("hessian_threshold") = 100.0, py::arg("n_octaves") = 4, py::arg("n_octave_layers") = 2,
           py::arg("extended") = false, py::arg("upright") = false, py::arg("max_features") = 0,
           py::arg("upsample") = false, py::arg("upsample_below_px") = 640,
           "Parameters as FeatureParams' surf_* fields (defaults: the paper's; images narrower than "
           "upsample_below_px are upsampled 2x).")
      .def(
          "detect_and_compute",
          [](const FeatureExtractor& surf, py::handle image) {
            const ImageView view = ToImageView(image, "image");
            Features f;
            {
              py::gil_scoped_release release;
              f = surf.Extract(GreyMat(view));
            }
            return py::make_tuple(KeypointArray(f.keypoints), DescriptorArray(std::move(f.descriptors)));
          },
          py::arg("image"),
          "image: uint8 (H, W) grey or (H, W, 3) RGB. Returns (keypoints float32 (N, 7): x, y [px], size [px], "
          "angle [deg], response, octave, laplacian_sign; descriptors float32 (N, 64)).")
      .def_property_readonly("params", [](const FeatureExtractor& f) { return ToPython(f.params().ToJson()); },
                             "The detector's parameters as a dict.");

  m.def(
      "match",
      [](py::handle d1, py::handle d2, double ratio, py::handle keypoints1, py::handle keypoints2, bool cross_check,
         int max_matches, const std::string& matcher, int min_matches) {
        py::object keep1, keep2;
        const Features f1 = ToFeatures(d1, keypoints1, "d1", keep1), f2 = ToFeatures(d2, keypoints2, "d2", keep2);
        MatchParams p;
        p.ratio = ratio;
        p.cross_check = cross_check;
        p.max_matches = max_matches;
        p.matcher = matcher;
        p.min_matches = min_matches;
        WithErrorContext("invalid parameter", [&] { p.Validate(); });
        MatchResult r;
        {
          py::gil_scoped_release release;
          r = MatchFeatures(f1, f2, p);
        }
        py::array_t<int> out({static_cast<py::ssize_t>(r.matches.size()), py::ssize_t{2}});
        auto w = out.mutable_unchecked<2>();
        for (std::size_t i = 0; i < r.matches.size(); ++i) w(i, 0) = r.matches[i].query_idx, w(i, 1) = r.matches[i].train_idx;
        return out;
      },
      py::arg("d1"), py::arg("d2"), py::arg("ratio") = 0.7, py::arg("keypoints1") = py::none(),
      py::arg("keypoints2") = py::none(), py::arg("cross_check") = false, py::arg("max_matches") = 0,
      py::arg("matcher") = "bf", py::arg("min_matches") = 0,
      "Matches descriptors d1 to d2: 2 nearest neighbours (L2 for float32, Hamming for uint8), Lowe's ratio test, "
      "optionally the cross-check and the N best. With both keypoint arrays (detect_and_compute's) only keypoints "
      "of equal Laplacian sign are compared, as `vsrrt match` does. Returns int32 (M, 2) [index in d1, index in "
      "d2] by increasing distance.");
}

// The IBVS controller.
void BindIbvs(py::module_& m) {
  py::class_<IbvsHandle, std::shared_ptr<IbvsHandle>>(m, "IbvsController",
                                                      "Image-based visual servo of a camera on a robot's chain: each "
                                                      "live image is matched to the reference and the IBVS law gives "
                                                      "the joint velocities.")
      .def(py::init([](py::handle reference_image, py::handle intrinsics, const RobotHandle& robot, std::string base_link,
                       std::string camera_link, py::handle params, py::handle mask, py::handle depth) {
             if (robot.config) {
               if (base_link.empty()) base_link = robot.config->arm_base_link;
               if (camera_link.empty()) camera_link = robot.config->wrist_camera.link;
             }
             if (base_link.empty() || camera_link.empty()) Throw("give base_link and camera_link (the robot has no config)");
             const ServoParams p = params.is_none() ? ServoParams()
                                                    : ServoParams::FromYaml(YAML::Load(ToJson(params, "params").dump()), "params");
             ImageU8 image = CopyImage(reference_image, "reference_image");
             ImageU8 mask_image = mask.is_none() ? ImageU8() : CopyImage(mask, "mask");
             ImageF depth_image;
             if (!depth.is_none()) {
               const auto d = py::array_t<float, py::array::c_style | py::array::forcecast>::ensure(depth);
               if (!d || d.ndim() != 2) Throw("depth: expected a float (H, W) array [m]");
               depth_image = ImageF(int(d.shape(1)), int(d.shape(0)), 1);
               std::copy(d.data(), d.data() + d.size(), depth_image.data.begin());
             }
             const CameraIntrinsics k = ToIntrinsics(intrinsics);
             auto h = std::make_shared<IbvsHandle>();
             const KinematicChain chain(robot.model(), base_link, camera_link);
             h->indices = chain.movable_indices();
             h->q_full = VectorX::Zero(robot.model().num_movable());
             py::gil_scoped_release release;
             h->controller = std::make_unique<IbvsController>(
                 MakeServoReference(std::move(image), k, p.features, std::move(mask_image), std::move(depth_image)),
                 chain, p);
             return h;
           }),
           py::arg("reference_image"), py::arg("intrinsics"), py::arg("robot"), py::arg("base_link") = "",
           py::arg("camera_link") = "", py::arg("params") = py::none(), py::arg("mask") = py::none(),
           py::arg("depth") = py::none(),
           "reference_image: uint8 RGB or grey taken at the goal; intrinsics: {width, height, fx, fy, cx, cy} (e.g. "
           "Simulator.camera('wrist')); the chain from base_link to camera_link (the optical frame; default: the "
           "robot config's); params: the servo config's `servo` fields as a dict (features, matching, gain, "
           "desired_depth, ...); mask: uint8 (H, W), non-zero where features may be (e.g. not the gripper); depth: "
           "float32 (H, W) [m] at the goal, for depth_source 'reference_depth'.")
      .def(
          "reset",
          [](IbvsHandle& h, py::handle q_command) {
            const VectorX q_full = ToVector(q_command, "q_command", static_cast<int>(h.q_full.size()));
            h.controller->Reset(h.controller->chain().FromModelPositions(q_full));
          },
          py::arg("q_command"),
          "Starts a new run from the arm's current command (full q [rad]); without it the first step() starts one "
          "at its measured q. `vsrrt servo` resets at the command the arm holds.")
      .def(
          "step",
          [](IbvsHandle& h, py::handle image, py::handle q) {
            const VectorX q_full = ToVector(q, "q", static_cast<int>(h.q_full.size()));
            const ImageView view = ToImageView(image, "image");
            ImageU8 live(view.width, view.height, view.channels);
            std::copy(view.data(), view.data() + live.data.size(), live.data.begin());
            ServoStep step;
            {
              py::gil_scoped_release release;
              step = h.controller->Step(live, h.controller->chain().FromModelPositions(q_full));
            }
            VectorX q_dot = VectorX::Zero(q_full.size()), q_command = q_full;
            const auto n = static_cast<Eigen::Index>(h.indices.size());
            for (Eigen::Index i = 0; i < n; ++i) {
              if (step.motion.q_dot.size() == n) q_dot[h.indices[i]] = step.motion.q_dot[i];
              if (step.q_command.size() == n) q_command[h.indices[i]] = step.q_command[i];
            }
            py::dict d;
            d["status"] = step.status;
            d["finished"] = step.finished;
            d["iteration"] = step.iteration;
            d["matches"] = step.matches;
            d["inliers"] = step.inliers;
            d["mean_error_px"] = step.mean_error_px;
            d["q_command"] = VectorArray(q_command);
            d["q_dot"] = VectorArray(q_dot);
            return py::make_tuple(VectorArray(q_dot), d);
          },
          py::arg("image"), py::arg("q"),
          "One live image taken at full q [rad]: returns (joint velocities q_dot (full q order) [rad/s], info dict with "
          "status, finished, iteration, matches, inliers, mean_error_px, q_command (q + q_dot dt, full q)).")
      .def_property_readonly("status", [](const IbvsHandle& h) { return h.controller->status(); }, "The last ServoStatus.")
      .def_property_readonly("finished", [](const IbvsHandle& h) { return h.controller->finished(); }, "A final status was reached (further steps hold still until reset).")
      .def_property_readonly("iterations", [](const IbvsHandle& h) { return h.controller->iterations(); }, "Images processed in this run.");
}

}  // namespace

void BindServo(py::module_& m) {
  BindFeatures(m);
  BindIbvs(m);
}

}  // namespace vsrrt::python
