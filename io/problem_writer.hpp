// ProblemSpec -> omnitraj-problem/1 JSON (the inverse of io/problem_reader), so built-in and
// generated problems can be saved and planned again with `omnitraj plan`.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "problem/problem_spec.hpp"

namespace omnitraj {

nlohmann::json problem_to_json(const ProblemSpec& spec);
void write_problem(const std::string& path, const ProblemSpec& spec);  // atomic

}  // namespace omnitraj
