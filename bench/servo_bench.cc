// Speed of the servo stage's features and matching: detect + describe per detector on graf1 (400 x 320) and on
// a 640 x 400 image (graf1 resized: the wrist camera's size), SURF's stages, and matching.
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
#include "vsrrt/servo/features.h"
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
