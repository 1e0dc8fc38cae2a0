#include "vsrrt/perception/segmenter.h"

#include <algorithm>
#include <limits>
#include <random>

#include <gtest/gtest.h>

#include "vsrrt/common/error.h"
#include "vsrrt/perception/segmentation_metrics.h"
#include "vsrrt/perception/synthetic_scene.h"
#include "vsrrt/perception/test/test_robot.h"

namespace vsrrt {
namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

SyntheticCamera NoisyPedestal(std::uint64_t seed = 3) {
  SyntheticCamera camera = SyntheticCamera::DefaultPedestal();
  camera.sigma_base = 0.0005;   // Kinect-like: ~3 mm at 1.3 m
  camera.sigma_quadratic = 0.0015;
  camera.dropout = 0.01;
  camera.seed = seed;
  return camera;
}

// The accuracy every tabletop frame must reach (the simulation targets).
void ExpectAccurate(const SegmentationMetrics& m, double min_mean_iou, const std::string& where) {
  EXPECT_EQ(m.objects_matched, m.objects_total) << where;
  EXPECT_GE(m.mean_iou, min_mean_iou) << where;
  EXPECT_GE(m.object_points_covered, 0.999) << where;
  EXPECT_LT(m.table_normal_error_deg, 1.0) << where;
  EXPECT_LT(m.table_height_error_mm, 5.0) << where;
  // Inliers within 1 cm of the top include the top centimetre of the slab's front face and of the
  // objects' feet, which the synthetic truth does not call table: about 3% of the table points.
  EXPECT_GE(m.table_precision, 0.95) << where;
  EXPECT_GE(m.table_recall, 0.95) << where;
}

TEST(SegmenterTest, NoiselessTabletopKnownAnswers) {
  const SyntheticScene scene = SyntheticScene::DefaultTabletop();
  const SyntheticCamera camera = SyntheticCamera::DefaultPedestal();
  const SyntheticFrame frame = RenderSynthetic(scene, camera);
  Segmenter segmenter;
  const SegmentationResult r = segmenter.SegmentDepth(frame.depth, camera.intrinsics, camera.X_WC);
  ASSERT_TRUE(r.ok()) << r.message;
  const SegmentationMetrics m = ScoreSegmentation(segmenter.cloud(), r, frame.truth);
  EXPECT_EQ(m.objects_total, 4);   // the can hides behind the cereal box
  EXPECT_EQ(m.objects_hidden, 1);
  ExpectAccurate(m, 0.75, "noiseless");
  EXPECT_LT(m.table_normal_error_deg, 0.05);
  EXPECT_LT(m.table_height_error_mm, 0.5);
  // Fully visible objects are fitted tightly: the tall can (yaw-free) and the book.
  for (const auto& o : m.per_object)
    if (o.name == "tall_can" || o.name == "book") {
      EXPECT_GT(o.best_iou, 0.85) << o.name;
    }
  // Replace-all obstacles: the table first, then one per object; ids match the objects.
  ASSERT_EQ(r.obstacles.size(), r.objects.size() + 1);
  EXPECT_EQ(r.obstacles[0].kind, ObstacleKind::kTable);
  EXPECT_EQ(r.obstacles[0].name, "table");
  for (std::size_t k = 0; k < r.objects.size(); ++k) {
    EXPECT_EQ(r.obstacles[k + 1].id, r.objects[k].id);
    EXPECT_EQ(r.obstacles[k + 1].kind, ObstacleKind::kObject);
    if (k > 0) {
      EXPECT_GE(r.objects[k - 1].num_points, r.objects[k].num_points);
    }
  }
  // The table box: top on the plane, 4 cm thick, its visible extent inside the true table.
  const OrientedBox& table = r.table_box;
  EXPECT_NEAR((table.X_FB * Vector3(0, 0, table.size.z() / 2)).z(), -0.19, 0.002);
  EXPECT_NEAR(table.size.z(), 0.04, 1e-9);
  EXPECT_GT(table.size.x() * table.size.y(), 0.5 * 0.8 * 1.4);
  // Every object box stands on the table and contains its cluster.
  for (const auto& o : r.objects) {
    EXPECT_NEAR((o.oriented.X_FB * Vector3(0, 0, -o.oriented.size.z() / 2)).z(), -0.19, 0.002);
    EXPECT_NEAR(o.oriented_padded.size.x(), o.oriented.size.x() + 0.02, 1e-9);
    EXPECT_LE(o.oriented.volume(), 1.01 * o.aabb.volume());
  }
}

TEST(SegmenterTest, NoisyTabletopReachesTheAccuracyTargets) {
  const SyntheticScene scene = SyntheticScene::DefaultTabletop();
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    const SyntheticCamera camera = NoisyPedestal(seed);
    const SyntheticFrame frame = RenderSynthetic(scene, camera);
    Segmenter segmenter;
    const SegmentationResult r = segmenter.SegmentDepth(frame.depth, camera.intrinsics, camera.X_WC);
    ASSERT_TRUE(r.ok()) << r.message;
    ExpectAccurate(ScoreSegmentation(segmenter.cloud(), r, frame.truth), 0.7, "seed " + std::to_string(seed));
  }
}

