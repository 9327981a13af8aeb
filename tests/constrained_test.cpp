// The hard-constrained formulation: the terms' residuals (values tied to their penalties,
// state gradients against differences), ConstraintProblem's pattern, its Jacobian and cost
// gradient against central differences for every attitude map and orders 3 and 4, the
// sample rule, a term without residuals being absent, and the constrained backends' contract on small problems (minimum, infeasibility, limits,
// callback, exceptions) and through the planner on the slot.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>

#include "plugins/builtins.hpp"
#include "problem/constraint_problem.hpp"
#include "planner/planner.hpp"
#include "solver_test_options.hpp"
#include "problem/scenarios.hpp"
#include "verify/finite_difference.hpp"

#include "support/dense_jacobian.hpp"
#include "support/optional_solvers.hpp"

namespace omnitraj {
namespace {

using testing::five_point;
using testing::relative_error;

Vec4 random_quaternion(std::mt19937& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  Vec4 q(n(rng), n(rng), n(rng), n(rng));
  return q.normalized();
}

Mat3 rotation_of(const Vec4& q) {
  return Eigen::Quaterniond(q[0], q[1], q[2], q[3]).toRotationMatrix();
}

SampleState random_state(std::mt19937& rng, double scale, int polytope) {
  std::normal_distribution<double> n(0.0, scale);
  SampleState s;
  s.polytope = polytope;
  s.p = Vec3(4.5 + n(rng) * 0.3, n(rng) * 0.3, 1.5 + n(rng) * 0.3);  // near the slot
  s.v = Vec3(n(rng), n(rng), n(rng));
  s.a = Vec3(n(rng), n(rng), n(rng));
  s.j = Vec3(n(rng), n(rng), n(rng));
  s.q = random_quaternion(rng);
  s.R = rotation_of(s.q);
  s.omega = Vec3(n(rng), n(rng), n(rng));
  s.omega_dot = Vec3(n(rng), n(rng), n(rng));
  return s;
}

// Each field of the state as a list of scalars, for differences.
double* field(SampleState& s, int which, int index) {
  switch (which) {
    case 0: return &s.p[index];
    case 1: return &s.v[index];
    case 2: return &s.a[index];
    case 3: return &s.j[index];
    case 4: return &s.R(index / 3, index % 3);
    case 5: return &s.omega[index];
    default: return &s.omega_dot[index];
  }
}
double gradient_of(const StateGradient& g, int which, int index) {
  switch (which) {
    case 0: return g.p[index];
    case 1: return g.v[index];
    case 2: return g.a[index];
    case 3: return g.j[index];
    case 4: return g.R(index / 3, index % 3);
    case 5: return g.omega[index];
    default: return g.omega_dot[index];
  }
}

TEST(Residuals, BuiltInTermsMatchTheirPenaltiesAndDifferences) {
  Planner planner(slot_problem());
  const ProblemModel& m = planner.model();
  std::mt19937 rng(5);
  int checked = 0;
  for (const Term& term : m.terms) {
    const Penalty& P = *term.penalty;
    for (int polytope = 0; polytope < static_cast<int>(m.corridor.shrunk.size()); ++polytope) {
      const int count = P.residual_count(polytope);
      ASSERT_GT(count, 0) << term.type << " offers no residuals";
      for (int trial = 0; trial < 20; ++trial) {
        SampleState s = random_state(rng, trial < 10 ? 0.5 : 5.0, polytope);
        std::vector<double> r(count);
        std::vector<StateGradient> rows(count);
        for (auto& g : rows) g.setZero();
        P.residuals(s, r.data(), rows.data());
        // The penalty is the cube of the positive part of the residuals (times (2 max)^3 for
        // the norm limits, whose penalty is in |x|^2 - max^2).
        StateGradient unused;
        unused.setZero();
        const double f = P.evaluate(s, 1.0, unused);
        const double k = P.limit() > 0.0 ? 2.0 * P.limit() : 1.0;
        double expected = 0.0;
        for (double v : r) expected += std::pow(std::max(k * v, 0.0), 3);
        EXPECT_NEAR(f, expected, 1e-9 * std::max(1.0, expected)) << term.type;
        // Some residual is positive exactly when the penalty is active.
        const double worst = *std::max_element(r.begin(), r.end());
        EXPECT_EQ(worst > 0.0, f > 0.0) << term.type;
        // Values without rows are the same.
        std::vector<double> r2(count);
        P.residuals(s, r2.data(), nullptr);
        EXPECT_EQ(r, r2);
        // Every row against central differences in every state field.
        for (int which = 0; which < 7; ++which)
          for (int index = 0; index < (which == 4 ? 9 : 3); ++index) {
            for (int e = 0; e < count; ++e) {
              auto along = [&](double v) {
                SampleState t = s;
                *field(t, which, index) = v;
                std::vector<double> out(count);
                P.residuals(t, out.data(), nullptr);
                return out[e];
              };
              const double x0 = *field(s, which, index);
              const double fd = five_point(along, x0, 1e-4 * std::max(1.0, std::abs(x0)));
              EXPECT_LT(relative_error(gradient_of(rows[e], which, index), fd), 1e-7)
                  << term.type << " residual " << e << " field " << which << "[" << index << "]";
            }
          }
        ++checked;
      }
    }
  }
  EXPECT_GT(checked, 0);
}

// A user's term that implements only the penalty.
class NoResiduals final : public Penalty {
 public:
  unsigned needs() const override { return 0; }
  double evaluate(const SampleState&, double, StateGradient&) const override { return 0.0; }
  double violation(const SampleState&) const override { return -1.0; }
  std::string unit() const override { return "-"; }
};

struct Case {
  const char* scenario;
  const char* map;
  int order;
  const char* inner_waypoints = "free";  // settings.inner_waypoints: "free" or "hull" (xi)
};

using testing::dense_jacobian;

class ConstrainedForm : public ::testing::TestWithParam<Case> {};

TEST_P(ConstrainedForm, JacobianAndCostGradientMatchCentralDifferences) {
  const Case c = GetParam();
  ProblemSpec spec = scenario(c.scenario);
  spec.settings.attitude_map = c.map;
  spec.settings.order = c.order;
  spec.settings.samples_per_piece = 4;
  spec.settings.inner_waypoints = c.inner_waypoints;
  Planner planner(spec);
  ConstraintProblem problem(planner.model());
  const DecisionLayout& L = planner.model().layout;
  const int n = problem.dimension(), m = problem.constraint_count();
  ASSERT_EQ(n, L.dimension);
  ASSERT_GT(m, 0);

  // Pattern: m + 1 row starts, ascending in-range columns per row; rows of terms that read no
  // attitude have no sigma columns.
  const auto& start = problem.jacobian_row_start();
  const auto& cols = problem.jacobian_columns();
  ASSERT_EQ(static_cast<int>(start.size()), m + 1);
  EXPECT_EQ(start.back(), static_cast<int>(cols.size()));
  for (int r = 0; r < m; ++r) {
    const auto& row = problem.rows()[r];
    const bool attitude = (planner.model().terms[row.term].penalty->needs() & kNeedAttitude) != 0;
    for (int e = start[r]; e < start[r + 1]; ++e) {
      ASSERT_TRUE(cols[e] >= 0 && cols[e] < n);
      if (e > start[r]) ASSERT_LT(cols[e - 1], cols[e]);
      if (!attitude) ASSERT_FALSE(cols[e] >= L.sigma_offset && cols[e] < L.tau_offset);
    }
  }

  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0.0, 0.1);
  VecX x = planner.initial_guess();
  for (int i = 0; i < n; ++i) x[i] += noise(rng);

