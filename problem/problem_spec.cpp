#include "problem/problem_spec.hpp"

#include <algorithm>
#include <map>
#include <stdexcept>

#include "core/error.hpp"

namespace omnitraj {

std::vector<TermSpec> default_penalties() {
  auto term = [](const char* type, double weight, double max) {
    TermSpec t;
    t.type = type;
    t.weight = weight;
    if (max > 0.0) t.params["max"] = max;
    t.field = "penalties (default)";
    return t;
  };
  // The paper's settings (Sec. IV-A): v 0.8 m/s, a 5 m/s^2, omega 0.8 rad/s.
  return {term("velocity", 1e4, 0.8), term("acceleration", 1e4, 5.0),
          term("angular_velocity", 1e4, 0.8), term("corridor", 9e4, 0.0)};
}

std::vector<std::string> term_names(const std::vector<TermSpec>& terms) {
  std::vector<std::string> names;
  names.reserve(terms.size());
  auto taken = [&](const std::string& n) {
    if (std::find(names.begin(), names.end(), n) != names.end()) return true;
    // An explicit name later in the list keeps it: defaults step aside.
    for (const TermSpec& t : terms)
      if (t.name == n) return true;
    return false;
  };
  for (const TermSpec& t : terms) {
    if (!t.name.empty()) {
      names.push_back(t.name);
      continue;
    }
    std::string n = t.type;
    for (int k = 2; taken(n); ++k) n = t.type + "_" + std::to_string(k);
    names.push_back(n);
  }
  return names;
}

void check_term_names(const std::vector<TermSpec>& terms, const std::string& file) {
  const std::vector<std::string> names = term_names(terms);
  std::map<std::string, std::size_t> first;  // name -> the term that has it
  for (std::size_t k = 0; k < names.size(); ++k) {
    const auto [at, fresh] = first.emplace(names[k], k);
    if (!fresh)
      throw InputError(file, terms[k].field + ".name",
                       "the name '" + names[k] + "' is taken by " + terms[at->second].field);
  }
}

namespace {

std::size_t index_of(const std::vector<TermSpec>& terms, const std::string& name) {
  const std::vector<std::string> names = term_names(terms);
  for (std::size_t i = 0; i < names.size(); ++i)
    if (names[i] == name) return i;
  std::string list;
  for (const std::string& n : names) list += (list.empty() ? "" : ", ") + n;
  throw std::out_of_range("no term named '" + name + "' (terms: " +
                          (list.empty() ? std::string("none") : list) + ")");
}

TermSpec& append(ProblemSpec& spec, TermSpec t) {
  t.field = "penalties[" + std::to_string(spec.penalties.size()) + "]";
  spec.penalties.push_back(std::move(t));
  TermSpec& added = spec.penalties.back();
  if (added.name.empty()) added.name = term_names(spec.penalties).back();
  return added;
}

}  // namespace

TermSpec& ProblemSpec::add_term(const std::string& type, double weight, nlohmann::json params) {
  TermSpec t;
  t.type = type;
  t.weight = weight;
  t.params = params.is_null() ? nlohmann::json::object() : std::move(params);
  return append(*this, std::move(t));
}

TermSpec& ProblemSpec::add_term(const std::string& name, std::unique_ptr<Penalty> term,
                                double weight) {
  if (!term) throw std::invalid_argument("add_term('" + name + "'): the term object is null");
  TermSpec t;
  t.name = name;
  t.type = name;
  t.weight = weight;
  t.object = std::shared_ptr<const Penalty>(std::move(term));
  return append(*this, std::move(t));
}

TermSpec& ProblemSpec::add_term(const std::string& name, TermMaker maker, double weight) {
  if (!maker) throw std::invalid_argument("add_term('" + name + "'): the maker is empty");
  TermSpec t;
  t.name = name;
  t.type = name;
  t.weight = weight;
  t.maker = std::move(maker);
  return append(*this, std::move(t));
}

TermSpec& ProblemSpec::term(const std::string& name) {
  return penalties[index_of(penalties, name)];
}

const TermSpec& ProblemSpec::term(const std::string& name) const {
  return penalties[index_of(penalties, name)];
}

bool ProblemSpec::has_term(const std::string& name) const {
  const std::vector<std::string> names = term_names(penalties);
  return std::find(names.begin(), names.end(), name) != names.end();
}

void ProblemSpec::remove_term(const std::string& name) {
  penalties.erase(penalties.begin() + static_cast<std::ptrdiff_t>(index_of(penalties, name)));
}

}  // namespace omnitraj
