// The one Ipopt lock (solvers/ipopt_common.hpp): an `ipopt` solve of the penalty form and an
// `ipopt_constrained` solve of the hard-constrained form, started at once on two threads, run
// one after the other, and each gives exactly its single-threaded result.
//
// How serialisation is observed: every evaluation of either problem appends its solve's tag
// to one shared log. Serialised solves give one run of each tag (AAA...BBB or BBB...AAA).
// Each objective's first evaluation waits until the other thread has called solve and then
// lingers, so that with two separate locks both solves would be inside Ipopt together, and
// their evaluations would interleave.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <mutex>
#include <thread>
#include <vector>

#include "planner/planner.hpp"
#include "plugins/builtins.hpp"
#include "problem/constraint_problem.hpp"
#include "problem/scenarios.hpp"

namespace omnitraj {
namespace {

// The evaluation log and the "the other solve has been called" flags.
struct Shared {
  std::mutex mutex;
  std::vector<char> log;
  std::atomic<bool> called[2] = {false, false};
  bool gated = false;  // only the two-thread run waits
  void record(int who) {
    const std::lock_guard<std::mutex> lock(mutex);
    log.push_back(who == 0 ? 'A' : 'B');
  }
  // Called at each evaluation of `who`; the first one waits for the other thread's solve call.
  void first_evaluation(int who, bool& done) {
    if (done || !gated) return;
    done = true;
    while (!called[1 - who].load()) std::this_thread::yield();
    std::this_thread::sleep_for(std::chrono::milliseconds(30));
  }
};

class LoggedObjective final : public Objective {
 public:
  LoggedObjective(Objective& f, Shared& shared) : f_(f), shared_(shared) {}
  int dimension() const override { return f_.dimension(); }
  double evaluate(const VecX& x, VecX& g) override {
    shared_.first_evaluation(0, started_);
    shared_.record(0);
    return f_.evaluate(x, g);
  }

 private:
  Objective& f_;
  Shared& shared_;
  bool started_ = false;
};

class LoggedConstrained final : public ConstrainedObjective {
 public:
  LoggedConstrained(ConstrainedObjective& f, Shared& shared) : f_(f), shared_(shared) {}
  int dimension() const override { return f_.dimension(); }
  double evaluate(const VecX& x, VecX& g) override {
    shared_.first_evaluation(1, started_);
    shared_.record(1);
    return f_.evaluate(x, g);
  }
  int constraint_count() const override { return f_.constraint_count(); }
  const std::vector<int>& jacobian_row_start() const override { return f_.jacobian_row_start(); }
  const std::vector<int>& jacobian_columns() const override { return f_.jacobian_columns(); }
  bool constraints(const VecX& x, VecX& c, double* jacobian) override {
    shared_.first_evaluation(1, started_);
    shared_.record(1);
    return f_.constraints(x, c, jacobian);
  }
  double constraint_tolerance() const override { return f_.constraint_tolerance(); }

 private:
  ConstrainedObjective& f_;
  Shared& shared_;
  bool started_ = false;
};

struct Outcome {
  VecX x;
  SolverSummary summary;
};

// Both solves, on fresh problems; on two threads at once when `together`.
void solve_both(bool together, Shared& shared, Outcome& penalty, Outcome& constrained) {
  ProblemSpec spec = slot_problem();
  spec.settings.samples_per_piece = 2;  // a small constrained form
  Planner penalty_planner(spec), constrained_planner(spec);
  ConstraintProblem problem(constrained_planner.model());
  LoggedObjective f(penalty_planner.objective(), shared);
  LoggedConstrained c(problem, shared);
  SolverOptions penalty_options = penalty_planner.solver_options();
  penalty_options.max_iterations = 40;
  SolverOptions constrained_options = constrained_planner.solver_options();
  constrained_options.max_iterations = 4;
  auto ipopt = solvers().create("ipopt");
  auto ipopt_constrained = solvers().create("ipopt_constrained");
  ASSERT_NE(ipopt_constrained->as_constrained(), nullptr);
  penalty.x = penalty_planner.initial_guess();
  constrained.x = constrained_planner.initial_guess();

  auto run_penalty = [&] {
    shared.called[0] = true;
    penalty.summary = ipopt->solve(f, penalty.x, penalty_options);
  };
  auto run_constrained = [&] {
    shared.called[1] = true;
    constrained.summary =
        ipopt_constrained->as_constrained()->solve_constrained(c, constrained.x,
                                                               constrained_options);
  };
  shared.gated = together;
  if (together) {
    std::thread a(run_penalty), b(run_constrained);
    a.join();
    b.join();
  } else {
    run_penalty();
    run_constrained();
  }
}

TEST(IpoptLock, PenaltyAndConstrainedSolvesAreSerialisedAndUnchanged) {
  register_builtins();
  Shared alone_log, together_log;
  Outcome p1, c1, p2, c2;
  solve_both(false, alone_log, p1, c1);
  solve_both(true, together_log, p2, c2);

  // Serialised: the log changes tag once.
  const std::vector<char>& log = together_log.log;
  ASSERT_FALSE(log.empty());
  int switches = 0;
  for (size_t k = 1; k < log.size(); ++k) switches += log[k] != log[k - 1];
  EXPECT_EQ(switches, 1) << "evaluations of the two solves interleaved: the Ipopt solves ran "
                            "at the same time";
  EXPECT_EQ(log.size(), alone_log.log.size());

  // And each solve is exactly what it is alone.
  EXPECT_GT(p1.summary.iterations, 1) << p1.summary.BriefReport();
  EXPECT_GT(c1.summary.iterations, 1) << c1.summary.BriefReport();
  EXPECT_EQ(p1.x, p2.x);
  EXPECT_EQ(c1.x, c2.x);
  EXPECT_EQ(p1.summary.status, p2.summary.status);
  EXPECT_EQ(c1.summary.status, c2.summary.status);
  EXPECT_EQ(p1.summary.iterations, p2.summary.iterations);
  EXPECT_EQ(c1.summary.iterations, c2.summary.iterations);
  EXPECT_EQ(p1.summary.final_cost, p2.summary.final_cost);
  EXPECT_EQ(c1.summary.final_cost, c2.summary.final_cost);
  EXPECT_EQ(p1.summary.message, p2.summary.message);
  EXPECT_EQ(c1.summary.message, c2.summary.message);
}

}  // namespace
}  // namespace omnitraj
