#include "vsrrt/pipeline/servo_figures.h"

#include <gtest/gtest.h>

#include "vsrrt/common/error.h"

namespace vsrrt {
namespace {

ServoFrame Frame(int iteration, int w = 64, int h = 40) {
  ServoFrame f;
  f.iteration = iteration;
  f.image = ImageU8(w, h, 3, std::uint8_t(iteration));
  f.current_px = {{10, 10}, {20, 15}, {30, 30}};
  f.desired_px = {{12, 11}, {21, 14}, {5, 35}};
  f.inliers = 2;
  f.mean_error_px = 1.5;
  return f;
}

TEST(ServoFiguresTest, StartMiddleEndPicksTheFirstTheMiddleAndTheLast) {
  std::vector<ServoFrame> frames;
  for (int i : {1, 9, 17, 25, 33, 41, 45}) frames.push_back(Frame(i));
  const auto picked = StartMiddleEnd(frames);
  ASSERT_EQ(picked.size(), 3u);
  EXPECT_EQ(picked[0].iteration, 1);
  EXPECT_EQ(picked[1].iteration, 25);  // nearest to (1 + 45) / 2 = 23
  EXPECT_EQ(picked[2].iteration, 45);
  EXPECT_EQ(StartMiddleEnd({Frame(1), Frame(2)}).size(), 2u);
  EXPECT_TRUE(StartMiddleEnd({}).empty());
}

TEST(ServoFiguresTest, FramesAreLiveAboveReferenceOneColumnEach) {
  const ImageU8 reference(64, 40, 3, 200);
  const ImageU8 figure = DrawServoFrames({Frame(1), Frame(5), Frame(9)}, reference);
  EXPECT_EQ(figure.channels, 3);
  EXPECT_EQ(figure.width, 3 * 64 + 2 * 8);
  EXPECT_GT(figure.height, 2 * 40);
  EXPECT_THROW(DrawServoFrames({}, reference), Error);
  EXPECT_THROW(DrawServoFrames({Frame(1, 32, 40)}, reference), Error);
}

TEST(ServoFiguresTest, ErrorCurvesHaveTheAskedSize) {
  std::vector<ServoIterationRecord> history(60);
  for (int i = 0; i < 60; ++i) {
    history[i].iteration = i + 1;
    history[i].inliers = 100;
    history[i].mean_error_px = 30 * std::exp(-0.08 * i);
    history[i].normalized_error = history[i].mean_error_px * history[i].mean_error_px;
    history[i].position_error_mm = 20 * std::exp(-0.07 * i);
    history[i].orientation_error_deg = 2 * std::exp(-0.07 * i);
  }
  history[10].inliers = 0;  // an image without matches: a gap, not a crash
  const ImageU8 curves = DrawServoErrorCurves(history, 0.5, 800, 900);
  EXPECT_EQ(curves.width, 800);
  EXPECT_EQ(curves.height, 900);
  EXPECT_EQ(DrawServoErrorCurves({history[0]}, 0.5).width, 960);
  EXPECT_THROW(DrawServoErrorCurves({}, 0.5), Error);
  EXPECT_THROW(DrawServoErrorCurves(history, 0.5, 100, 100), Error);
}

}  // namespace
}  // namespace vsrrt
