// Speed of the servo stage's features and matching: detect + describe per detector on graf1 (400 x 320) and on
// a 640 x 400 image (graf1 resized: the wrist camera's size), SURF's stages, and matching.
// Also one whole servo iteration per detector (ServoIteration/...), and the IBVS law + joint mapping alone.
// Run: build/bench/servo_bench [--benchmark_filter=...]; data from $VSRRT_SHARED_DATA_DIR or ../shared/data.
#include <cstdlib>
#include <filesystem>
#include <string>

#include <benchmark/benchmark.h>
#include <fmt/format.h>
#include <opencv2/core/utility.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "vsrrt/common/file_io.h"
#include "vsrrt/robot/robot_model.h"
#include "vsrrt/servo/features.h"
#include "vsrrt/servo/ibvs_controller.h"
#include "vsrrt/servo/matcher.h"
#include "vsrrt/servo/surf.h"

namespace {

using namespace vsrrt;

std::string GrafDir() {
  if (const char* env = std::getenv("VSRRT_SHARED_DATA_DIR")) return std::string(env) + "/oxford-graf";
  return DataDir() + "/../shared/data/oxford-graf";
}

cv::Mat LoadGrey(const std::string& name, cv::Size size = {}) {
  cv::Mat grey = cv::imread(GrafDir() + "/" + name, cv::IMREAD_GRAYSCALE);
  if (!grey.empty() && size.area() > 0) cv::resize(grey, grey, size, 0, 0, cv::INTER_LINEAR);
  return grey;
}

FeatureParams Params(const std::string& detector, bool tuned_surf = false) {
  FeatureParams p;
  p.detector = detector;
  if (tuned_surf) {
    p.surf_upsample = true;
    p.surf_hessian_threshold = 50;
    p.surf_octaves = 2;
  }
  return p;
}

void BM_DetectDescribe(benchmark::State& state, FeatureParams params, cv::Size size) {
  const cv::Mat image = LoadGrey("graf1.png", size);
  if (image.empty()) return state.SkipWithError(("missing " + GrafDir() + "/graf1.png").c_str());
  const FeatureExtractor extractor(params);
  std::size_t n = 0;
  for (auto _ : state) {
    const Features f = extractor.Extract(image);
    n = f.keypoints.size();
    benchmark::DoNotOptimize(f.descriptors.data);
  }
  state.counters["keypoints"] = double(n);
}

void BM_SurfDetectOnly(benchmark::State& state, cv::Size size) {
  const cv::Mat image = LoadGrey("graf1.png", size);
  if (image.empty()) return state.SkipWithError("missing graf1.png");
  const auto surf = Surf::create();
  std::vector<cv::KeyPoint> kps;
  for (auto _ : state) {
    surf->detect(image, kps);
    benchmark::DoNotOptimize(kps.data());
  }
  state.counters["keypoints"] = double(kps.size());
}

void BM_SurfIntegral(benchmark::State& state, cv::Size size) {
  const cv::Mat image = LoadGrey("graf1.png", size);
  if (image.empty()) return state.SkipWithError("missing graf1.png");
  for (auto _ : state) {
    const IntegralImage ii(image.data, image.cols, image.rows, int(image.step));
    benchmark::DoNotOptimize(ii.data());
  }
}

void BM_Match(benchmark::State& state, FeatureParams params, std::string matcher, cv::Size size) {
  const cv::Mat a = LoadGrey("graf1.png", size), b = LoadGrey("graf2.png", size);
  if (a.empty() || b.empty()) return state.SkipWithError("missing graf1.png / graf2.png");
  const FeatureExtractor extractor(params);
  const Features fa = extractor.Extract(a), fb = extractor.Extract(b);
  MatchParams mp;
  mp.matcher = matcher;
  std::size_t n = 0;
  for (auto _ : state) {
    const MatchResult r = MatchFeatures(fa, fb, mp);
    n = r.matches.size();
    benchmark::DoNotOptimize(r.matches.data());
  }
  state.counters["query"] = double(fa.keypoints.size());
  state.counters["train"] = double(fb.keypoints.size());
  state.counters["matches"] = double(n);
}

}  // namespace

int main(int argc, char** argv) {
  cv::setNumThreads(1);  // one core, as the targets say
  const cv::Size graf{}, wrist{640, 400};
  for (const std::string& d : DetectorNames()) {
    benchmark::RegisterBenchmark(fmt::format("DetectDescribe/{}/graf1_400x320", d).c_str(), BM_DetectDescribe, Params(d), graf)
        ->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark(fmt::format("DetectDescribe/{}/640x400", d).c_str(), BM_DetectDescribe, Params(d), wrist)
        ->Unit(benchmark::kMillisecond);
  }
  benchmark::RegisterBenchmark("DetectDescribe/surf_upsample_t50_o2/graf1_400x320", BM_DetectDescribe,
                               Params("surf", true), graf)
      ->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("SurfDetectOnly/640x400", BM_SurfDetectOnly, wrist)->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("SurfIntegral/640x400", BM_SurfIntegral, wrist)->Unit(benchmark::kMicrosecond);
  for (const char* d : {"surf", "sift", "orb"})
    for (const char* m : {"bf", "flann"})
      benchmark::RegisterBenchmark(fmt::format("Match/{}/{}/640x400", d, m).c_str(), BM_Match, Params(d), std::string(m), wrist)
          ->Unit(benchmark::kMillisecond);
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}

