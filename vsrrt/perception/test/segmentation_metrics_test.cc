#include "vsrrt/perception/segmentation_metrics.h"

#include <gtest/gtest.h>

#include "vsrrt/common/error.h"

namespace vsrrt {
namespace {

OrientedBox Box(const Vector3& centre, const Vector3& size, double yaw = 0) {
  return OrientedBox{MakePose(centre, Vector3(0, 0, yaw)), size};
}

// A hand-made result: two predicted objects and the table obstacle over a 6-point cloud.
struct Case {
  PointCloud cloud;
  SegmentationResult result;
  SegmentationGroundTruth truth;
};

Case MakeCase() {
  Case c;
  c.cloud.width = 6;
  c.cloud.height = 1;
  c.cloud.points = {{0, 0, 0.05f}, {0.01f, 0, 0.05f}, {1, 0, 0.05f}, {0, 1, 0}, {2, 2, 0.5f}, {5, 5, 5}};
  // Truth: points 0, 1 object 0; point 2 object 1; point 3 table; point 4 robot; point 5 other.
  c.truth.objects = {{"a", Box(Vector3(0, 0, 0.05), Vector3(0.1, 0.1, 0.1)), false},
                     {"b", Box(Vector3(1, 0, 0.05), Vector3(0.1, 0.1, 0.1)), false}};
  c.truth.point_truth = {0, 0, 1, SegmentationGroundTruth::kTable, SegmentationGroundTruth::kRobot,
                         SegmentationGroundTruth::kOther};
  c.truth.table_normal = Vector3::UnitZ();
  c.truth.table_top_point = Vector3(0, 0, 0.002);
  SegmentationResult& r = c.result;
  r.table_plane = Plane{Vector3::UnitZ(), 0.0};
  ObjectCluster a;
  a.id = 1;
  a.oriented = Box(Vector3(0.01, 0, 0.05), Vector3(0.1, 0.1, 0.1));  // IoU 9/11 with truth a
  ObjectCluster robot;
  robot.id = 2;
  robot.oriented = Box(Vector3(2, 2, 0.5), Vector3(0.1, 0.1, 0.1));
  r.objects = {a, robot};
  r.obstacles = {MakeBoxObstacle(0, ObstacleKind::kTable, "table", MakePose(Vector3(0, 0.5, -0.02)), Vector3(3, 3, 0.04)),
                 MakeBoxObstacle(1, ObstacleKind::kObject, "object_1", a.oriented.X_FB, a.oriented.size),
                 MakeBoxObstacle(2, ObstacleKind::kObject, "object_2", robot.oriented.X_FB, robot.oriented.size)};
  r.labels = {PointLabel::kObject, PointLabel::kObject, PointLabel::kTable, PointLabel::kTable, PointLabel::kObject,
              PointLabel::kCropped};
  r.cluster = {0, 0, -1, -1, 1, -1};
  return c;
}

TEST(SegmentationMetricsTest, HandMadeCaseScoresAsExpected) {
  const Case c = MakeCase();
  ScoreOptions options;
  options.min_visible_points = 1;
  const SegmentationMetrics m = ScoreSegmentation(c.cloud, c.result, c.truth, options);
  EXPECT_EQ(m.objects_total, 2);
  EXPECT_EQ(m.objects_matched, 1);
  EXPECT_NEAR(m.per_object[0].best_iou, 9.0 / 11.0, 1e-9);
  EXPECT_EQ(m.per_object[0].matched_id, 1);
  EXPECT_EQ(m.per_object[1].matched_id, -1);
  EXPECT_NEAR(m.mean_iou, 9.0 / 22.0, 1e-9);
  EXPECT_NEAR(m.per_object[0].recall, 1.0, 1e-12);
  EXPECT_NEAR(m.per_object[1].recall, 0.0, 1e-12);   // labelled table
  EXPECT_NEAR(m.object_points_in_object_boxes, 2.0 / 3.0, 1e-12);
  EXPECT_NEAR(m.object_points_covered, 2.0 / 3.0, 1e-12);  // point 2 (z = 0.05) is above the table box
  EXPECT_NEAR(m.table_precision, 0.5, 1e-12);
  EXPECT_NEAR(m.table_recall, 1.0, 1e-12);
  EXPECT_NEAR(m.arm_points_left, 1.0, 1e-12);
  EXPECT_NEAR(m.arm_points_in_objects, 1.0, 1e-12);
  EXPECT_EQ(m.robot_clusters, 1);
  EXPECT_NEAR(m.table_normal_error_deg, 0.0, 1e-9);
  EXPECT_NEAR(m.table_height_error_mm, 2.0, 1e-9);
  const nlohmann::json j = m.ToJson();
  EXPECT_EQ(j["objects_matched"], 1);
  EXPECT_EQ(j["per_object"].size(), 2u);
}

TEST(SegmentationMetricsTest, HiddenObjectsAreNotScoredForIou) {
  const Case c = MakeCase();
  ScoreOptions options;
  options.min_visible_points = 2;  // object b has one point
  const SegmentationMetrics m = ScoreSegmentation(c.cloud, c.result, c.truth, options);
  EXPECT_EQ(m.objects_total, 1);
  EXPECT_EQ(m.objects_hidden, 1);
  EXPECT_EQ(m.objects_matched, 1);
  EXPECT_NEAR(m.mean_iou, 9.0 / 11.0, 1e-9);
}

TEST(SegmentationMetricsTest, UnknownTruthGivesNullsAndMismatchesThrow) {
  Case c = MakeCase();
  SegmentationGroundTruth boxes_only = c.truth;
  boxes_only.point_truth.clear();
  boxes_only.table_normal.reset();
  const SegmentationMetrics m = ScoreSegmentation(c.cloud, c.result, boxes_only);
  EXPECT_TRUE(std::isnan(m.table_precision));
  EXPECT_TRUE(std::isnan(m.table_normal_error_deg));
  EXPECT_TRUE(m.ToJson()["table_precision"].is_null());
  EXPECT_EQ(m.objects_matched, 1);
  c.truth.point_truth.pop_back();
  EXPECT_THROW(ScoreSegmentation(c.cloud, c.result, c.truth), Error);
}

TEST(SegmentationMetricsTest, YawFreeObjectsAreComparedAtThePredictedYaw) {
  GroundTruthObject can{"can", Box(Vector3::Zero(), Vector3(0.1, 0.1, 0.2)), true};
  const OrientedBox turned = Box(Vector3::Zero(), Vector3(0.1, 0.1, 0.2), 0.7);
  EXPECT_NEAR(ObjectIoU(can, turned), 1.0, 1e-9);
  can.yaw_free = false;
  EXPECT_LT(ObjectIoU(can, turned), 0.85);
}

TEST(SegmentationMetricsTest, MosdLabels) {
  const SegmentationGroundTruth t = GroundTruthFromMosdLabels({0, 1, 3, 20, 21, 30, 12, 20});
  ASSERT_EQ(t.objects.size(), 3u);
  EXPECT_EQ(t.objects[0].name, "label_20");
  EXPECT_EQ(t.objects[2].name, "label_30");
  EXPECT_EQ(t.point_truth, (std::vector<int>{-1, -2, -2, 0, 1, 2, -1, 0}));
}

TEST(SegmentationMetricsTest, FractionInsideBoxes) {
  const std::vector<Eigen::Vector3f> pts{{0, 0, 0}, {1, 0, 0}, {0.06f, 0, 0}};
  const std::vector<OrientedBox> boxes{Box(Vector3::Zero(), Vector3(0.1, 0.1, 0.1))};
  EXPECT_NEAR(FractionInsideBoxes(pts, {0, 1, 2}, boxes), 1.0 / 3.0, 1e-12);
  EXPECT_NEAR(FractionInsideBoxes(pts, {0, 1, 2}, boxes, 0.02), 2.0 / 3.0, 1e-12);
  EXPECT_EQ(FractionInsideBoxes(pts, {}, boxes), 1.0);
}

}  // namespace
}  // namespace vsrrt
