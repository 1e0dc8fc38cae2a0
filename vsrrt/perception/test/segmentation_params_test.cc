#include "vsrrt/perception/segmentation_params.h"

#include <gtest/gtest.h>

#include "vsrrt/common/error.h"
#include "vsrrt/common/file_io.h"

namespace vsrrt {
namespace {

std::string ErrorOf(const std::string& yaml) {
  try {
    SegmentationParams::FromYaml(YAML::Load(yaml), "test.yaml");
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(SegmentationParamsTest, DefaultsAndPresetsAreValid) {
  EXPECT_NO_THROW(SegmentationParams{}.Validate());
  EXPECT_NO_THROW(SegmentationParams::CameraFramePreset().Validate());
  const SegmentationParams camera = SegmentationParams::CameraFramePreset();
  EXPECT_FALSE(camera.crop.enabled);
  EXPECT_FALSE(camera.plane.constrain_normal);
  EXPECT_EQ(camera.preset, "camera");
}

TEST(SegmentationParamsTest, YamlOverridesFieldsOfThePreset) {
  const SegmentationParams p = SegmentationParams::FromYaml(YAML::Load(R"(
preset: camera
plane: {method: pcl, distance_threshold: 0.02, expected_normal: [0, -1, -1], seed: 42}
cluster: {method: kdtree, tolerance: 0.03, min_size: 10}
self_filter: {arms: [{base_link: base, tip_link: left_wrist}], link_radius: {left_wrist: 0.1}, hand_link_capsules: false}
box: {obstacle: axis_aligned, padding: 0.0}
)"), "test.yaml");
  EXPECT_EQ(p.preset, "camera");
  EXPECT_FALSE(p.crop.enabled);  // from the preset
  EXPECT_EQ(p.plane.method, PlaneMethod::kPcl);
  EXPECT_DOUBLE_EQ(p.plane.distance_threshold, 0.02);
  EXPECT_TRUE(p.plane.expected_normal.isApprox(Vector3(0, -1, -1)));
  EXPECT_EQ(p.plane.seed, 42u);
  EXPECT_EQ(p.cluster.method, ClusterMethod::kKdTree);
  EXPECT_EQ(p.cluster.min_size, 10);
  ASSERT_EQ(p.self_filter.arms.size(), 1u);
  EXPECT_EQ(p.self_filter.arms[0].tip_link, "left_wrist");
  EXPECT_DOUBLE_EQ(p.self_filter.link_radius.at("left_wrist"), 0.1);
  EXPECT_FALSE(p.self_filter.hand_link_capsules);
  EXPECT_EQ(p.box.obstacle, ObstacleBoxType::kAxisAligned);
}

TEST(SegmentationParamsTest, JsonRecordReadsBackAsTheSameParameters) {
  SegmentationParams p = SegmentationParams::CameraFramePreset();
  p.plane.seed = 7;
  p.cluster.tolerance = 0.015;
  p.self_filter.link_radius["left_hand"] = 0.05;
  p.self_filter.hand_link_capsules = false;
  const nlohmann::json record = p.ToJson();
  // JSON is YAML: the run record is itself a parameter file.
  const SegmentationParams q = SegmentationParams::FromYaml(YAML::Load(record.dump()), "record.json");
  EXPECT_EQ(q.ToJson(), record);
}

TEST(SegmentationParamsTest, PaperMethodReadsAndRecordsThePclAlgorithms) {
  const SegmentationParams p = SegmentationParams::FromYaml(YAML::Load("method: paper"), "test.yaml");
  EXPECT_EQ(p.method, SegmentationMethod::kPaper);
  // The record names what runs, and reads back as the same pipeline.
  const nlohmann::json record = p.ToJson();
  EXPECT_EQ(record["method"], "paper");
  EXPECT_EQ(record["plane"]["method"], "pcl");
  EXPECT_EQ(record["cluster"]["method"], "kdtree");
  const SegmentationParams q = SegmentationParams::FromYaml(YAML::Load(record.dump()), "record.json");
  EXPECT_EQ(q.method, SegmentationMethod::kPaper);
  EXPECT_EQ(q.ToJson(), record);
  // Naming the paper's own algorithms is allowed; contradicting them is an error naming the field.
  EXPECT_NO_THROW(SegmentationParams::FromYaml(YAML::Load("{method: paper, plane: {method: pcl}}"), "t.yaml"));
  EXPECT_NE(ErrorOf("{method: paper, plane: {method: fast}}").find("plane: field 'method' = 'fast'"), std::string::npos);
  EXPECT_NE(ErrorOf("{method: paper, cluster: {method: organized}}").find("'organized' contradicts"), std::string::npos);
  EXPECT_NE(ErrorOf("method: quick").find("'quick' is not one of: fast, paper"), std::string::npos);
  EXPECT_EQ(ParseSegmentationMethod("paper"), SegmentationMethod::kPaper);
  EXPECT_EQ(to_string(SegmentationMethod::kFast), "fast");
  try {
    ParseSegmentationMethod("pcl");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("'pcl' is not one of: fast, paper"), std::string::npos);
  }
}

TEST(SegmentationParamsTest, BadFieldsAreNamed) {
  EXPECT_NE(ErrorOf("plane: {distance_treshold: 0.01}").find("distance_treshold"), std::string::npos);
  EXPECT_NE(ErrorOf("plane: {method: magic}").find("magic"), std::string::npos);
  EXPECT_NE(ErrorOf("preset: moon").find("moon"), std::string::npos);
  EXPECT_NE(ErrorOf("cluster: {tolerance: -1}").find("cluster.tolerance"), std::string::npos);
  EXPECT_NE(ErrorOf("cluster: {min_size: 10, max_size: 5}").find("max_size"), std::string::npos);
  EXPECT_NE(ErrorOf("crop: {min: [0, 0, 1], max: [1, 1, 0]}").find("crop.min"), std::string::npos);
  EXPECT_NE(ErrorOf("plane: {expected_normal: [0, 0, 0]}").find("expected_normal"), std::string::npos);
  EXPECT_NE(ErrorOf("plane: {max_iterations: many}").find("max_iterations"), std::string::npos);
  EXPECT_NE(ErrorOf("colour: red").find("colour"), std::string::npos);
  EXPECT_NE(ErrorOf("cluster: {min_size: 10, max_size: 5}").find("test.yaml"), std::string::npos);
}

TEST(SegmentationParamsTest, MissingFileIsNamed) {
  try {
    LoadSegmentationParams("/nonexistent/perception.yaml");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/perception.yaml"), std::string::npos);
  }
}

TEST(SegmentationParamsTest, ShippedConfigFilesMatchThePresets) {
  const SegmentationParams world = LoadSegmentationParams(ResolveDataPath("vsrrt/perception/config/world.yaml"));
  EXPECT_EQ(world.ToJson(), SegmentationParams{}.ToJson());
  const SegmentationParams camera = LoadSegmentationParams(ResolveDataPath("vsrrt/perception/config/camera.yaml"));
  EXPECT_EQ(camera.ToJson(), SegmentationParams::CameraFramePreset().ToJson());
}

TEST(SegmentationParamsTest, EnumNames) {
  EXPECT_EQ(to_string(PlaneMethod::kFast), "fast");
  EXPECT_EQ(to_string(ClusterMethod::kOrganized), "organized");
  EXPECT_EQ(to_string(ObstacleBoxType::kOriented), "oriented");
}

}  // namespace
}  // namespace vsrrt
