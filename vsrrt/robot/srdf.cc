#include "vsrrt/robot/srdf.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <set>

#include <tinyxml2.h>

#include "vsrrt/common/error.h"
#include "vsrrt/common/file_io.h"

namespace vsrrt {
namespace {

using tinyxml2::XMLElement;

// Reads SRDF elements with messages that name the file, the line and the element.
class SrdfReader {
 public:
  SrdfReader(const std::string& source, const RobotModel& model) : source_(source), model_(model) {}

  [[noreturn]] void Fail(const XMLElement* e, const std::string& what) const {
    Throw("{}: line {}: <{}>: {}", source_, e->GetLineNum(), e->Name(), what);
  }

  std::string Attribute(const XMLElement* e, const char* name, const std::string& owner = "") const {
    const char* value = e->Attribute(name);
    if (!value || !*value) Fail(e, fmt::format("{}missing attribute '{}'", owner, name));
    return value;
  }

  std::string Link(const XMLElement* e, const char* attribute, const std::string& owner = "") const {
    const std::string name = Attribute(e, attribute, owner);
    if (!model_.FindLink(name)) Fail(e, fmt::format("{}link '{}' is not in the URDF '{}'", owner, name, model_.name()));
    return name;
  }

  std::string Joint(const XMLElement* e, const char* attribute, const std::string& owner = "") const {
    const std::string name = Attribute(e, attribute, owner);
    if (!model_.FindJoint(name)) Fail(e, fmt::format("{}joint '{}' is not in the URDF '{}'", owner, name, model_.name()));
    return name;
  }

  // A <group>; a <passive_joint> inside it (as some MoveIt configs write one) joins `passive`.
  SrdfGroup Group(const XMLElement* g, std::vector<std::string>* passive) const {
    SrdfGroup group;
    group.name = Attribute(g, "name");
    const std::string owner = fmt::format("of group '{}': ", group.name);
    for (const XMLElement* e = g->FirstChildElement(); e; e = e->NextSiblingElement()) {
      const std::string tag = e->Name();
      if (tag == "chain") group.chains.emplace_back(Link(e, "base_link", owner), Link(e, "tip_link", owner));
      else if (tag == "joint") group.joints.push_back(Joint(e, "name", owner));
      else if (tag == "link") group.links.push_back(Link(e, "name", owner));
      else if (tag == "group") group.subgroups.push_back(Attribute(e, "name", owner));
      else if (tag == "passive_joint") passive->push_back(Joint(e, "name", owner));
      else Fail(e, fmt::format("{}unknown element (expected chain, joint, link, group or passive_joint)", owner));
    }
    return group;
  }

  SrdfGroupState GroupState(const XMLElement* g) const {
    SrdfGroupState state;
    state.group = Attribute(g, "group");
    state.name = Attribute(g, "name");
    const std::string owner = fmt::format("of state '{}' of group '{}': ", state.name, state.group);
    for (const XMLElement* e = g->FirstChildElement("joint"); e; e = e->NextSiblingElement("joint")) {
      const std::string joint = Joint(e, "name", owner);
      const std::string text = Attribute(e, "value", owner);
      // A multi-DOF joint's value is a list; a revolute or prismatic one takes a single number.
      char* end = nullptr;
      const double v = std::strtod(text.c_str(), &end);
      if (end == text.c_str() || *end != '\0' || !std::isfinite(v))
        Fail(e, fmt::format("{}joint '{}' value '{}' is not a finite number", owner, joint, text));
      state.values[joint] = v;
    }
    return state;
  }