// The default tabletop with both arms reaching over it, through the noisy pedestal camera.
struct ReachingView {
  const RobotModel& model = test::Baxter();
  VectorX q = test::ReachingOverTable(model);
  SyntheticCamera camera = NoisyPedestal();
  SyntheticFrame frame;
  ReachingView() {
    SyntheticScene scene = SyntheticScene::DefaultTabletop();
    scene.AddRobot(model, q);
    frame = RenderSynthetic(scene, camera);
  }
  // The frame segmented from its depth image, with the self-filter of the model at q (or without).
  SegmentationResult Segment(Segmenter& segmenter, bool self_filter = true) const {
    return self_filter ? segmenter.SegmentDepth(frame.depth, camera.intrinsics, camera.X_WC, &model, &q)
                       : segmenter.SegmentDepth(frame.depth, camera.intrinsics, camera.X_WC);
  }
};

TEST(SegmenterTest, SelfFilterRemovesTheArmsReachingOverTheTable) {
  const ReachingView view;
  Segmenter segmenter(test::BaxterSegmentation());
  const SegmentationResult r = view.Segment(segmenter);
  ASSERT_TRUE(r.ok()) << r.message;
  const SegmentationMetrics m = ScoreSegmentation(segmenter.cloud(), r, view.frame.truth);
  EXPECT_GT(r.num_robot, 5000);  // the arms are in view
  EXPECT_LE(m.arm_points_left, 0.005);
  EXPECT_EQ(m.robot_clusters, 0);
  EXPECT_EQ(m.objects_matched, m.objects_total);
  EXPECT_GE(m.object_points_covered, 0.999);
  EXPECT_FALSE(r.robot_capsules.empty());

  // Without the self-filter the arms become obstacles.
  const SegmentationResult unfiltered = view.Segment(segmenter, /*self_filter=*/false);
  const SegmentationMetrics u = ScoreSegmentation(segmenter.cloud(), unfiltered, view.frame.truth);
  EXPECT_GT(u.arm_points_left, 0.9);
  EXPECT_GE(u.robot_clusters, 1);
}

TEST(SegmenterTest, PclMethodsGiveTheSameObstacles) {
  const SyntheticScene scene = SyntheticScene::DefaultTabletop();
  const SyntheticCamera camera = NoisyPedestal();
  const SyntheticFrame frame = RenderSynthetic(scene, camera);
  Segmenter fast;
  const SegmentationResult a = fast.SegmentDepth(frame.depth, camera.intrinsics, camera.X_WC);
  SegmentationParams params;
  params.plane.method = PlaneMethod::kPcl;
  params.cluster.method = ClusterMethod::kKdTree;
  Segmenter pcl(params);
  const SegmentationResult b = pcl.SegmentDepth(frame.depth, camera.intrinsics, camera.X_WC);
  ASSERT_TRUE(a.ok());
  ASSERT_TRUE(b.ok());
  EXPECT_LT(AngleBetweenDeg(a.table_plane.normal, b.table_plane.normal), 0.2);
  EXPECT_NEAR(a.table_plane.offset, b.table_plane.offset, 0.002);
  ASSERT_EQ(a.objects.size(), b.objects.size());
  for (std::size_t k = 0; k < a.objects.size(); ++k) {
    EXPECT_NEAR(a.objects[k].num_points, b.objects[k].num_points, 0.02 * b.objects[k].num_points) << k;
    EXPECT_GT(BoxIoU(a.objects[k].oriented, b.objects[k].oriented), 0.9) << k;
  }
}

