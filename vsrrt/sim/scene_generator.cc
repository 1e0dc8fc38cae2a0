#include "vsrrt/sim/scene_generator.h"

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <random>

#include "vsrrt/common/error.h"
#include "vsrrt/common/file_io.h"
#include "vsrrt/robot/inverse_kinematics.h"
#include "vsrrt/robot/kinematic_chain.h"

namespace vsrrt {
namespace {

struct Footprint {
  double x, y, radius;
};

class Draw {
 public:
  explicit Draw(std::uint64_t seed) : rng_(seed * 0x9E3779B97F4A7C15ULL + 12345) {}
  double Uniform(double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng_); }
  int Int(int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng_); }
  std::uint32_t Seed() { return static_cast<std::uint32_t>(rng_() & 0x7fffffff); }

 private:
  std::mt19937_64 rng_;
};

SceneObject DrawObject(Draw& draw, const SceneGeneratorParams& p, double max_height, const std::string& name) {
  SceneObject o;
  o.name = name;
  o.shape = draw.Uniform(0, 1) < 0.6 ? ObjectShape::kBox : ObjectShape::kCylinder;
  const double height = draw.Uniform(p.min_height, max_height);
  if (o.shape == ObjectShape::kBox) {
    o.size = {draw.Uniform(p.min_side, p.max_side), draw.Uniform(p.min_side, p.max_side), height};
  } else {
    const double d = draw.Uniform(p.min_side, std::min(p.max_side, 0.12));
    o.size = {d, d, height};
  }
  o.texture_seed = draw.Seed();
  return o;
}

double FootprintRadius(const SceneObject& o) { return 0.5 * std::hypot(o.size.x(), o.size.y()); }

bool Overlaps(const std::vector<Footprint>& placed, const Footprint& f, double gap) {
  for (const auto& other : placed)
    if (std::hypot(other.x - f.x, other.y - f.y) < other.radius + f.radius + gap) return true;
  return false;
}

}  // namespace

SceneGeneratorParams ParseSceneGeneratorParams(const YAML::Node& node, const std::string& context,
                                               const SceneGeneratorParams& defaults) {
  SceneGeneratorParams p = defaults;
  if (!node || node.IsNull()) return p;
  CheckFields(node,
              {"min_objects", "max_objects", "min_side", "max_side", "min_height", "max_height", "target_max_height",
               "min_gap", "min_standoff", "max_standoff", "max_goal_yaw", "min_goal_clearance", "target_x_min",
               "target_x_max", "target_y_min", "target_y_max"},
              context);
  p.min_objects = ReadFieldOr(node, "min_objects", context, p.min_objects);
  p.max_objects = ReadFieldOr(node, "max_objects", context, p.max_objects);
  for (const auto& [key, field] : std::initializer_list<std::pair<const char*, double*>>{
           {"min_side", &p.min_side}, {"max_side", &p.max_side}, {"min_height", &p.min_height},
           {"max_height", &p.max_height}, {"target_max_height", &p.target_max_height}, {"min_gap", &p.min_gap},
           {"min_standoff", &p.min_standoff}, {"max_standoff", &p.max_standoff}, {"max_goal_yaw", &p.max_goal_yaw},
           {"min_goal_clearance", &p.min_goal_clearance}, {"target_x_min", &p.target_x_min},
           {"target_x_max", &p.target_x_max}, {"target_y_min", &p.target_y_min}, {"target_y_max", &p.target_y_max}}) {
    *field = ReadFieldOr(node, key, context, *field);
    if (!std::isfinite(*field)) Throw("{}: field '{}' is not finite", context, key);
  }
  const auto check = [&](bool ok, const std::string& what) {
    if (!ok) Throw("{}: {}", context, what);
  };
  check(p.min_objects >= 1 && p.min_objects <= p.max_objects && p.max_objects <= 50, "need 1 <= min_objects <= max_objects <= 50");
  check(p.min_side > 0 && p.min_side <= p.max_side, "need 0 < min_side <= max_side");
  check(p.min_height > 0 && p.min_height <= p.max_height && p.target_max_height >= p.min_height,
        "need 0 < min_height <= max_height and target_max_height >= min_height");
  check(p.min_standoff > 0 && p.min_standoff <= p.max_standoff, "need 0 < min_standoff <= max_standoff");
  check(p.min_gap >= 0 && p.max_goal_yaw >= 0 && p.min_goal_clearance >= 0, "gaps, yaw and clearance must be >= 0");
  check(p.target_x_min < p.target_x_max && p.target_y_min < p.target_y_max, "need target_x_min < target_x_max and target_y_min < target_y_max");
  return p;
}

