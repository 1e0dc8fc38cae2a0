#include "vsrrt/robot/robot_description.h"

#include "vsrrt/common/error.h"
#include "vsrrt/common/file_io.h"

namespace vsrrt {

std::string ResolveDescriptionFile(const std::string& file, const PackageSearchPath& search, const std::string& what) {
  if (file.rfind("package://", 0) == 0) return ResolveResourceUriOrThrow(file, "", search, what);
  return ResolveDataPath(file);
}

RobotModel LoadRobotModel(const RobotDescriptionSource& source) {
  if (source.urdf.empty()) Throw("robot description: no URDF file given");
  const std::string urdf = ResolveDescriptionFile(source.urdf, source.package_path, "URDF");
  UrdfOptions options;
  options.package_path = source.package_path;
  RobotModel model = RobotModel::FromUrdfFile(urdf, options);
  for (const AddedLink& link : source.added_links)
    WithErrorContext(fmt::format("{}: added link '{}'", urdf, link.name),
                     [&] { model.AddFixedLink(link.name, link.parent, link.X_PL); });
  return model;
}

RobotDescription LoadRobotDescription(const RobotDescriptionSource& source) {
  RobotDescription d;
  d.urdf_path = ResolveDescriptionFile(source.urdf, source.package_path, "URDF");
  d.model = std::make_shared<const RobotModel>(LoadRobotModel(source));
  if (!source.srdf.empty()) {
    d.srdf_path = ResolveDescriptionFile(source.srdf, source.package_path, "SRDF");
    d.srdf = LoadSrdf(d.srdf_path, *d.model);
  }
  return d;
}

RobotDescription DescriptionOf(std::shared_ptr<const RobotModel> model) {
  RobotDescription d;
  d.model = std::move(model);
  return d;
}

}  // namespace vsrrt