  VecX c0;
  MatX J;
  dense_jacobian(problem, x, c0, J);
  double worst = 0.0;
  for (int i = 0; i < n; ++i) {
    const double h = 1e-4 * std::max(1.0, std::abs(x[i]));
    // All rows at once: the five-point stencil on the vector of residuals.
    const VecX fd = testing::difference_column(problem, x, i, h);
    for (int r = 0; r < m; ++r) {
      const double e = relative_error(J(r, i), fd[r]);
      worst = std::max(worst, e);
      if (e > 1e-5) {
        ADD_FAILURE() << c.scenario << "/" << c.map << "/s=" << c.order << " row " << r
                      << " (term " << problem.rows()[r].term << ", piece "
                      << problem.rows()[r].piece << ", j " << problem.rows()[r].sample
                      << ") column " << i << ": analytic " << J(r, i) << ", differences "
                      << fd[r];
        return;
      }
    }
  }
  EXPECT_LT(worst, 1e-5);

  // The cost (energy + time + regulariser) against differences.
  VecX g(n), gs(n);
  const double f0 = problem.evaluate(x, g);
  EXPECT_TRUE(std::isfinite(f0));
  for (int i = 0; i < n; ++i) {
    const double h = 1e-4 * std::max(1.0, std::abs(x[i]));
    auto along = [&](double v) {
      VecX y = x;
      y[i] = v;
      return problem.evaluate(y, gs);
    };
    const double fd = testing::extrapolated(along, x[i], h);
    EXPECT_LT(relative_error(g[i], fd), 1e-5 * std::max(1.0, std::abs(f0) * 1e-6))
        << "cost gradient, column " << i << ": " << g[i] << " vs " << fd;
  }
}

INSTANTIATE_TEST_SUITE_P(
    MapsAndOrders, ConstrainedForm,
    ::testing::Values(Case{"slot", "stereographic", 4}, Case{"slot", "lie_algebra", 4},
                      Case{"slot", "euler_zyx", 4}, Case{"tilted_slot", "stereographic", 3},
                      Case{"open_space", "lie_algebra", 3},
                      Case{"slot", "stereographic", 4, "hull"}),
    [](const auto& info) {
      return std::string(info.param.scenario) + "_" + info.param.map + "_s" +
             std::to_string(info.param.order) + "_" + info.param.inner_waypoints;
    });

TEST(ConstrainedForm, SamplesSkipFixedEndsAndRowsCountEveryTerm) {
  ProblemSpec spec = slot_problem();
  spec.settings.samples_per_piece = 5;
  Planner planner(spec);
  ConstraintProblem problem(planner.model());
  const ProblemModel& m = planner.model();
  const int M = m.layout.pieces, kappa = 5;
  // Rows per (piece, sample): the sum of the terms' residual counts at that piece's polytope.
  int expected = 0;
  for (int i = 0; i < M; ++i) {
    int per_sample = 0;
    for (const Term& t : m.terms) per_sample += t.penalty->residual_count(m.layout.piece_polytope[i]);
    int samples = kappa;  // j = 1..kappa
    if (i > 0 && m.layout.piece_polytope[i] != m.layout.piece_polytope[i - 1]) ++samples;
    if (i == M - 1) --samples;  // the goal is fixed at order 4
    expected += samples * per_sample;
  }
  EXPECT_EQ(problem.constraint_count(), expected);
  for (const auto& row : problem.rows()) {
    EXPECT_FALSE(row.piece == 0 && row.sample == 0);
    EXPECT_FALSE(row.piece == M - 1 && row.sample == kappa);
  }
  EXPECT_TRUE(problem.absent_terms().empty());
}

// The feasibility tolerance the backends are handed comes from the problem's settings.
TEST(ConstrainedForm, ToleranceComesFromTheSettings) {
  ProblemSpec spec = slot_problem();
  spec.settings.samples_per_piece = 3;
  EXPECT_EQ(ConstraintProblem(Planner(spec).model()).constraint_tolerance(), 1e-4);
  spec.settings.constraint_tolerance = 3e-3;
  Planner planner(spec);
  EXPECT_EQ(ConstraintProblem(planner.model()).constraint_tolerance(), 3e-3);
}

TEST(ConstrainedForm, TermWithoutResidualsIsAbsent) {
  register_builtins();
  if (!penalties().contains("test_no_residuals"))
    penalties().add(
        "test_no_residuals",
        [](const Params&, const PenaltyContext&) { return std::unique_ptr<Penalty>(new NoResiduals()); },
        "test term without residuals");
  ProblemSpec spec = slot_problem();
  spec.settings.samples_per_piece = 4;
  Planner without(spec);
  const int rows_without = ConstraintProblem(without.model()).constraint_count();
  TermSpec extra;
  extra.type = "test_no_residuals";
  spec.penalties.push_back(extra);
  Planner with(spec);
  ConstraintProblem problem(with.model());
  EXPECT_EQ(problem.constraint_count(), rows_without);
  ASSERT_EQ(problem.absent_terms().size(), 1u);
  EXPECT_EQ(problem.absent_terms()[0], "test_no_residuals");
  // And a constrained solve says so in its message.
  OMNITRAJ_SKIP_WITHOUT_SOLVERS("ipopt_constrained");
  spec.settings.solver = "ipopt_constrained";
  spec.settings.samples_per_piece = 2;
  spec.settings.max_iterations = 2;
  Planner planner(spec);
  const PlanResult r = planner.plan();
  EXPECT_NE(r.summary.message.find("left out, no residuals: test_no_residuals"), std::string::npos)
      << r.summary.message;
}

// ---------------------------------------------------------------- the constrained backends

// min (x - 2)^2 + (y - 2)^2 s.t. x^2 + y^2 <= 1 (active at (1, 1) / sqrt 2) and x <= 5
// (inactive); `shift` moves the second constraint to x >= shift (infeasible for shift > 1).
class Disc final : public ConstrainedObjective {
 public:
  explicit Disc(double shift = -10.0) : shift_(shift), start_{0, 2, 3}, columns_{0, 1, 0} {}
  int dimension() const override { return 2; }
  double evaluate(const VecX& x, VecX& g) override {
    ++cost_calls;
    g << 2 * (x[0] - 2), 2 * (x[1] - 2);
    return (x[0] - 2) * (x[0] - 2) + (x[1] - 2) * (x[1] - 2);
  }
  int constraint_count() const override { return 2; }
  const std::vector<int>& jacobian_row_start() const override { return start_; }
  const std::vector<int>& jacobian_columns() const override { return columns_; }
  bool constraints(const VecX& x, VecX& c, double* J) override {
    if (throw_after >= 0 && ++constraint_calls > throw_after) throw std::domain_error("c failed");
    c[0] = x.squaredNorm() - 1.0;
    c[1] = shift_ > -10.0 ? shift_ - x[0] : x[0] - 5.0;
    if (J) {
      J[0] = 2 * x[0];
      J[1] = 2 * x[1];
      J[2] = shift_ > -10.0 ? -1.0 : 1.0;
    }
    return std::isfinite(c[0]);
  }
  double constraint_tolerance() const override { return 1e-7; }
  int cost_calls = 0, constraint_calls = 0, throw_after = -1;

