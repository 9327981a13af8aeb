// An Eigen vector as a JSON array of numbers (non-finite values become null on output).
#pragma once

#include <nlohmann/json.hpp>

#include "core/types.hpp"

namespace omnitraj {

inline nlohmann::json json_array(const Eigen::Ref<const VecX>& v) {
  nlohmann::json a = nlohmann::json::array();
  for (int i = 0; i < v.size(); ++i) a.push_back(v[i]);
  return a;
}

}  // namespace omnitraj
