#pragma once
// MoveIt's semantic robot description (SRDF) read the way MoveIt's srdfdom reads it: planning groups
// (chains, joints, links, subgroups), group states, end effectors, virtual and passive joints, and the
// disabled collision pairs (the allowed-collision matrix). Parsed with tinyxml2; every name is checked
// against the URDF's model.

#include <map>
#include <string>
#include <vector>

#include "vsrrt/robot/robot_model.h"

namespace vsrrt {

/// A <group>: what it lists, as written (ResolveGroupJoints gives its joints).
struct SrdfGroup {
  std::string name;
  std::vector<std::pair<std::string, std::string>> chains;  ///< (base_link, tip_link) of each <chain>.
  std::vector<std::string> joints;     ///< <joint name=...> (a passive joint among them is not planned).
  std::vector<std::string> links;      ///< <link name=...>: the link and its parent joint.
  std::vector<std::string> subgroups;  ///< <group name=...>: another group's contents.
};

/// A <group_state>: named joint values [rad or m] of a group.
struct SrdfGroupState {
  std::string group;
  std::string name;
  std::map<std::string, double> values;
};

/// An <end_effector>: the group `group` attached at `parent_link` (of `parent_group` when given).
struct SrdfEndEffector {
  std::string name;
  std::string group;
  std::string parent_link;
  std::string parent_group;
};

/// A <virtual_joint> between an outside frame and a robot link (fixed, floating or planar).
struct SrdfVirtualJoint {
  std::string name;
  std::string type;
  std::string parent_frame;
  std::string child_link;
};

/// A <disable_collisions> pair; `reason` as written (Adjacent, Never, Default, Always, User, ...).
struct SrdfDisabledCollision {
  std::string link1, link2, reason;
};

/// The whole semantic description.
struct Srdf {
  std::string name;    ///< <robot name=...>.
  std::string source;  ///< The file it came from (for messages); empty when there is no SRDF.
  std::vector<SrdfGroup> groups;
  std::vector<SrdfGroupState> group_states;
  std::vector<SrdfEndEffector> end_effectors;
  std::vector<SrdfVirtualJoint> virtual_joints;
  std::vector<std::string> passive_joints;
  std::vector<SrdfDisabledCollision> disabled_collisions;
  /// What was skipped, as srdfdom skips it (a collision pair naming a link the URDF lacks), one line each.
  std::vector<std::string> warnings;

  /// The group named `name`, or null.
  const SrdfGroup* FindGroup(const std::string& name) const;
  /// Names of the groups in document order.
  std::vector<std::string> GroupNames() const;
  /// The group state `name` of `group`, or null.
  const SrdfGroupState* FindGroupState(const std::string& group, const std::string& name) const;
};

/// Parses SRDF text and checks it against `model`: every link, joint and group that groups, group
/// states, end effectors and passive joints name must exist (virtual joints' names and parent frames
/// are outside the URDF), a group state's values must be finite, groups must not include themselves and
/// must have joints (fixed ones count: an end effector's group of fixed links is a group). A <disable_collisions> naming a link the URDF lacks is skipped into `warnings`, as
/// MoveIt's srdfdom skips it.
/// @throws vsrrt::Error naming `source_name`, the XML line and the element (e.g. "robot.srdf: line 12:
/// <chain> of group 'arm': link 'tool0' is not in the URDF 'ur5'").
Srdf ParseSrdf(const std::string& xml, const std::string& source_name, const RobotModel& model);

/// Reads ParseSrdf from a file. @throws vsrrt::Error naming the file.
Srdf LoadSrdf(const std::string& path, const RobotModel& model);

/// The movable joints of group `group` as MoveIt collects them, as indices into the model's q, in q
/// order: a chain's joints from base to tip (and the base link's parent joint), a listed link's parent
/// joint, listed joints, the subgroups' joints; passive joints and mimic joints are left out (they are
/// not planned); fixed joints carry no variable.
/// @throws vsrrt::Error naming the SRDF and the group when it is unknown or has no movable joint, or a
/// chain whose tip is not below its base.
std::vector<int> ResolveGroupJoints(const Srdf& srdf, const RobotModel& model, const std::string& group);

/// The links of group `group` (chains' links, listed links, the child links of listed joints, the
/// subgroups' links), as indices into the model's links, in model order.
/// @throws vsrrt::Error as ResolveGroupJoints.
std::vector<int> ResolveGroupLinks(const Srdf& srdf, const RobotModel& model, const std::string& group);

}  // namespace vsrrt
