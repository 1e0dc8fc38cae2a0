#include "vsrrt/perception/segmentation_params.h"

#include <algorithm>
#include <cmath>
#include <set>

#include "vsrrt/common/error.h"
#include "vsrrt/common/file_io.h"

namespace vsrrt {
namespace {


template <typename T>
void Read(const YAML::Node& node, const std::string& key, const std::string& context, T* value) {
  *value = ReadFieldOr<T>(node, key, context, *value);
}

void ReadVec(const YAML::Node& node, const std::string& key, const std::string& context, Vector3* value) {
  if (node && node[key]) *value = ReadVector3(node, key, context);
}

template <typename E>
void ReadEnum(const YAML::Node& node, const std::string& key, const std::string& context,
              const std::vector<std::pair<std::string, E>>& names, E* value) {
  if (!node || !node[key]) return;
  const std::string text = ReadField<std::string>(node, key, context);
  std::vector<std::string> known;
  for (const auto& [name, e] : names) {
    if (name == text) {
      *value = e;
      return;
    }
    known.push_back(name);
  }
  Throw("{}: field '{}' = '{}' is not one of: {}", context, key, text, fmt::join(known, ", "));
}

const std::vector<std::pair<std::string, SegmentationMethod>> kMethods{{"fast", SegmentationMethod::kFast},
                                                                       {"paper", SegmentationMethod::kPaper}};
const std::vector<std::pair<std::string, PlaneMethod>> kPlaneMethods{{"fast", PlaneMethod::kFast},
                                                                     {"pcl", PlaneMethod::kPcl}};
const std::vector<std::pair<std::string, ClusterMethod>> kClusterMethods{
    {"auto", ClusterMethod::kAuto}, {"organized", ClusterMethod::kOrganized}, {"kdtree", ClusterMethod::kKdTree}};
const std::vector<std::pair<std::string, ObstacleBoxType>> kBoxTypes{{"oriented", ObstacleBoxType::kOriented},
                                                                     {"axis_aligned", ObstacleBoxType::kAxisAligned}};
const std::vector<std::pair<std::string, ObstacleModel>> kObstacleModels{
    {"boxes", ObstacleModel::kBoxes}, {"hulls", ObstacleModel::kHulls}, {"octomap", ObstacleModel::kOctomap}};

template <typename E>
std::string NameOf(const std::vector<std::pair<std::string, E>>& names, E value) {
  for (const auto& [name, e] : names)
    if (e == value) return name;
  return "?";
}

void Positive(double value, const std::string& field) {
  if (!(value > 0) || !std::isfinite(value)) Throw("segmentation parameter '{}' = {} must be > 0", field, value);
}
void NonNegative(double value, const std::string& field) {
  if (!(value >= 0) || !std::isfinite(value)) Throw("segmentation parameter '{}' = {} must be >= 0", field, value);
}

}  // namespace

namespace {

template <typename E>
E ParseName(const std::vector<std::pair<std::string, E>>& names, const std::string& name, const char* what) {
  std::vector<std::string> known;
  for (const auto& [n, m] : names) {
    if (n == name) return m;
    known.push_back(n);
  }
  Throw("{} '{}' is not one of: {}", what, name, fmt::join(known, ", "));
}

}  // namespace

SegmentationMethod ParseSegmentationMethod(const std::string& name) {
  return ParseName(kMethods, name, "segmentation method");
}

ObstacleModel ParseObstacleModel(const std::string& name) { return ParseName(kObstacleModels, name, "obstacle model"); }
std::string to_string(ObstacleModel model) { return NameOf(kObstacleModels, model); }

std::string to_string(SegmentationMethod method) { return NameOf(kMethods, method); }
std::string to_string(PlaneMethod method) { return NameOf(kPlaneMethods, method); }
std::string to_string(ClusterMethod method) { return NameOf(kClusterMethods, method); }
std::string to_string(ObstacleBoxType type) { return NameOf(kBoxTypes, type); }

SegmentationParams SegmentationParams::CameraFramePreset() {
  SegmentationParams p;
  p.preset = "camera";
  p.crop.enabled = false;
  p.plane.constrain_normal = false;
  p.plane.expected_normal = Vector3(0, -1, 0);  // image "up" in an optical frame; used only when constrained
  p.plane.max_normal_angle_deg = 60;
  p.self_filter.enabled = false;
  return p;
}

SegmentationParams SegmentationParams::FromYaml(const YAML::Node& node, const std::string& context) {
  CheckFields(node, {"preset", "method", "crop", "plane", "table", "self_filter", "cluster", "box", "obstacles", "octomap",
               "self_calibrate_camera", "camera_calibration"},
              context);
  SegmentationParams p;
  const std::string preset = ReadFieldOr<std::string>(node, "preset", context, "world");
  if (preset == "camera")
    p = CameraFramePreset();
  else if (preset != "world")
    Throw("{}: field 'preset' = '{}' is not one of: world, camera", context, preset);
  ReadEnum(node, "method", context, kMethods, &p.method);

  const YAML::Node crop = node["crop"];
  const std::string crop_ctx = context + ": crop";
  CheckFields(crop, {"enabled", "min", "max"}, crop_ctx);
  Read(crop, "enabled", crop_ctx, &p.crop.enabled);
  ReadVec(crop, "min", crop_ctx, &p.crop.min);
  ReadVec(crop, "max", crop_ctx, &p.crop.max);

  const YAML::Node plane = node["plane"];
  const std::string plane_ctx = context + ": plane";
  CheckFields(plane,
            {"method", "distance_threshold", "constrain_normal", "expected_normal", "max_normal_angle_deg",
             "max_iterations", "probability", "sample_size", "refine_iterations", "min_inliers", "below_margin", "seed"},
            plane_ctx);
  ReadEnum(plane, "method", plane_ctx, kPlaneMethods, &p.plane.method);
  Read(plane, "distance_threshold", plane_ctx, &p.plane.distance_threshold);
  Read(plane, "constrain_normal", plane_ctx, &p.plane.constrain_normal);
  ReadVec(plane, "expected_normal", plane_ctx, &p.plane.expected_normal);
  Read(plane, "max_normal_angle_deg", plane_ctx, &p.plane.max_normal_angle_deg);
  Read(plane, "max_iterations", plane_ctx, &p.plane.max_iterations);
  Read(plane, "probability", plane_ctx, &p.plane.probability);
  Read(plane, "sample_size", plane_ctx, &p.plane.sample_size);
  Read(plane, "refine_iterations", plane_ctx, &p.plane.refine_iterations);
  Read(plane, "min_inliers", plane_ctx, &p.plane.min_inliers);
  Read(plane, "below_margin", plane_ctx, &p.plane.below_margin);
  Read(plane, "seed", plane_ctx, &p.plane.seed);

  const YAML::Node table = node["table"];
  const std::string table_ctx = context + ": table";
  CheckFields(table, {"thickness", "padding"}, table_ctx);
  Read(table, "thickness", table_ctx, &p.table.thickness);
  Read(table, "padding", table_ctx, &p.table.padding);

  const YAML::Node self = node["self_filter"];
  const std::string self_ctx = context + ": self_filter";
  CheckFields(self, {"enabled", "arms", "radius_from_model", "radius", "link_radius", "padding", "tip_extension", "hand_link_capsules"}, self_ctx);
  Read(self, "enabled", self_ctx, &p.self_filter.enabled);
  Read(self, "radius_from_model", self_ctx, &p.self_filter.radius_from_model);
  Read(self, "radius", self_ctx, &p.self_filter.radius);
  Read(self, "padding", self_ctx, &p.self_filter.padding);
  Read(self, "tip_extension", self_ctx, &p.self_filter.tip_extension);
  Read(self, "hand_link_capsules", self_ctx, &p.self_filter.hand_link_capsules);
  if (self && self["arms"]) {
    const YAML::Node arms = self["arms"];
    if (!arms.IsSequence()) Throw("{}: field 'arms' must be a list of {{base_link, tip_link}}", self_ctx);
    p.self_filter.arms.clear();
    for (std::size_t i = 0; i < arms.size(); ++i) {
      const std::string arm_ctx = fmt::format("{}.arms[{}]", self_ctx, i);
      CheckFields(arms[i], {"base_link", "tip_link"}, arm_ctx);
      p.self_filter.arms.push_back({ReadField<std::string>(arms[i], "base_link", arm_ctx),
                                    ReadField<std::string>(arms[i], "tip_link", arm_ctx)});
    }
  }
  if (self && self["link_radius"]) {
    const YAML::Node radii = self["link_radius"];
    if (!radii.IsMap()) Throw("{}: field 'link_radius' must be a map of link name to radius [m]", self_ctx);
    for (const auto& kv : radii)
      p.self_filter.link_radius[kv.first.as<std::string>()] =
          ReadField<double>(radii, kv.first.as<std::string>(), self_ctx + ".link_radius");
  }

  const YAML::Node cluster = node["cluster"];
  const std::string cluster_ctx = context + ": cluster";
  CheckFields(cluster, {"method", "tolerance", "min_size", "max_size", "max_pixel_gap"}, cluster_ctx);
  ReadEnum(cluster, "method", cluster_ctx, kClusterMethods, &p.cluster.method);
  Read(cluster, "tolerance", cluster_ctx, &p.cluster.tolerance);
  Read(cluster, "min_size", cluster_ctx, &p.cluster.min_size);
  Read(cluster, "max_size", cluster_ctx, &p.cluster.max_size);
  Read(cluster, "max_pixel_gap", cluster_ctx, &p.cluster.max_pixel_gap);

  const YAML::Node box = node["box"];
  const std::string box_ctx = context + ": box";
  CheckFields(box, {"padding", "extend_to_table", "obstacle", "hull_bin", "trim_fraction"}, box_ctx);
  Read(box, "padding", box_ctx, &p.box.padding);
  Read(box, "extend_to_table", box_ctx, &p.box.extend_to_table);
  ReadEnum(box, "obstacle", box_ctx, kBoxTypes, &p.box.obstacle);
  Read(box, "hull_bin", box_ctx, &p.box.hull_bin);
  Read(box, "trim_fraction", box_ctx, &p.box.trim_fraction);
  ReadEnum(node, "obstacles", context, kObstacleModels, &p.obstacles);
  const YAML::Node octomap = node["octomap"];
  const std::string octomap_ctx = context + ": octomap";
  CheckFields(octomap, {"resolution", "max_range"}, octomap_ctx);
  Read(octomap, "resolution", octomap_ctx, &p.octomap.resolution);
  Read(octomap, "max_range", octomap_ctx, &p.octomap.max_range);
  Read(node, "self_calibrate_camera", context, &p.self_calibrate_camera);
  if (node["camera_calibration"])
    p.camera_calibration = CameraSelfCalibrationParams::FromYaml(node["camera_calibration"], context + ": camera_calibration");

  // The paper's method fixes the plane and cluster algorithms: a file asking for others contradicts itself.
  if (p.method == SegmentationMethod::kPaper) {
    if (plane && plane["method"] && p.plane.method != PlaneMethod::kPcl)
      Throw("{}: plane: field 'method' = '{}' contradicts method 'paper' (PCL's SACSegmentation)", context,
            to_string(p.plane.method));
    if (cluster && cluster["method"] && p.cluster.method != ClusterMethod::kKdTree)
      Throw("{}: cluster: field 'method' = '{}' contradicts method 'paper' (PCL's k-d tree clustering)", context,
            to_string(p.cluster.method));
  }
  WithErrorContext(context, [&] { p.Validate(); });
  return p;
}

void SegmentationParams::Validate() const {
  if (crop.enabled)
    for (int i = 0; i < 3; ++i)
      if (!(crop.min[i] < crop.max[i]))
        Throw("segmentation parameter 'crop.min' {} must be below 'crop.max' {} on every axis", ToString(crop.min),
              ToString(crop.max));
  Positive(plane.distance_threshold, "plane.distance_threshold");
  if (!(plane.expected_normal.norm() > 1e-9) || !plane.expected_normal.allFinite())
    Throw("segmentation parameter 'plane.expected_normal' {} must be a non-zero vector", ToString(plane.expected_normal));
  if (!(plane.max_normal_angle_deg > 0 && plane.max_normal_angle_deg <= 90))
    Throw("segmentation parameter 'plane.max_normal_angle_deg' = {} must be in (0, 90]", plane.max_normal_angle_deg);
  if (plane.max_iterations < 1) Throw("segmentation parameter 'plane.max_iterations' = {} must be >= 1", plane.max_iterations);
  if (!(plane.probability > 0 && plane.probability < 1))
    Throw("segmentation parameter 'plane.probability' = {} must be in (0, 1)", plane.probability);
  if (plane.sample_size < 3) Throw("segmentation parameter 'plane.sample_size' = {} must be >= 3", plane.sample_size);
  if (plane.refine_iterations < 0)
    Throw("segmentation parameter 'plane.refine_iterations' = {} must be >= 0", plane.refine_iterations);
  if (plane.min_inliers < 3) Throw("segmentation parameter 'plane.min_inliers' = {} must be >= 3", plane.min_inliers);
  NonNegative(plane.below_margin, "plane.below_margin");
  NonNegative(table.thickness, "table.thickness");
  NonNegative(table.padding, "table.padding");
  NonNegative(self_filter.radius, "self_filter.radius");
  NonNegative(self_filter.padding, "self_filter.padding");
  NonNegative(self_filter.tip_extension, "self_filter.tip_extension");
  for (const auto& [link, r] : self_filter.link_radius) NonNegative(r, "self_filter.link_radius." + link);
  for (std::size_t i = 0; i < self_filter.arms.size(); ++i)
    if (self_filter.arms[i].base_link.empty() || self_filter.arms[i].tip_link.empty())
      Throw("segmentation parameter 'self_filter.arms[{}]' needs a base_link and a tip_link", i);
  Positive(cluster.tolerance, "cluster.tolerance");
  if (cluster.min_size < 1) Throw("segmentation parameter 'cluster.min_size' = {} must be >= 1", cluster.min_size);
  if (cluster.max_size < cluster.min_size)
    Throw("segmentation parameter 'cluster.max_size' = {} must be >= cluster.min_size = {}", cluster.max_size,
          cluster.min_size);
  if (cluster.max_pixel_gap < 1)
    Throw("segmentation parameter 'cluster.max_pixel_gap' = {} must be >= 1", cluster.max_pixel_gap);
  NonNegative(box.padding, "box.padding");
  Positive(box.hull_bin, "box.hull_bin");
  if (!(box.trim_fraction >= 0 && box.trim_fraction < 0.5))
    Throw("segmentation parameter 'box.trim_fraction' = {} must be in [0, 0.5)", box.trim_fraction);
  Positive(octomap.resolution, "octomap.resolution");
  if (!(octomap.max_range == -1 || (octomap.max_range > 0 && std::isfinite(octomap.max_range))))
    Throw("segmentation parameter 'octomap.max_range' = {} must be > 0 or -1 (no limit)", octomap.max_range);
  camera_calibration.Validate();
}

nlohmann::json SegmentationParams::ToJson() const {
  using vsrrt::ToJson;
  nlohmann::json arms = nlohmann::json::array();
  for (const auto& a : self_filter.arms) arms.push_back({{"base_link", a.base_link}, {"tip_link", a.tip_link}});
  return {
      {"preset", preset},
      {"method", to_string(method)},
      {"crop", {{"enabled", crop.enabled}, {"min", ToJson(crop.min)}, {"max", ToJson(crop.max)}}},
      {"plane",
       {{"method", to_string(method == SegmentationMethod::kPaper ? PlaneMethod::kPcl : plane.method)},
        {"distance_threshold", plane.distance_threshold},
        {"constrain_normal", plane.constrain_normal},
        {"expected_normal", ToJson(plane.expected_normal)},
        {"max_normal_angle_deg", plane.max_normal_angle_deg},
        {"max_iterations", plane.max_iterations},
        {"probability", plane.probability},
        {"sample_size", plane.sample_size},
        {"refine_iterations", plane.refine_iterations},
        {"min_inliers", plane.min_inliers},
        {"below_margin", plane.below_margin},
        {"seed", plane.seed}}},
      {"table", {{"thickness", table.thickness}, {"padding", table.padding}}},
      {"self_filter",
       {{"enabled", self_filter.enabled},
        {"arms", arms},
        {"radius_from_model", self_filter.radius_from_model},
        {"radius", self_filter.radius},
        {"link_radius", self_filter.link_radius},
        {"padding", self_filter.padding},
        {"tip_extension", self_filter.tip_extension},
        {"hand_link_capsules", self_filter.hand_link_capsules}}},
      {"cluster",
       {{"method", to_string(method == SegmentationMethod::kPaper ? ClusterMethod::kKdTree : cluster.method)},
        {"tolerance", cluster.tolerance},
        {"min_size", cluster.min_size},
        {"max_size", cluster.max_size},
        {"max_pixel_gap", cluster.max_pixel_gap}}},
      {"box",
       {{"padding", box.padding},
        {"extend_to_table", box.extend_to_table},
        {"obstacle", to_string(box.obstacle)},
        {"hull_bin", box.hull_bin},
        {"trim_fraction", box.trim_fraction}}},
      {"obstacles", to_string(obstacles)},
      {"octomap", {{"resolution", octomap.resolution}, {"max_range", octomap.max_range}}},
      {"self_calibrate_camera", self_calibrate_camera},
      {"camera_calibration", camera_calibration.ToJson()},
  };
}

SegmentationParams LoadSegmentationParams(const std::string& path) {
  return SegmentationParams::FromYaml(LoadYamlFile(path), path);
}

}  // namespace vsrrt