Scene GenerateScene(std::uint64_t seed, const Scene& base, const SceneGeneratorParams& params) {
  Draw draw(seed);
  Scene scene = base;
  scene.name = fmt::format("seed_{}", seed);
  scene.source = fmt::format("seed {} (on {})", seed, base.source.empty() ? "defaults" : base.source);
  scene.seed = seed;
  scene.objects.clear();
  scene.robot.kinematic_error.seed = seed;
  scene.table.texture_seed = draw.Seed();

  const RobotModel model = LoadRobotModel(base.robot.Source());
  const KinematicChain chain(model, base.robot.arm_chain_base, base.robot.arm_chain_tip);
  const Pose X_WT = scene.table.X_WT;
  const double half_x = scene.table.size.x() / 2, half_y = scene.table.size.y() / 2;
  const double top = scene.table.top_z();
  auto world = [&](double tx, double ty) { return Vector3(X_WT * Vector3(tx, ty, 0)); };

  // The target first, in the arm's comfortable region, with a reachable top-down view.
  for (int attempt = 0; attempt < 200; ++attempt) {
    SceneObject target = DrawObject(draw, params, params.target_max_height, "target");
    const double tx = draw.Uniform(std::max(-half_x + 0.15, params.target_x_min), std::min(half_x - 0.15, params.target_x_max));
    const double ty = draw.Uniform(std::max(-half_y + 0.12, params.target_y_min), std::min(half_y - 0.12, params.target_y_max));
    Vector3 p = world(tx, ty);
    p.z() = top + target.size.z() / 2;
    target.X_WO = MakePose(p, {0, 0, draw.Uniform(-M_PI, M_PI)});
    const double standoff = draw.Uniform(params.min_standoff, params.max_standoff);
    const double yaw = draw.Uniform(-params.max_goal_yaw, params.max_goal_yaw);
    const Pose goal = TopDownView(target, standoff, yaw);
    IkOptions ik;
    ik.seed = seed;
    if (!SolveIkMany(chain, goal, 1, ik).solutions.size()) continue;
    scene.objects.push_back(target);
    scene.target = target.name;
    scene.goal_X_WC = goal;
    break;
  }
  if (scene.objects.empty()) Throw("seed {}: no reachable goal above a target after 200 draws", seed);

  // Clutter around it: no overlaps, and nothing tall right under the goal camera.
  std::vector<Footprint> placed{{scene.objects[0].X_WO.translation().x(), scene.objects[0].X_WO.translation().y(),
                                 FootprintRadius(scene.objects[0])}};
  const int count = draw.Int(params.min_objects, params.max_objects);
  for (int i = 1, tries = 0; i < count && tries < 500; ++tries) {
    SceneObject o = DrawObject(draw, params, params.max_height, fmt::format("object_{}", i));
    const double r = FootprintRadius(o);
    const double tx = draw.Uniform(-half_x + r + 0.02, half_x - r - 0.02);
    const double ty = draw.Uniform(-half_y + r + 0.02, half_y - r - 0.02);
    Vector3 p = world(tx, ty);
    p.z() = top + o.size.z() / 2;
    const Footprint f{p.x(), p.y(), r};
    if (Overlaps(placed, f, params.min_gap)) continue;
    const Vector3 g = scene.goal_X_WC.translation();
    const bool near_goal = std::hypot(p.x() - g.x(), p.y() - g.y()) < r + 0.2;
    if (near_goal && top + o.size.z() > g.z() - params.min_goal_clearance) continue;
    o.X_WO = MakePose(p, {0, 0, draw.Uniform(-M_PI, M_PI)});
    placed.push_back(f);
    scene.objects.push_back(o);
    ++i;
  }
  return scene;
}

}  // namespace vsrrt