// method: paper runs PCL's SACSegmentation and k-d tree clustering: the same obstacles as naming those
// two algorithms one by one, and the accuracy targets on a noisy frame with the arms over the table.
TEST(SegmenterTest, PaperMethodRunsThePclAlgorithmsAccurately) {
  const ReachingView view;
  SegmentationParams paper_params = test::BaxterSegmentation();
  paper_params.method = SegmentationMethod::kPaper;
  Segmenter paper(paper_params);
  const SegmentationResult a = view.Segment(paper);
  SegmentationParams named = test::BaxterSegmentation();
  named.plane.method = PlaneMethod::kPcl;
  named.cluster.method = ClusterMethod::kKdTree;
  Segmenter pcl(named);
  const SegmentationResult b = view.Segment(pcl);
  ASSERT_TRUE(a.ok()) << a.message;
  ASSERT_TRUE(b.ok()) << b.message;
  EXPECT_GT(a.num_robot, 1000);
  ASSERT_EQ(a.obstacles.size(), b.obstacles.size());
  for (std::size_t k = 0; k < a.obstacles.size(); ++k) {
    EXPECT_TRUE(a.obstacles[k].X_FB.isApprox(b.obstacles[k].X_FB)) << k;
    EXPECT_TRUE(a.obstacles[k].size.isApprox(b.obstacles[k].size)) << k;
  }
  // As accurate as the shipped method on the same frame (the hands hide some of the table from both).
  const SegmentationMetrics m = ScoreSegmentation(paper.cloud(), a, view.frame.truth);
  Segmenter fast(test::BaxterSegmentation());
  const SegmentationResult c = view.Segment(fast);
  const SegmentationMetrics f = ScoreSegmentation(fast.cloud(), c, view.frame.truth);
  EXPECT_EQ(m.objects_matched, m.objects_total);
  EXPECT_EQ(m.objects_total, f.objects_total);
  EXPECT_NEAR(m.mean_iou, f.mean_iou, 0.01);
  EXPECT_GE(m.mean_iou, 0.75);
  EXPECT_GE(m.object_points_covered, 0.999);
  EXPECT_NEAR(m.table_recall, f.table_recall, 0.005);
  EXPECT_GE(m.table_precision, 0.95);
  EXPECT_LT(m.table_normal_error_deg, 1.0);
  EXPECT_LE(m.arm_points_left, 0.005);
  EXPECT_EQ(m.robot_clusters, 0);
}

TEST(SegmenterTest, UnorganizedShuffledCloudGivesTheSameObjects) {
  const SyntheticScene scene = SyntheticScene::DefaultTabletop();
  const SyntheticCamera camera = NoisyPedestal();
  const SyntheticFrame frame = RenderSynthetic(scene, camera);
  Segmenter organized;
  const SegmentationResult a = organized.SegmentDepth(frame.depth, camera.intrinsics, camera.X_WC);
  // The same finite points, shuffled, as an unorganized cloud: k-d tree clustering.
  PointCloud flat;
  for (const auto& p : organized.cloud().points)
    if (IsFinitePoint(p)) flat.points.push_back(p);
  std::shuffle(flat.points.begin(), flat.points.end(), std::mt19937_64(1));
  flat.width = int(flat.points.size());
  flat.height = 1;
  flat.sensor_origin = organized.cloud().sensor_origin;
  Segmenter unorganized;
  const SegmentationResult b = unorganized.Segment(flat);
  ASSERT_TRUE(b.ok());
  ASSERT_EQ(a.objects.size(), b.objects.size());
  for (std::size_t k = 0; k < a.objects.size(); ++k) EXPECT_GT(BoxIoU(a.objects[k].oriented, b.objects[k].oriented), 0.9);
}

