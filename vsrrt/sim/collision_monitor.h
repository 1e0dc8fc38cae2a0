#pragma once
// Contacts between the robot and anything else (table, objects, floor), accumulated over physics
// steps, so that later stages can prove that nothing was hit. Robot self-contacts are not counted.

#include <string>
#include <vector>

#include "vsrrt/common/geometry.h"

namespace vsrrt {

/// One contact between a robot geometry and a geometry of the environment at one instant.
struct RobotContact {
  double time = 0;          ///< Simulation time [s].
  std::string robot_link;   ///< Robot link (MuJoCo body) touching.
  std::string robot_geom;   ///< Its geometry, "robot:<link>:<index of the collision shape>".
  std::string other;        ///< What it touches: an object name, "table", "table_leg" or "floor".
  std::string other_geom;   ///< The MuJoCo geometry name of `other`.
  double penetration = 0;   ///< Depth of interpenetration [m] (>= 0; 0 = touching).
  Vector3 p_W = Vector3::Zero();  ///< Contact point in world [m].
};

/// Per (robot link, other) pair: when it first touched, how often and how deep.
struct ContactPairSummary {
  std::string robot_link;
  std::string other;
  double first_time = 0;       ///< [s]
  double last_time = 0;        ///< [s]
  int count = 0;               ///< Number of (step, contact point) records.
  double max_penetration = 0;  ///< [m]
};

/// Accumulates robot-environment contacts over steps.
class CollisionMonitor {
 public:
  /// Adds the robot contacts found at one step (may be empty; counts the step either way).
  void RecordStep(double time, const std::vector<RobotContact>& contacts);
  /// Forgets everything recorded.
  void Reset();

  /// True when no contact was recorded.
  bool clean() const { return num_contacts_ == 0; }
  /// Total contact records (contact points summed over steps).
  int num_contacts() const { return num_contacts_; }
  /// Steps with at least one contact.
  int num_steps_in_contact() const { return num_steps_in_contact_; }
  /// Steps recorded.
  int num_steps() const { return num_steps_; }
  /// Time of the first contact [s]; NaN when clean.
  double first_contact_time() const;
  /// Deepest penetration seen [m] (0 when clean).
  double max_penetration() const { return max_penetration_; }
  /// The first contact recorded (meaningful only when !clean()).
  const RobotContact& first_contact() const { return first_contact_; }
  /// One summary per (robot link, other) pair, in order of first contact.
  const std::vector<ContactPairSummary>& pairs() const { return pairs_; }
  /// One line for people, e.g. "2 contacts in 1 step, first at 0.124 s: left_hand - table (0.8 mm)".
  std::string Summary() const;

 private:
  int num_contacts_ = 0;
  int num_steps_in_contact_ = 0;
  int num_steps_ = 0;
  double max_penetration_ = 0;
  RobotContact first_contact_;
  std::vector<ContactPairSummary> pairs_;
};

}  // namespace vsrrt
