// Lists of names on the command line: "a,b" or repeated flags, "all" for every registered one
// (omnitraj bench --solvers / --attitude-maps, bench feasibility --maps).
#pragma once

#include <algorithm>
#include <string>
#include <vector>


#include "core/error.hpp"

namespace omnitraj::cli {

inline std::vector<std::string> split(const std::string& text, char sep) {
  std::vector<std::string> out;
  std::string item;
  for (char c : text) {
    if (c == sep) {
      out.push_back(item);
      item.clear();
    } else {
      item += c;
    }
  }
  out.push_back(item);
  return out;
}

// The names in `args`, each checked against `known`, in order without repeats; an unknown
// one is InputError("", flag, known.unknown(name)): "unknown <kind> 'x' (known: ...)", or that
// it is not built in.
template <class Registry>
std::vector<std::string> names_from(const std::vector<std::string>& args, const Registry& known,
                                    const char* flag) {
  std::vector<std::string> out;
  for (const std::string& arg : args)
    for (const std::string& name : split(arg, ',')) {
      if (name == "all") {
        for (const auto& e : known.entries())
          if (std::find(out.begin(), out.end(), e.name) == out.end()) out.push_back(e.name);
        continue;
      }
      if (!known.contains(name)) throw InputError("", flag, known.unknown(name));
      if (std::find(out.begin(), out.end(), name) == out.end()) out.push_back(name);
    }
  return out;
}

}  // namespace omnitraj::cli
