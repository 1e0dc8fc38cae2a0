#include "vsrrt/sim/collision_monitor.h"

#include <algorithm>
#include <limits>

#include <fmt/format.h>

namespace vsrrt {

void CollisionMonitor::RecordStep(double time, const std::vector<RobotContact>& contacts) {
  ++num_steps_;
  if (contacts.empty()) return;
  ++num_steps_in_contact_;
  if (num_contacts_ == 0) first_contact_ = contacts.front();
  for (const RobotContact& c : contacts) {
    ++num_contacts_;
    max_penetration_ = std::max(max_penetration_, c.penetration);
    auto it = std::find_if(pairs_.begin(), pairs_.end(), [&](const ContactPairSummary& p) {
      return p.robot_link == c.robot_link && p.other == c.other;
    });
    if (it == pairs_.end()) {
      pairs_.push_back({c.robot_link, c.other, time, time, 0, 0});
      it = pairs_.end() - 1;
    }
    it->last_time = time;
    ++it->count;
    it->max_penetration = std::max(it->max_penetration, c.penetration);
  }
}

void CollisionMonitor::Reset() { *this = CollisionMonitor(); }

double CollisionMonitor::first_contact_time() const {
  return clean() ? std::numeric_limits<double>::quiet_NaN() : first_contact_.time;
}

std::string CollisionMonitor::Summary() const {
  if (clean()) return fmt::format("no robot contacts in {} steps", num_steps_);
  std::string pairs;
  for (const ContactPairSummary& p : pairs_) {
    if (!pairs.empty()) pairs += ", ";
    pairs += fmt::format("{} - {} ({:.1f} mm)", p.robot_link, p.other, p.max_penetration * 1e3);
  }
  return fmt::format("{} contacts in {} of {} steps, first at {:.3f} s: {}", num_contacts_, num_steps_in_contact_,
                     num_steps_, first_contact_.time, pairs);
}

}  // namespace vsrrt
