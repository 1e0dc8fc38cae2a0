#include "vsrrt/pipeline/frame_average.h"

#include <cmath>

#include <gtest/gtest.h>

#include "vsrrt/common/error.h"
#include "vsrrt/sim/depth_noise.h"

namespace vsrrt {
namespace {

constexpr float kWall = 1.5f;  // [m] a flat wall in front of the camera

// A frame of the wall through the simulator's depth noise model, frame number `frame` (new noise each).
PedestalFrame NoisyWallFrame(std::uint64_t frame) {
  PedestalFrame f;
  f.depth = ImageF(80, 60, 1, kWall);
  DepthNoise noise;
  noise.enabled = true;
  noise.seed = 7;
  ApplyDepthNoise(noise, frame, &f.depth);
  f.q = VectorX::Constant(3, double(frame));  // which frame it was: the average keeps the first's
  return f;
}

// Root mean square of the depth error against the wall over the finite pixels.
double RmsError(const ImageF& depth) {
  double sum = 0;
  int n = 0;
  for (float z : depth.data)
    if (std::isfinite(z)) sum += (z - kWall) * (z - kWall), ++n;
  return std::sqrt(sum / n);
}

TEST(AverageDepthFrames, SixteenFramesHaveAQuarterOfTheNoise) {
  std::vector<PedestalFrame> frames;
  for (std::uint64_t i = 0; i < 16; ++i) frames.push_back(NoisyWallFrame(i));
  const double one = RmsError(frames.front().depth);
  ASSERT_GT(one, 0.002) << "the noise model gives a few mm at 1.5 m";
  const PedestalFrame mean = AverageDepthFrames(frames);
  EXPECT_NEAR(RmsError(mean.depth) / one, 0.25, 0.03);
  EXPECT_EQ(mean.q, frames.front().q) << "joints, pose and colour are the first frame's";
}

TEST(AverageDepthFrames, APixelIsTheMeanOfTheFramesThatSawIt) {
  std::vector<PedestalFrame> frames;
  for (float z : {1.0f, NAN, 2.0f}) {
    PedestalFrame f;
    f.depth = ImageF(2, 1, 1, z);
    f.depth.data[1] = NAN;
    frames.push_back(f);
  }
  const PedestalFrame mean = AverageDepthFrames(frames);
  EXPECT_FLOAT_EQ(mean.depth.data[0], 1.5f);
  EXPECT_TRUE(std::isnan(mean.depth.data[1])) << "no frame saw it";
}

TEST(AverageDepthFrames, ASensorsCloudIsAveragedPointByPoint) {
  std::vector<PedestalFrame> frames(2);
  frames[0].cloud_C.points = {{0, 0, 1}, {NAN, NAN, NAN}};
  frames[1].cloud_C.points = {{0.2f, 0, 1.2f}, {NAN, NAN, NAN}};
  const PedestalFrame mean = AverageDepthFrames(frames);
  EXPECT_TRUE(mean.cloud_C.points[0].isApprox(Eigen::Vector3f(0.1f, 0, 1.1f)));
  EXPECT_FALSE(mean.cloud_C.points[1].allFinite());
}

TEST(AverageDepthFrames, FramesOfAnotherSizeOrKindAreRefusedByNumber) {
  EXPECT_THROW(AverageDepthFrames({}), Error);
  std::vector<PedestalFrame> frames = {NoisyWallFrame(0), NoisyWallFrame(1)};
  frames[1].depth = ImageF(40, 30, 1, kWall);
  try {
    AverageDepthFrames(frames);
    ADD_FAILURE() << "no throw";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("frame 1 is 40 x 30 where frame 0 is 80 x 60"), std::string::npos) << e.what();
  }
  frames.resize(1);
  frames.push_back(PedestalFrame{});
  frames[1].cloud_C.points = {{0, 0, 1}};
  try {
    AverageDepthFrames(frames);
    ADD_FAILURE() << "no throw";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("frame 1 is a cloud of 1 points where frame 0 is 80 x 60"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace vsrrt