TEST(SegmenterTest, BadInputGivesADistinctStatusNeverACrash) {
  Segmenter segmenter;
  PointCloud empty;
  EXPECT_EQ(segmenter.Segment(empty).status, SegmentationStatus::kEmptyCloud);

  PointCloud nan;
  nan.width = 4;
  nan.height = 3;
  nan.points.assign(12, Eigen::Vector3f::Constant(kNaN));
  const SegmentationResult all_nan = segmenter.Segment(nan);
  EXPECT_EQ(all_nan.status, SegmentationStatus::kEmptyCloud);
  EXPECT_NE(all_nan.message.find("NaN"), std::string::npos);
  EXPECT_EQ(all_nan.labels.size(), 12u);

  PointCloud far;
  far.width = 2;
  far.height = 1;
  far.points = {Eigen::Vector3f(10, 0, 0), Eigen::Vector3f(0, 10, 0)};
  EXPECT_EQ(segmenter.Segment(far).status, SegmentationStatus::kAllCropped);

  // A vertical wall only: no plane near horizontal.
  PointCloud wall;
  for (int i = 0; i < 100; ++i)
    for (int k = 0; k < 100; ++k) wall.points.emplace_back(0.8f, -0.5f + 0.01f * i, -0.3f + 0.007f * k);
  wall.width = int(wall.points.size());
  wall.height = 1;
  const SegmentationResult no_plane = segmenter.Segment(wall);
  EXPECT_EQ(no_plane.status, SegmentationStatus::kNoPlane);
  EXPECT_FALSE(no_plane.message.empty());
  EXPECT_TRUE(no_plane.obstacles.empty());

  // Camera poses that are not poses.
  const SyntheticCamera camera = SyntheticCamera::DefaultPedestal();
  const ImageF depth(camera.intrinsics.width, camera.intrinsics.height, 1, 1.0f);
  Pose bad = camera.X_WC;
  bad.translation().y() = std::numeric_limits<double>::infinity();
  EXPECT_EQ(segmenter.SegmentDepth(depth, camera.intrinsics, bad).status, SegmentationStatus::kInvalidPose);
  Pose scaled = camera.X_WC;
  scaled.linear() *= 2.0;
  EXPECT_EQ(segmenter.SegmentDepth(depth, camera.intrinsics, scaled).status, SegmentationStatus::kInvalidPose);
  const ImageF all_nan_depth(camera.intrinsics.width, camera.intrinsics.height, 1, kNaN);
  EXPECT_EQ(segmenter.SegmentDepth(all_nan_depth, camera.intrinsics, camera.X_WC).status, SegmentationStatus::kEmptyCloud);
  // A depth image of the wrong size is misuse.
  EXPECT_THROW(segmenter.SegmentDepth(ImageF(10, 10, 1, 1.f), camera.intrinsics, camera.X_WC), Error);

  // Joint positions: the wrong count is misuse, a NaN is a status.
  const RobotModel& model = test::Baxter();
  const SyntheticFrame frame = RenderSynthetic(SyntheticScene::DefaultTabletop(), camera);
  const VectorX short_q = VectorX::Zero(3);
  EXPECT_THROW(segmenter.SegmentDepth(frame.depth, camera.intrinsics, camera.X_WC, &model, &short_q), Error);
  VectorX nan_q = VectorX::Zero(Eigen::Index(model.movable_joints().size()));
  nan_q[4] = std::numeric_limits<double>::quiet_NaN();
  const SegmentationResult bad_q = segmenter.SegmentDepth(frame.depth, camera.intrinsics, camera.X_WC, &model, &nan_q);
  EXPECT_EQ(bad_q.status, SegmentationStatus::kInvalidJointPositions);
  EXPECT_NE(bad_q.message.find(model.joints()[model.movable_joints()[4]].name), std::string::npos);
  EXPECT_THROW(segmenter.SegmentDepth(frame.depth, camera.intrinsics, camera.X_WC, &model, nullptr), Error);

  // Invalid parameters are misuse.
  SegmentationParams params;
  params.cluster.tolerance = 0;
  EXPECT_THROW(Segmenter{params}, Error);
}

TEST(SegmenterTest, InfinitePointsAreNoPointsAndTheFirstIsNoted) {
  const SyntheticScene scene = SyntheticScene::DefaultTabletop();
  const SyntheticCamera camera = SyntheticCamera::DefaultPedestal();
  Segmenter segmenter;
  const SyntheticFrame frame = RenderSynthetic(scene, camera);
  const SegmentationResult clean_depth = segmenter.SegmentDepth(frame.depth, camera.intrinsics, camera.X_WC);
  ASSERT_TRUE(clean_depth.ok()) << clean_depth.message;
  EXPECT_EQ(segmenter.first_infinite_point(), -1) << "depth images give finite points or NaN";
  PointCloud cloud = segmenter.cloud();  // world frame, organized, NaN where nothing was seen
  const SegmentationResult clean = segmenter.Segment(cloud);
  EXPECT_EQ(segmenter.first_infinite_point(), -1);
  // Infinite coordinates at two indices, one NaN before them: the first infinite one is named; the
  // segmentation treats both as no point (the same obstacles as without them, both labelled INVALID).
  const float inf = std::numeric_limits<float>::infinity();
  std::size_t a = 0;
  while (!IsFinitePoint(cloud.points[a])) ++a;
  const std::size_t b = cloud.size() - 1;
  cloud.points[a] = Eigen::Vector3f(0.5f, inf, 0.8f);
  cloud.points[b] = Eigen::Vector3f(-inf, 0, 0);
  cloud.points[a - (a > 0 ? 1 : 0)] = Eigen::Vector3f::Constant(kNaN);
  const SegmentationResult with_inf = segmenter.Segment(cloud);
  ASSERT_TRUE(with_inf.ok()) << with_inf.message;
  EXPECT_EQ(segmenter.first_infinite_point(), std::ptrdiff_t(a));
  EXPECT_EQ(with_inf.labels[a], PointLabel::kInvalid);
  EXPECT_EQ(with_inf.labels[b], PointLabel::kInvalid);
  EXPECT_EQ(with_inf.obstacles.size(), clean.obstacles.size());
  // Without the crop box too.
  SegmentationParams no_crop;
  no_crop.crop.enabled = false;
  Segmenter uncropped(no_crop);
  (void)uncropped.Segment(cloud);
  EXPECT_EQ(uncropped.first_infinite_point(), std::ptrdiff_t(a));
  // A later call forgets it.
  (void)segmenter.Segment(segmenter.cloud());
  EXPECT_EQ(segmenter.first_infinite_point(), -1);
}