 private:
  std::string source_;
  const RobotModel& model_;
};

// Depth-first over a group and its subgroups (each visited once); throws on an unknown or cyclic group.
void VisitGroup(const Srdf& srdf, const std::string& name, std::vector<std::string>* stack,
                const std::function<void(const SrdfGroup&)>& visit) {
  const SrdfGroup* group = srdf.FindGroup(name);
  if (!group) {
    std::string known;
    for (const std::string& g : srdf.GroupNames()) known += (known.empty() ? "" : ", ") + g;
    Throw("{}: no group '{}'{}", srdf.source.empty() ? "robot description" : srdf.source, name,
          stack->empty() ? fmt::format(" (groups: {})", known.empty() ? "none" : known)
                         : fmt::format(" (a subgroup of '{}')", stack->back()));
  }
  if (std::find(stack->begin(), stack->end(), name) != stack->end())
    Throw("{}: group '{}' includes itself", srdf.source, name);
  stack->push_back(name);
  visit(*group);
  for (const std::string& sub : group->subgroups) VisitGroup(srdf, sub, stack, visit);
  stack->pop_back();
}

// All joints (fixed ones included) of a group, as MoveIt's RobotModel collects them.
std::set<int> GroupJointSet(const Srdf& srdf, const RobotModel& model, const std::string& group) {
  std::set<int> joints;
  std::vector<std::string> stack;
  VisitGroup(srdf, group, &stack, [&](const SrdfGroup& g) {
    for (const auto& [base, tip] : g.chains) {
      const int base_link = model.LinkIndex(base);
      for (int link = model.LinkIndex(tip); link != base_link;) {
        const int j = model.links()[link].parent_joint;
        if (j < 0) Throw("{}: group '{}': chain tip '{}' is not below its base '{}'", srdf.source, g.name, tip, base);
        joints.insert(j);
        link = model.joints()[j].parent_link;
      }
    }
    for (const std::string& link : g.links) {
      const int j = model.links()[model.LinkIndex(link)].parent_joint;
      if (j >= 0) joints.insert(j);
    }
    for (const std::string& joint : g.joints) joints.insert(model.JointIndex(joint));
  });
  return joints;
}

}  // namespace

const SrdfGroup* Srdf::FindGroup(const std::string& name) const {
  for (const SrdfGroup& g : groups)
    if (g.name == name) return &g;
  return nullptr;
}

std::vector<std::string> Srdf::GroupNames() const {
  std::vector<std::string> names;
  for (const SrdfGroup& g : groups) names.push_back(g.name);
  return names;
}

const SrdfGroupState* Srdf::FindGroupState(const std::string& group, const std::string& name) const {
  for (const SrdfGroupState& s : group_states)
    if (s.group == group && s.name == name) return &s;
  return nullptr;
}

Srdf ParseSrdf(const std::string& xml, const std::string& source_name, const RobotModel& model) {
  CheckUtf8Text(xml, source_name);  // as the URDF's
  tinyxml2::XMLDocument document;
  if (document.Parse(xml.c_str(), xml.size()) != tinyxml2::XML_SUCCESS)
    Throw("'{}' is not valid XML (line {}): {}", source_name, document.ErrorLineNum(), document.ErrorStr());
  const XMLElement* robot = document.RootElement();
  if (!robot || std::string(robot->Name()) != "robot")
    Throw("'{}' is not an SRDF: its root element is not <robot>", source_name);
  const SrdfReader read(source_name, model);
  Srdf srdf;
  srdf.source = source_name;
  srdf.name = robot->Attribute("name") ? robot->Attribute("name") : "";
  for (const XMLElement* e = robot->FirstChildElement(); e; e = e->NextSiblingElement()) {
    const std::string tag = e->Name();
    if (tag == "group") {
      SrdfGroup group = read.Group(e, &srdf.passive_joints);
      if (srdf.FindGroup(group.name)) read.Fail(e, fmt::format("group '{}' is defined twice", group.name));
      srdf.groups.push_back(std::move(group));
    } else if (tag == "group_state") {
      srdf.group_states.push_back(read.GroupState(e));
    } else if (tag == "end_effector") {
      SrdfEndEffector ee;
      ee.name = read.Attribute(e, "name");
      ee.group = read.Attribute(e, "group");
      ee.parent_link = read.Link(e, "parent_link", fmt::format("of end effector '{}': ", ee.name));
      if (const char* pg = e->Attribute("parent_group")) ee.parent_group = pg;
      srdf.end_effectors.push_back(ee);
    } else if (tag == "virtual_joint") {
      SrdfVirtualJoint vj;
      vj.name = read.Attribute(e, "name");
      vj.type = read.Attribute(e, "type");
      vj.parent_frame = read.Attribute(e, "parent_frame");
      vj.child_link = read.Link(e, "child_link", fmt::format("of virtual joint '{}': ", vj.name));
      if (vj.type != "fixed" && vj.type != "floating" && vj.type != "planar")
        read.Fail(e, fmt::format("virtual joint '{}' has type '{}' (expected fixed, floating or planar)", vj.name, vj.type));
      srdf.virtual_joints.push_back(vj);
    } else if (tag == "passive_joint") {
      // A virtual joint may be passive too: only names the URDF lacks and no virtual joint has are errors.
      const std::string name = read.Attribute(e, "name");
      const bool is_virtual = std::any_of(srdf.virtual_joints.begin(), srdf.virtual_joints.end(),
                                          [&](const SrdfVirtualJoint& v) { return v.name == name; });
      if (!is_virtual) read.Joint(e, "name");
      srdf.passive_joints.push_back(name);
    } else if (tag == "disable_collisions" || tag == "enable_collisions") {
      SrdfDisabledCollision pair;
      pair.link1 = read.Attribute(e, "link1");
      pair.link2 = read.Attribute(e, "link2");
      // As srdfdom: a pair naming a link the URDF lacks is skipped with a warning (MoveIt's own SRDFs
      // name links of other versions of their URDF); everything that shapes a group is checked strictly.
      const std::string missing = !model.FindLink(pair.link1) ? pair.link1 : !model.FindLink(pair.link2) ? pair.link2 : "";
      if (!missing.empty()) {
        srdf.warnings.push_back(fmt::format("line {}: <{}> names link '{}', which is not in the URDF '{}': skipped",
                                            e->GetLineNum(), tag, missing, model.name()));
        continue;
      }
      if (const char* reason = e->Attribute("reason")) pair.reason = reason;
      // MoveIt's later <enable_collisions> re-enables a pair: drop it from the disabled ones.
      auto same = [&](const SrdfDisabledCollision& d) {
        return (d.link1 == pair.link1 && d.link2 == pair.link2) || (d.link1 == pair.link2 && d.link2 == pair.link1);
      };
      auto& list = srdf.disabled_collisions;
      list.erase(std::remove_if(list.begin(), list.end(), same), list.end());
      if (tag == "disable_collisions") list.push_back(pair);
    }
    // Other elements (link_sphere_approximation, ...) carry nothing vsrrt uses.
  }
  // Group references resolve, no group includes itself, and no group is empty (an end effector's group
  // may hold fixed links only: it has joints, none movable).
  for (const SrdfGroup& g : srdf.groups)
    if (GroupJointSet(srdf, model, g.name).empty())
      Throw("{}: group '{}' has no joints (it lists no chain, joint, link or non-empty subgroup)", source_name, g.name);
  for (const SrdfGroupState& s : srdf.group_states)
    if (!srdf.FindGroup(s.group)) Throw("{}: group state '{}' names group '{}', which is not defined", source_name, s.name, s.group);
  for (const SrdfEndEffector& ee : srdf.end_effectors) {
    if (!srdf.FindGroup(ee.group)) Throw("{}: end effector '{}' names group '{}', which is not defined", source_name, ee.name, ee.group);
    if (!ee.parent_group.empty() && !srdf.FindGroup(ee.parent_group))
      Throw("{}: end effector '{}' names parent group '{}', which is not defined", source_name, ee.name, ee.parent_group);
  }
  return srdf;
}

Srdf LoadSrdf(const std::string& path, const RobotModel& model) { return ParseSrdf(ReadTextFile(path), path, model); }

std::vector<int> ResolveGroupJoints(const Srdf& srdf, const RobotModel& model, const std::string& group) {
  std::vector<int> q_indices;
  for (int j : GroupJointSet(srdf, model, group)) {
    const Joint& joint = model.joints()[j];
    if (!joint.movable() || !joint.mimic_joint.empty()) continue;
    if (std::find(srdf.passive_joints.begin(), srdf.passive_joints.end(), joint.name) != srdf.passive_joints.end()) continue;
    q_indices.push_back(model.movable_index(j));
  }
  std::sort(q_indices.begin(), q_indices.end());
  if (q_indices.empty()) Throw("{}: group '{}' has no joint to move (no movable, non-passive joint)", srdf.source, group);
  return q_indices;
}

std::vector<int> ResolveGroupLinks(const Srdf& srdf, const RobotModel& model, const std::string& group) {
  std::set<int> links;
  for (int j : GroupJointSet(srdf, model, group)) links.insert(model.joints()[j].child_link);
  std::vector<std::string> stack;
  VisitGroup(srdf, group, &stack, [&](const SrdfGroup& g) {
    for (const std::string& link : g.links) links.insert(model.LinkIndex(link));
    for (const auto& chain : g.chains) links.insert(model.LinkIndex(chain.first));
  });
  return {links.begin(), links.end()};
}

}  // namespace vsrrt
