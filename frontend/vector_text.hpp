// "x,y,z" (commas and/or spaces) as a vector, for command-line options.
#pragma once

#include <cmath>
#include <optional>
#include <sstream>
#include <string>

#include "core/types.hpp"

namespace omnitraj {

// The numbers in `text` when there are exactly `n` of them, all finite; nullopt otherwise.
inline std::optional<VecX> parse_vector_text(std::string text, int n) {
  for (char& c : text)
    if (c == ',') c = ' ';
  std::istringstream in(text);
  VecX v(n);
  for (int i = 0; i < n; ++i)
    if (!(in >> v[i]) || !std::isfinite(v[i])) return std::nullopt;
  std::string rest;
  if (in >> rest) return std::nullopt;
  return v;
}

}  // namespace omnitraj