 private:
  double shift_;
  std::vector<int> start_, columns_;
};

const char* const kConstrainedSolvers[] = {"ipopt_constrained", "nlopt_slsqp_constrained"};

// The registry hands out Solvers; a constrained backend must offer its constrained interface.
struct ConstrainedHandle {
  std::unique_ptr<Solver> owner;
  ConstrainedSolver* operator->() const { return owner->as_constrained(); }
};

ConstrainedHandle constrained_solver(const std::string& name) {
  register_builtins();
  ConstrainedHandle h{solvers().create(name)};
  if (!h.owner->as_constrained()) throw std::logic_error(name + " is not a ConstrainedSolver");
  EXPECT_EQ(h.owner->as_constrained(), static_cast<const Solver&>(*h.owner).as_constrained())
      << name;
  return h;
}

TEST(ConstrainedBackends, ReachTheConstrainedMinimum) {
  OMNITRAJ_SKIP_WITHOUT_SOLVERS("ipopt_constrained", "nlopt_slsqp_constrained");
  for (const char* name : kConstrainedSolvers) {
    Disc f;
    VecX x(2);
    x << -0.5, 0.3;
    const SolverSummary s = constrained_solver(name)->solve_constrained(f, x, precise_options());
    EXPECT_EQ(s.status, SolverStatus::converged) << name << ": " << s.BriefReport();
    EXPECT_LT((x - VecX::Constant(2, std::sqrt(0.5))).lpNorm<Eigen::Infinity>(), 1e-4)
        << name << ": " << x.transpose();
    VecX g(2), c(2);
    EXPECT_EQ(s.final_cost, f.evaluate(x, g)) << name;  // the returned point's cost
    f.constraints(x, c, nullptr);
    EXPECT_LE(c.maxCoeff(), f.constraint_tolerance()) << name;
    EXPECT_EQ(s.evaluations, f.cost_calls - 1) << name;  // minus the call just made
    EXPECT_GT(s.iterations, 0) << name;
  }
}

TEST(ConstrainedBackends, ReportAnInfeasibleProblem) {
  OMNITRAJ_SKIP_WITHOUT_SOLVERS("ipopt_constrained", "nlopt_slsqp_constrained");
  for (const char* name : kConstrainedSolvers) {
    Disc f(/*shift=*/2.0);  // x >= 2 and x^2 + y^2 <= 1
    VecX x = VecX::Zero(2);
    SolverOptions options = precise_options();
    options.max_iterations = 200;
    const SolverSummary s = constrained_solver(name)->solve_constrained(f, x, options);
    EXPECT_NE(s.status, SolverStatus::converged) << name << ": " << s.BriefReport();
    EXPECT_NE(s.message.find("no feasible point"), std::string::npos) << name << ": " << s.message;
  }
}

TEST(ConstrainedBackends, HonourIterationLimitAndCallback) {
  OMNITRAJ_SKIP_WITHOUT_SOLVERS("ipopt_constrained", "nlopt_slsqp_constrained");
  for (const char* name : kConstrainedSolvers) {
    Disc f;
    VecX x(2);
    x << -0.5, 0.3;
    SolverOptions options = precise_options();
    options.max_iterations = 2;
    SolverSummary s = constrained_solver(name)->solve_constrained(f, x, options);
    EXPECT_EQ(s.status, SolverStatus::max_iterations) << name << ": " << s.BriefReport();
    EXPECT_LE(s.iterations, 2) << name;

    Disc f2;
    x << -0.5, 0.3;
    SolverOptions stop;
    int seen = 0;
    stop.callback = [&seen](const IterationInfo& info) {
      ++seen;
      EXPECT_TRUE(std::isfinite(info.cost));
      return info.iteration < 2;
    };
    s = constrained_solver(name)->solve_constrained(f2, x, stop);
    EXPECT_EQ(s.status, SolverStatus::stopped) << name << ": " << s.BriefReport();
    EXPECT_EQ(seen, 2) << name;
  }
}

TEST(ConstrainedBackends, ExceptionsPropagateAndNanStartIsReported) {
  OMNITRAJ_SKIP_WITHOUT_SOLVERS("ipopt_constrained", "nlopt_slsqp_constrained");
  for (const char* name : kConstrainedSolvers) {
    Disc f;
    f.throw_after = 3;
    VecX x(2);
    x << -0.5, 0.3;
    EXPECT_THROW(constrained_solver(name)->solve_constrained(f, x, precise_options()),
                 std::domain_error)
        << name;
    EXPECT_TRUE(x.allFinite()) << name;

    Disc g;
    VecX nan_start(2);
    nan_start << std::numeric_limits<double>::quiet_NaN(), 0.0;
    const SolverSummary s =
        constrained_solver(name)->solve_constrained(g, nan_start, precise_options());
    EXPECT_EQ(s.status, SolverStatus::non_finite) << name << ": " << s.BriefReport();
  }
}

// Which registered solvers take the constrained form: exactly the *_constrained ones, and
// their constrained interface is the solver itself.
TEST(ConstrainedBackends, OnlyTheConstrainedBackendsOfferTheInterface) {
  register_builtins();
  int constrained = 0;
  for (const auto& e : solvers().entries()) {
    std::unique_ptr<Solver> s = e.factory();
    const bool named = e.name.size() > 12 && e.name.rfind("_constrained") == e.name.size() - 12;
    EXPECT_EQ(s->as_constrained() != nullptr, named) << e.name;
    if (ConstrainedSolver* c = s->as_constrained()) {
      EXPECT_EQ(static_cast<Solver*>(c), s.get()) << e.name;
      ++constrained;
    }
  }
  int built = 0;  // of the two, those this build has
  for (const char* name : kConstrainedSolvers) built += solvers().contains(name);
  EXPECT_EQ(constrained, built);
}

// A ConstrainedObjective handed to solve() is solved with its constraints (the same run as
// solve_constrained); a plain Objective is solved without any (ipopt_constrained as ipopt).
TEST(ConstrainedBackends, SolveOfAConstrainedObjectiveKeepsItsConstraints) {
  OMNITRAJ_SKIP_WITHOUT_SOLVERS("ipopt_constrained", "nlopt_slsqp_constrained");
  for (const char* name : kConstrainedSolvers) {
    Disc a, b;
    VecX xa(2), xb(2);
    xa << -0.5, 0.3;
    xb = xa;
    const SolverSummary sa = constrained_solver(name)->solve_constrained(a, xa, precise_options());
    std::unique_ptr<Solver> plain = solvers().create(name);
    Objective& as_objective = b;
    const SolverSummary sb = plain->solve(as_objective, xb, precise_options());
    EXPECT_EQ(xa, xb) << name;
    EXPECT_EQ(sa.iterations, sb.iterations) << name;
    EXPECT_EQ(sa.message, sb.message) << name;
    EXPECT_NEAR(xb.norm(), 1.0, 1e-6) << name;  // on the disc's rim, not at (2, 2)
  }
}

// The cost of Disc without its constraints: minimum at (2, 2).
class DiscCostOnly final : public Objective {
 public:
  int dimension() const override { return 2; }
  double evaluate(const VecX& x, VecX& g) override { return disc.evaluate(x, g); }
  Disc disc;
};

TEST(ConstrainedBackends, SolveOfAPlainObjectiveIgnoresConstraints) {
  OMNITRAJ_SKIP_WITHOUT_SOLVERS("ipopt_constrained", "nlopt_slsqp_constrained", "ipopt");
  register_builtins();
  for (const char* name : kConstrainedSolvers) {
    DiscCostOnly f;
    VecX x(2);
    x << -0.5, 0.3;
    const SolverSummary s = solvers().create(name)->solve(f, x, precise_options());
    EXPECT_EQ(s.status, SolverStatus::converged) << name << ": " << s.BriefReport();
    EXPECT_LT((x - VecX::Constant(2, 2.0)).lpNorm<Eigen::Infinity>(), 1e-4) << name;
  }
  // ipopt_constrained on a plain objective is the ipopt backend, message prefixed.
  DiscCostOnly f1, f2;
  VecX x1(2), x2(2);
  x1 << -0.5, 0.3;
  x2 = x1;
  const SolverSummary s1 = solvers().create("ipopt_constrained")->solve(f1, x1, precise_options());
  const SolverSummary s2 = solvers().create("ipopt")->solve(f2, x2, precise_options());
  EXPECT_EQ(x1, x2);
  EXPECT_EQ(s1.iterations, s2.iterations);
  EXPECT_EQ(s1.message, "ipopt_constrained (no constraints, as ipopt): " + s2.message);
}

// Every registered solver through Planner::plan on the slot at a coarse sampling and a
// short time limit: whatever the outcome, the result is complete (a trajectory, a check, the
// penalty cost parts) and says which form was solved.
TEST(ConstrainedBackends, PlanWithAnySolverOnTheSlot) {
  OMNITRAJ_SKIP_WITHOUT_SOLVERS("ipopt_constrained", "nlopt_slsqp_constrained");
  register_builtins();
  for (const char* name : kConstrainedSolvers) {
    ProblemSpec spec = slot_problem();
    spec.settings.solver = name;
    spec.settings.samples_per_piece = 2;
    spec.settings.max_iterations = 3;
    Planner planner(spec);
    // Three iterations leave a flight of hours: 0.01 s samples would make the dense check the
    // whole cost of this test, which is about the constrained path, not the check.
    planner.check_dt = 1.0;
    const PlanResult r = planner.plan();
    EXPECT_TRUE(r.summary.usable()) << name << ": " << r.summary.BriefReport();
    EXPECT_NE(r.summary.message.find("constraints"), std::string::npos) << r.summary.message;
    EXPECT_GT(r.trajectory.pieces(), 0);
    EXPECT_EQ(r.check.terms.size(), planner.model().terms.size());
    EXPECT_TRUE(std::isfinite(r.cost.total));
  }
}

}  // namespace
}  // namespace omnitraj
