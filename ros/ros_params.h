#pragma once
// Reading a node's private parameters: a parameter that is set overrides the default, one of the
// wrong type or value is an error naming it (never silently ignored).

#include <cmath>
#include <string>

#include <ros/node_handle.h>

#include "vsrrt/common/error.h"

namespace vsrrt::ros1 {

/// `*value` = the parameter `name` of `node` when it is set. @throws vsrrt::Error naming it on a wrong type.
template <typename T>
void ReadParam(const ros::NodeHandle& node, const std::string& name, T* value) {
  if (!node.hasParam(name)) return;
  T v;
  if (!node.getParam(name, v)) Throw("parameter {} has the wrong type", node.resolveName(name));
  *value = v;
}

/// @throws vsrrt::Error "~name = value must be > 0" unless `value` is finite and positive.
inline void RequirePositive(double value, const char* name) {
  if (!std::isfinite(value) || value <= 0) Throw("~{} = {} must be > 0", name, value);
}

}  // namespace vsrrt::ros1