// ---- One servo iteration (IbvsController::Step): detect + describe + match + outlier rule + IBVS law +
// joint mapping, per detector, at the wrist camera's 640 x 400. The reference is graf1 resized; the live
// image is it turned by 2 degrees and shifted by (8, -5) px (a servo a few iterations from the goal).
namespace {

ImageU8 ToRgbImage(const cv::Mat& grey) {
  ImageU8 out(grey.cols, grey.rows, 3);
  for (int v = 0; v < grey.rows; ++v)
    for (int u = 0; u < grey.cols; ++u)
      for (int c = 0; c < 3; ++c) out.at(u, v, c) = grey.at<std::uint8_t>(v, u);
  return out;
}

void BM_ServoIteration(benchmark::State& state, std::string detector, int max_features) {
  const cv::Mat reference = LoadGrey("graf1.png", cv::Size(640, 400));
  if (reference.empty()) return state.SkipWithError(("missing " + GrafDir() + "/graf1.png").c_str());
  cv::Mat M = cv::getRotationMatrix2D(cv::Point2f(319.5f, 199.5f), 2.0, 1.0), live;
  M.at<double>(0, 2) += 8;
  M.at<double>(1, 2) -= 5;
  cv::warpAffine(reference, live, M, reference.size(), cv::INTER_LINEAR, cv::BORDER_REFLECT);
  CameraIntrinsics K;
  K.width = 640, K.height = 400, K.fx = K.fy = 404, K.cx = 319.5, K.cy = 199.5;
  ServoParams params;
  params.features.detector = detector;
  params.features.max_features = max_features;
  const RobotModel baxter = RobotModel::FromUrdfFile(DataDir() + "/models/baxter/baxter.urdf");
  const KinematicChain chain(baxter, "base", "left_hand_camera");
  VectorX q(7);
  q << -0.08, -1.0, -1.19, 1.94, 0.67, 1.03, -0.50;
  IbvsController controller(MakeServoReference(ToRgbImage(reference), K, params.features), chain, params);
  const ImageU8 live_rgb = ToRgbImage(live);
  ServoStep step;
  for (auto _ : state) {
    controller.Reset(q);
    step = controller.Step(live_rgb, q);
    benchmark::DoNotOptimize(step.q_command.data());
  }
  if (step.status != ServoStatus::kRunning) state.SkipWithError(("status " + to_string(step.status)).c_str());
  state.counters["live_keypoints"] = step.live_keypoints;
  state.counters["matches"] = step.matches;
  state.counters["inliers"] = step.inliers;
  state.counters["error_px"] = step.mean_error_px;
}

// The law and the joint mapping alone, for 200 matched points.
void BM_ServoLawAndJoints(benchmark::State& state) {
  std::vector<PointPair> pairs(200);
  cv::RNG rng(1);
  for (PointPair& p : pairs) {
    p.s_star = {rng.uniform(-0.7, 0.7), rng.uniform(-0.45, 0.45)};
    p.s = p.s_star + Eigen::Vector2d(rng.uniform(-0.02, 0.02), rng.uniform(-0.02, 0.02));
  }
  const ServoParams params;
  const RobotModel baxter = RobotModel::FromUrdfFile(DataDir() + "/models/baxter/baxter.urdf");
  const KinematicChain chain(baxter, "base", "left_hand_camera");
  VectorX q(7);
  q << -0.08, -1.0, -1.19, 1.94, 0.67, 1.03, -0.50;
  for (auto _ : state) {
    const IbvsLawResult law = ComputeIbvsLaw(pairs, params);
    const JointMotion m = MapCameraTwistToJoints(chain, q, q, Pose::Identity(), law.v_c, params.control_period, params);
    benchmark::DoNotOptimize(m.q_next.data());
  }
}

}  // namespace

// Every detector at its default budget (SURF, SIFT, AKAZE, BRISK: all keypoints; ORB: 1000), then with 500.
BENCHMARK_CAPTURE(BM_ServoIteration, surf/640x400, std::string("surf"), 0)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_ServoIteration, sift/640x400, std::string("sift"), 0)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_ServoIteration, orb/640x400, std::string("orb"), 0)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_ServoIteration, akaze/640x400, std::string("akaze"), 0)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_ServoIteration, brisk/640x400, std::string("brisk"), 0)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_ServoIteration, surf_500/640x400, std::string("surf"), 500)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_ServoIteration, sift_500/640x400, std::string("sift"), 500)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_ServoIteration, orb_500/640x400, std::string("orb"), 500)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ServoLawAndJoints)->Unit(benchmark::kMicrosecond);
