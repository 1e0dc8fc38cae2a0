// vsrrt.Robot: a robot description (URDF + SRDF) with FK, the Jacobian and IK (vsrrt/robot).
#include "python/src/conversions.h"
#include "vsrrt/planning/planning_group.h"
#include "vsrrt/robot/inverse_kinematics.h"
#include "vsrrt/robot/kinematic_chain.h"

namespace vsrrt::python {
namespace {

using RobotPtr = std::shared_ptr<RobotHandle>;

RobotPtr FromConfig(const std::string& path, const std::vector<std::string>& package_paths) {
  auto robot = std::make_shared<RobotHandle>();
  py::gil_scoped_release release;
  robot->config = LoadRobotConfig(path, package_paths);
  robot->description = LoadRobotConfigDescription(*robot->config);
  return robot;
}

// The chain from `base` (empty: the root link) to `link`.
KinematicChain Chain(const RobotHandle& r, const std::string& link, const std::string& base) {
  return KinematicChain(r.model(), base.empty() ? r.model().links().front().name : base, link);
}

// One bound (Joint::lower or Joint::upper) of every movable joint, in q order [rad].
py::array_t<double> Limits(const RobotHandle& r, double Joint::*bound) {
  VectorX v(r.model().num_movable());
  for (int k = 0; k < v.size(); ++k) v[k] = r.model().joints()[r.model().movable_joints()[k]].*bound;
  return VectorArray(v);
}

}  // namespace

void BindRobot(py::module_& m) {
  BindEnum<IkStatus>(m, "IkStatus", {IkStatus::kSuccess, IkStatus::kNoSolution, IkStatus::kOutOfReach, IkStatus::kInvalidInput},
                     "Outcome of Robot.ik.");
  py::class_<IkResult>(m, "IkResult", "What Robot.ik found: .q is the full configuration (the chain's joints solved).")
      .def_readonly("status", &IkResult::status, "IkStatus.")
      .def_property_readonly("ok", &IkResult::ok, "True when status is SUCCESS.")
      .def_property_readonly("q", [](const IkResult& r) { return VectorArray(r.q); }, "Full q [rad].")
      .def_readonly("position_error", &IkResult::position_error, "[m]")
      .def_readonly("orientation_error", &IkResult::orientation_error, "[rad]")
      .def_readonly("iterations", &IkResult::iterations, "Solver iterations over all attempts.")
      .def_readonly("attempts", &IkResult::attempts, "Seeds tried (1 + the restarts used).");

  py::class_<RobotHandle, RobotPtr>(m, "Robot",
                                    "A robot as MoveIt knows it: URDF (kinematics, collision shapes) and SRDF (groups, "
                                    "disabled collision pairs). q is always the full configuration: every movable "
                                    "joint in joint_names order [rad].")
      .def(py::init([](const std::string& urdf, const std::optional<std::string>& srdf,
                       const std::vector<std::string>& package_paths) {
             RobotDescriptionSource source;
             source.urdf = urdf;
             source.srdf = srdf.value_or("");
             source.package_path.paths = package_paths;
             auto robot = std::make_shared<RobotHandle>();
             py::gil_scoped_release release;
             robot->description = LoadRobotDescription(source);
             return robot;
           }),
           py::arg("urdf"), py::arg("srdf") = py::none(), py::arg("package_paths") = std::vector<std::string>{},
           "Loads a URDF (meshes through package:// in package_paths, then $ROS_PACKAGE_PATH) and its SRDF.")
      .def_static("from_config", &FromConfig, py::arg("path"), py::arg("package_paths") = std::vector<std::string>{},
                  "A robot config (configs/robots/*.yaml): its URDF, SRDF, planning group and wrist camera.")
      .def_static(
          "baxter", [] { return FromConfig(DefaultRobotConfigPath(), {}); },
          "The default robot (configs/robots/baxter.yaml), as the command-line tool uses it.")
      .def_property_readonly("name", [](const RobotHandle& r) { return r.model().name(); }, "The URDF's robot name.")
      .def_property_readonly("joint_names", [](const RobotHandle& r) { return r.model().movable_joint_names(); },
                             "Movable joints in q order.")
      .def_property_readonly("num_joints", [](const RobotHandle& r) { return r.model().num_movable(); }, "Movable joints (the length of q).")
      .def_property_readonly("lower", [](const RobotHandle& r) { return Limits(r, &Joint::lower); },
                             "Lower joint limits [rad].")
      .def_property_readonly("upper", [](const RobotHandle& r) { return Limits(r, &Joint::upper); },
                             "Upper joint limits [rad].")
      .def_property_readonly(
          "link_names", [](const RobotHandle& r) {
            std::vector<std::string> names;
            for (const Link& l : r.model().links()) names.push_back(l.name);
            return names;
          },
          "Every link, the root first.")
      .def_property_readonly("groups", [](const RobotHandle& r) { return PlanningGroupNames(r.description.srdf, r.model()); },
                             "The SRDF's planning groups.")
      .def_property_readonly(
          "planning_group", [](const RobotHandle& r) { return r.config ? r.config->planning_group : std::string(); },
          "The robot config's planning group ('' without a config).")
      .def_property_readonly(
          "camera_link", [](const RobotHandle& r) { return r.config ? r.config->wrist_camera.link : std::string(); },
          "The robot config's wrist camera link ('' without a config).")
      .def_property_readonly("urdf_path", [](const RobotHandle& r) { return r.description.urdf_path; }, "The URDF file read.")
      .def_property_readonly("srdf_path", [](const RobotHandle& r) { return r.description.srdf_path; }, "The SRDF file read ('' when none).")
      .def(
          "positions",
          [](const RobotHandle& r, py::handle values, double fill) {
            return VectorArray(r.model().PositionsFromMap(ToJointMap(values, "values"), fill));
          },
          py::arg("values"), py::arg("fill") = 0.0, "Full q from {joint name: value} [rad]; others get `fill`.")
      .def(
          "fk",
          [](const RobotHandle& r, const std::string& link, py::handle q, const std::string& base) {
            const VectorX q_full = ToVector(q, "q", r.model().num_movable());
            if (base.empty()) return PoseArray(r.model().LinkPose(q_full, link));
            return PoseArray(r.model().LinkPose(q_full, base).inverse() * r.model().LinkPose(q_full, link));
          },
          py::arg("link"), py::arg("q"), py::arg("base") = "",
          "4x4 pose X_BL of `link` in `base` (default: the root link) at full q.")
      .def(
          "jacobian",
          [](const RobotHandle& r, const std::string& link, py::handle q, const std::string& base) {
            const VectorX q_full = ToVector(q, "q", r.model().num_movable());
            const KinematicChain chain = Chain(r, link, base);
            const Matrix6X J = chain.Jacobian(chain.FromModelPositions(q_full));
            Eigen::MatrixXd J_full = Eigen::MatrixXd::Zero(6, r.model().num_movable());
            for (int i = 0; i < chain.num_joints(); ++i) J_full.col(chain.movable_indices()[i]) = J.col(i);
            return MatrixArray(J_full);
          },
          py::arg("link"), py::arg("q"), py::arg("base") = "",
          "6 x num_joints geometric Jacobian of `link`'s origin, rows [v; w] in `base` (default: the root), "
          "columns in q order (zero for joints off the chain).")
      .def(
          "ik",
          [](const RobotHandle& r, const std::string& link, py::handle pose, py::handle seed, const std::string& base,
             std::uint64_t rng_seed) {
            const Pose X = ToPose(pose, "pose");
            const KinematicChain chain = Chain(r, link, base);
            VectorX q_full = seed.is_none() ? VectorX::Zero(r.model().num_movable())
                                            : ToVector(seed, "seed", r.model().num_movable());
            const VectorX chain_seed = seed.is_none() ? chain.MidPosition() : chain.FromModelPositions(q_full);
            IkOptions options;
            options.seed = rng_seed;
            IkResult result;
            {
              py::gil_scoped_release release;
              result = SolveIk(chain, X, chain_seed, options);
            }
            for (int i = 0; i < chain.num_joints(); ++i) q_full[chain.movable_indices()[i]] = result.q[i];
            result.q = q_full;
            return result;
          },
          py::arg("link"), py::arg("pose"), py::arg("seed") = py::none(), py::arg("base") = "", py::arg("rng_seed") = 0,
          "q with `link` at the 4x4 pose (in `base`, default the root) from the full q `seed` (default: zeros, "
          "the chain at mid-range), then random restarts (seeded by rng_seed). Check .ok.")
      .def("__repr__", [](const RobotHandle& r) {
        return fmt::format("<vsrrt.Robot '{}': {} joints, {} links{}>", r.model().name(), r.model().num_movable(),
                           r.model().links().size(), r.config ? ", config " + r.config->file : "");
      });
}

}  // namespace vsrrt::python
