#pragma once
// A robot as MoveIt knows it: the URDF (kinematic tree, collision meshes through package:// paths) plus
// the SRDF (groups, end effectors, disabled collision pairs), and where they came from.

#include <memory>
#include <string>
#include <vector>

#include "vsrrt/robot/robot_model.h"
#include "vsrrt/robot/srdf.h"

namespace vsrrt {

/// A link added to a loaded URDF, fixed to `parent` at X_PL (e.g. a wrist camera's optical frame).
struct AddedLink {
  std::string name;
  std::string parent;
  Pose X_PL = Pose::Identity();
};

/// Where a robot description comes from. Paths may be package:// URIs (looked up in `package_path`);
/// relative paths are taken as they are, then under DataDir() (ResolveDataPath).
struct RobotDescriptionSource {
  std::string urdf;                   ///< The URDF file.
  std::string srdf;                   ///< The SRDF file; empty: none (no groups, no disabled pairs).
  PackageSearchPath package_path;     ///< For package:// URIs of the files and of their meshes.
  std::vector<AddedLink> added_links; ///< Links added after loading, in order.
};

/// The loaded description. The model is shared (immutable); srdf.source is empty when there is none.
struct RobotDescription {
  std::shared_ptr<const RobotModel> model;
  Srdf srdf;
  std::string urdf_path;  ///< The URDF file it was read from (resolved).
  std::string srdf_path;  ///< The SRDF file (resolved), empty when none.
  bool has_srdf() const { return !srdf_path.empty(); }
};

/// The path a description file resolves to (package:// looked up, else ResolveDataPath).
/// @throws vsrrt::Error naming `what` when a package:// URI resolves to no file.
std::string ResolveDescriptionFile(const std::string& file, const PackageSearchPath& search, const std::string& what);

/// Loads the URDF (meshes resolved through source.package_path and the URDF's folder) and adds the links.
/// @throws vsrrt::Error as RobotModel::FromUrdfFile, or naming an added link that cannot be added.
RobotModel LoadRobotModel(const RobotDescriptionSource& source);

/// Loads the URDF, adds the links, then reads the SRDF (when given) against the result.
/// @throws vsrrt::Error naming the file and element, as LoadRobotModel and LoadSrdf.
RobotDescription LoadRobotDescription(const RobotDescriptionSource& source);

/// A description around an already loaded model, without SRDF.
RobotDescription DescriptionOf(std::shared_ptr<const RobotModel> model);

}  // namespace vsrrt
