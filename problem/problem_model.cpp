#include "problem/problem_model.hpp"

namespace omnitraj {

ProblemSpec stated_problem(const ProblemModel& model) {
  ProblemSpec spec = model.spec;
  spec.penalties.clear();
  for (const Term& t : model.terms) {
    TermSpec ts;
    ts.name = t.name;
    ts.type = t.type;
    ts.weight = t.weight;
    ts.enabled = t.enabled;
    ts.params = t.params;
    ts.field = t.field;
    ts.object = t.penalty;  // the object already made: a copy plans with the same term
    spec.penalties.push_back(std::move(ts));
  }
  return spec;
}

}  // namespace omnitraj