TEST(SegmenterTest, GroundTruthFromShapesAgreesWithTheRenderedTruth) {
  const RobotModel& model = test::Baxter();
  SyntheticScene scene = SyntheticScene::DefaultTabletop();
  scene.AddRobot(model, test::ReachingOverTable(model));
  for (bool noisy : {false, true}) {
    const SyntheticCamera camera = noisy ? NoisyPedestal() : SyntheticCamera::DefaultPedestal();
    const SyntheticFrame frame = RenderSynthetic(scene, camera);
    const PointCloud cloud = PointCloudFromDepth(frame.depth, camera.intrinsics, camera.X_WC);
    const SegmentationGroundTruth truth = GroundTruthForCloud(scene, cloud, noisy ? 0.015 : 0.002);
    int finite = 0, same = 0;
    for (std::size_t i = 0; i < cloud.size(); ++i) {
      if (!IsFinitePoint(cloud.points[i])) continue;
      ++finite;
      same += truth.point_truth[i] == frame.truth.point_truth[i];
    }
    EXPECT_GT(finite, 200000);
    EXPECT_GE(double(same) / finite, noisy ? 0.98 : 0.995) << (noisy ? "noisy" : "noiseless");
  }
  SyntheticShape box{ShapeType::kBox, Vector3(2, 2, 2), Pose::Identity(), 0};
  EXPECT_NEAR(SignedDistance(box, Vector3(0, 0, 0)), -1, 1e-12);
  EXPECT_NEAR(SignedDistance(box, Vector3(4, 0, 0)), 3, 1e-12);
  SyntheticShape cylinder{ShapeType::kCylinder, Vector3(0.5, 2, 0), Pose::Identity(), 0};
  EXPECT_NEAR(SignedDistance(cylinder, Vector3(1, 0, 0)), 0.5, 1e-12);
  EXPECT_NEAR(SignedDistance(cylinder, Vector3(0, 0, 1.5)), 0.5, 1e-12);
}

TEST(SegmenterTest, StatusNamesAndJson) {
  EXPECT_EQ(to_string(SegmentationStatus::kOk), "ok");
  EXPECT_EQ(to_string(SegmentationStatus::kNoPlane), "no_plane");
  EXPECT_EQ(to_string(SegmentationStatus::kInvalidPose), "invalid_pose");
  const SyntheticCamera camera = SyntheticCamera::DefaultPedestal();
  const SyntheticFrame frame = RenderSynthetic(SyntheticScene::DefaultTabletop(), camera);
  Segmenter segmenter;
  const SegmentationResult r = segmenter.SegmentDepth(frame.depth, camera.intrinsics, camera.X_WC);
  const nlohmann::json j = r.ToJson();
  EXPECT_EQ(j["status"], "ok");
  EXPECT_EQ(j["objects"].size(), r.objects.size());
  EXPECT_TRUE(j["time_ms"].contains("plane"));
  const nlohmann::json o = ObstaclesToJson(r.obstacles, "world");
  EXPECT_TRUE(o["replace_all"].get<bool>());
  EXPECT_EQ(o["obstacles"][0]["kind"], "table");
  EXPECT_EQ(o["obstacles"].size(), r.obstacles.size());
}

}  // namespace
}  // namespace vsrrt
