// Every registered solver (the built-in ones and the external backends) against the same
// contract: known minima reached, limits and the callback honoured, the Summary filled, the best
// iterate returned, and NaN regions survived.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <iterator>
#include <limits>
#include <stdexcept>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "core/build_config.hpp"
#include "solver_test_options.hpp"
#include "solvers/external_solvers.hpp"
#include "solvers/solver.hpp"

namespace omnitraj {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Built-ins, then the external backends (skipping a name the built-ins already added, in case
// register_builtin_solvers comes to include them).
const SolverRegistry& conformance_registry() {
  static const SolverRegistry registry = [] {
    SolverRegistry all("solver");
    register_builtin_solvers(all);
    SolverRegistry external("solver");
    register_external_solvers(external);
    for (const auto& e : external.entries())
      if (!all.contains(e.name)) all.add(e.name, e.factory, e.description);
    return all;
  }();
  return registry;
}

std::vector<std::string> solver_names() {
  std::vector<std::string> names;
  for (const auto& e : conformance_registry().entries()) names.push_back(e.name);
  return names;
}

// Records every evaluation, so that tests can compare the Summary with what really happened.
class Recorded : public Objective {
 public:
  int dimension() const override { return dimension_; }
  double evaluate(const VecX& x, VecX& g) override {
    EXPECT_EQ(x.size(), dimension_);
    EXPECT_EQ(g.size(), dimension_);
    if (sleep_ms_ > 0) std::this_thread::sleep_for(std::chrono::milliseconds(sleep_ms_));
    ++calls;
    const double f = value(x, g);
    if (std::isfinite(f) && g.allFinite())
      lowest = std::min(lowest, f);
    else
      ++non_finite_calls;
    return f;
  }
  // Re-evaluates without recording.
  double value_at(const VecX& x) {
    VecX g(dimension_);
    return value(x, g);
  }

  int calls = 0;
  int non_finite_calls = 0;
  double lowest = std::numeric_limits<double>::infinity();

 protected:
  explicit Recorded(int dimension, int sleep_ms = 0)
      : dimension_(dimension), sleep_ms_(sleep_ms) {}
  virtual double value(const VecX& x, VecX& g) const = 0;

 private:
  int dimension_;
  int sleep_ms_;
};

// Extended Rosenbrock (pairs (x_{2i}, x_{2i+1})); minimum 0 at all ones.
class Rosenbrock : public Recorded {
 public:
  explicit Rosenbrock(int dimension = 2, int sleep_ms = 0) : Recorded(dimension, sleep_ms) {}
  static VecX start(int dimension) {
    VecX x(dimension);
    for (int i = 0; i < dimension; i += 2) x.segment<2>(i) << -1.2, 1.0;
    return x;
  }

 protected:
  double value(const VecX& x, VecX& g) const override {
    double f = 0.0;
    for (int i = 0; i + 1 < x.size(); i += 2) {
      const double a = x[i + 1] - x[i] * x[i], b = 1.0 - x[i];
      f += 100.0 * a * a + b * b;
      g[i] = -400.0 * a * x[i] - 2.0 * b;
      g[i + 1] = 200.0 * a;
    }
    return f;
  }
};

// 0.5 (x - c)' A (x - c) with eigenvalues log-spaced in [1, 100] in a rotated basis;
// minimum 0 at c.
class Quadratic : public Recorded {
 public:
  explicit Quadratic(int n) : Recorded(n), a_(n, n), c_(n) {
    VecX v(n), lambda(n);
    for (int i = 0; i < n; ++i) {
      v[i] = std::sin(1.0 + i);
      c_[i] = std::cos(0.7 * i) + 0.1 * i;
      lambda[i] = std::pow(100.0, static_cast<double>(i) / (n - 1));
    }
    const MatX q = MatX::Identity(n, n) - 2.0 * v * v.transpose() / v.squaredNorm();
    a_ = q * lambda.asDiagonal() * q.transpose();
  }
  const VecX& minimiser() const { return c_; }

 protected:
  double value(const VecX& x, VecX& g) const override {
    const VecX d = x - c_;
    g = a_ * d;
    return 0.5 * d.dot(g);
  }

 private:
  MatX a_;
  VecX c_;
};

// |x - 1|^2, undefined (NaN) beyond x_0 = 0.5: every descent method walks into the NaN region
// while approaching the boundary, where the infimum lies.
class NanBeyondBoundary : public Recorded {
 public:
  NanBeyondBoundary() : Recorded(5) {}
  static constexpr double kBoundary = 0.5;

 protected:
  double value(const VecX& x, VecX& g) const override {
    if (x[0] > kBoundary) {
      g.setConstant(kNaN);
      return kNaN;
    }
    g = 2.0 * (x.array() - 1.0).matrix();
    return (x.array() - 1.0).matrix().squaredNorm();
  }
};

// Rosenbrock-2, NaN outside |x|_inf <= 1.3: the first steps from (-1.2, 1) overshoot there,
// yet the minimum (1, 1) is inside.
class BoxedRosenbrock : public Rosenbrock {
 protected:
  double value(const VecX& x, VecX& g) const override {
    if (x.lpNorm<Eigen::Infinity>() > 1.3) {
      g.setConstant(kNaN);
      return kNaN;
    }
    return Rosenbrock::value(x, g);
  }
};

class SolverConformance : public ::testing::TestWithParam<std::string> {
 protected:
  std::unique_ptr<Solver> make() const { return conformance_registry().create(GetParam()); }

  // Runs the solver and checks what every run must satisfy, whatever its outcome.
  SolverSummary run(Recorded& f, VecX& x, const SolverOptions& options) {
    const VecX x0 = x;
    const double f0 = f.value_at(x0);
    auto solver = make();
    EXPECT_EQ(solver->name(), GetParam());
    const SolverSummary s = solver->solve(f, x, options);
    EXPECT_FALSE(s.message.empty()) << to_string(s.status);
    EXPECT_EQ(s.evaluations, f.calls) << "evaluations must count the objective's calls";
    EXPECT_GE(s.time_ms, 0.0);
    EXPECT_EQ(x.size(), x0.size());
    if (std::isfinite(f0)) {
      EXPECT_EQ(s.initial_cost, f0);
      EXPECT_TRUE(x.allFinite());
      // The returned x is the best finite point of all evaluations, and final_cost is f there.
      EXPECT_EQ(f.value_at(x), s.final_cost) << s.BriefReport();
      EXPECT_EQ(s.final_cost, f.lowest) << s.BriefReport();
      EXPECT_LE(s.final_cost, s.initial_cost);
    }
    return s;
  }

  static void print_row(const char* problem, const std::string& solver, const SolverSummary& s) {
    std::printf("[ table    ] %-14s %-12s %-18s iterations %5d evaluations %6d time %9.3f ms "
                "final cost %.3e\n",
                solver.c_str(), problem, to_string(s.status), s.iterations, s.evaluations,
                s.time_ms, s.final_cost);
  }
};

// Rosenbrock's valley is where a first-order method like MMA crawls (linear convergence, a
// few thousand iterations): a tight function tolerance keeps it from stopping on a tiny
// per-iteration decrease, and the budget lets it arrive.
SolverOptions rosenbrock_options() {
  SolverOptions options = precise_options();
  options.function_tolerance = 1e-12;
  options.max_iterations = 10000;
  return options;
}

TEST_P(SolverConformance, Rosenbrock2ReachesMinimum) {
  Rosenbrock f(2);
  VecX x = Rosenbrock::start(2);
  const SolverSummary s = run(f, x, rosenbrock_options());
  print_row("rosenbrock2", GetParam(), s);
  EXPECT_TRUE(s.usable()) << s.BriefReport();
  EXPECT_LT((x - VecX::Ones(2)).lpNorm<Eigen::Infinity>(), 1e-3) << x.transpose();
  EXPECT_LT(s.final_cost, 1e-7) << s.BriefReport();
}

TEST_P(SolverConformance, Quadratic50ReachesMinimum) {
  Quadratic f(50);
  VecX x = VecX::Zero(50);
  const SolverSummary s = run(f, x, precise_options());
  print_row("quadratic50", GetParam(), s);
  EXPECT_TRUE(s.usable()) << s.BriefReport();
  EXPECT_LT((x - f.minimiser()).lpNorm<Eigen::Infinity>(),
            1e-4 * f.minimiser().lpNorm<Eigen::Infinity>())
      << s.BriefReport();
}

TEST_P(SolverConformance, SummaryIsFilled) {
  Rosenbrock f(2);
  VecX x = Rosenbrock::start(2);
  const SolverSummary s = run(f, x, precise_options());
  EXPECT_GT(s.iterations, 0);
  EXPECT_GT(s.evaluations, 0);
  EXPECT_GE(s.initial_cost, s.final_cost);
  EXPECT_GT(s.initial_cost, s.final_cost);  // Rosenbrock's start is far from its minimum
  EXPECT_FALSE(s.message.empty());
  EXPECT_FALSE(s.BriefReport().empty());
}

TEST_P(SolverConformance, MaxIterationsHonoured) {
  Rosenbrock f(2);
  VecX x = Rosenbrock::start(2);
  SolverOptions options = precise_options();
  options.max_iterations = 5;
  const SolverSummary s = run(f, x, options);
  EXPECT_EQ(s.status, SolverStatus::max_iterations) << s.BriefReport();
  EXPECT_LE(s.iterations, 5);
  EXPECT_GT(s.iterations, 0);
}

TEST_P(SolverConformance, TimeLimitHonoured) {
  // Each evaluation sleeps at least 1 ms, so 500 evaluations take at least 0.5 s: far past the
  // 30 ms limit, and far fewer than minimising extended Rosenbrock-20 takes.
  Rosenbrock f(20, /*sleep_ms=*/1);
  VecX x = Rosenbrock::start(20);
  SolverOptions options = precise_options();
  options.time_limit = 0.03;
  const SolverSummary s = run(f, x, options);
  EXPECT_EQ(s.status, SolverStatus::time_limit) << s.BriefReport();
  EXPECT_LT(s.evaluations, 500) << s.BriefReport();
  EXPECT_LT(s.iterations, options.max_iterations);
}

TEST_P(SolverConformance, CallbackStopsTheRun) {
  Rosenbrock f(2);
  VecX x = Rosenbrock::start(2);
  SolverOptions options = precise_options();
  std::vector<IterationInfo> seen;
  options.callback = [&seen](const IterationInfo& info) {
    seen.push_back(info);
    return info.iteration < 3;
  };
  const SolverSummary s = run(f, x, options);
  EXPECT_EQ(s.status, SolverStatus::stopped) << s.BriefReport();
  ASSERT_EQ(seen.size(), 3u);
  EXPECT_EQ(s.iterations, 3);
  for (size_t k = 0; k < seen.size(); ++k) {
    EXPECT_EQ(seen[k].iteration, static_cast<int>(k) + 1);
    EXPECT_TRUE(std::isfinite(seen[k].cost));
    EXPECT_GE(seen[k].gradient_norm, 0.0);
    EXPECT_GE(seen[k].step, 0.0);
    EXPECT_GE(seen[k].elapsed_s, 0.0);
    EXPECT_GT(seen[k].evaluations, 0);
    if (k > 0) EXPECT_GE(seen[k].evaluations, seen[k - 1].evaluations);
  }
  EXPECT_LE(seen.back().evaluations, s.evaluations);
}

TEST_P(SolverConformance, SurvivesNanRegion) {
  NanBeyondBoundary f;
  VecX x = VecX::Zero(5);
  SolverOptions options = precise_options();
  options.max_iterations = 200;
  const SolverSummary s = run(f, x, options);
  std::printf("[ nan      ] %-14s %s, %d of %d evaluations NaN\n", GetParam().c_str(),
              s.BriefReport().c_str(), f.non_finite_calls, f.calls);
  EXPECT_GT(f.non_finite_calls, 0) << "the test must reach the NaN region";
  EXPECT_TRUE(std::isfinite(s.final_cost));
  EXPECT_LT(s.final_cost, s.initial_cost) << s.BriefReport();
  EXPECT_LE(x[0], NanBeyondBoundary::kBoundary);
}

TEST_P(SolverConformance, RosenbrockUndefinedOutsideABoxReachesMinimum) {
  BoxedRosenbrock f;
  VecX x = Rosenbrock::start(2);
  const SolverSummary s = run(f, x, rosenbrock_options());
  std::printf("[ nan      ] %-14s %s, %d of %d evaluations NaN\n", GetParam().c_str(),
              s.BriefReport().c_str(), f.non_finite_calls, f.calls);
  EXPECT_GT(f.non_finite_calls, 0) << "the test must reach the NaN region";
  EXPECT_TRUE(s.usable()) << s.BriefReport();
  EXPECT_LT((x - VecX::Ones(2)).lpNorm<Eigen::Infinity>(), 1e-3) << x.transpose();
}

// f = |x|^2 with the gradient's sign flipped: no method can descend along it, and none may
// call the result converged.
class UphillGradient : public Recorded {
 public:
  UphillGradient() : Recorded(2) {}

 protected:
  double value(const VecX& x, VecX& g) const override {
    g = -2.0 * x;
    return x.squaredNorm();
  }
};

TEST_P(SolverConformance, WrongGradientIsNotConvergence) {
  UphillGradient f;
  VecX x(2);
  x << 3.0, -4.0;
  const SolverSummary s = run(f, x, precise_options());
  EXPECT_NE(s.status, SolverStatus::converged) << s.BriefReport();
  EXPECT_EQ(s.final_cost, s.initial_cost) << s.BriefReport();
}

TEST_P(SolverConformance, NanAtStartIsReported) {
  NanBeyondBoundary f;
  VecX x = VecX::Constant(5, 0.75);
  const VecX x0 = x;
  const SolverSummary s = run(f, x, precise_options());
  EXPECT_EQ(s.status, SolverStatus::non_finite) << s.BriefReport();
  EXPECT_FALSE(s.usable());
  EXPECT_EQ(x, x0);
}

// 1000 + extended Rosenbrock: a large constant makes a per-iteration relative test (such as
// Ceres' own function_tolerance) fire long before our decrease over `past` iterations.
class OffsetRosenbrock : public Rosenbrock {
 public:
  using Rosenbrock::Rosenbrock;

 protected:
  double value(const VecX& x, VecX& g) const override { return 1000.0 + Rosenbrock::value(x, g); }
};

// "Converged" means our tolerances (SolverOptions), whatever the backend's own rules: the
// gradient test at the returned point, or the cost's decrease over the last `past` iterations.
// NLopt's methods are the documented exception: their function test is NLopt's ftol, because
// our past test cannot run on their improving evaluations (docs/solvers.md).
TEST_P(SolverConformance, ConvergedMeansOurTolerances) {
  if (GetParam().rfind("nlopt_", 0) == 0) GTEST_SKIP() << "function test is NLopt's own ftol";
  OffsetRosenbrock f(10);
  VecX x = Rosenbrock::start(10);
  SolverOptions options = precise_options();
  std::vector<double> costs;
  options.callback = [&costs](const IterationInfo& i) {
    costs.push_back(i.cost);
    return true;
  };
  const SolverSummary s = make()->solve(f, x, options);
  ASSERT_EQ(s.status, SolverStatus::converged) << s.BriefReport();
  VecX g(x.size());
  f.value_at(x);
  const double fx = f.evaluate(x, g);
  const bool gradient_small =
      g.lpNorm<Eigen::Infinity>() <=
      options.gradient_tolerance * std::max(1.0, x.lpNorm<Eigen::Infinity>());
  const size_t past = static_cast<size_t>(options.past);
  const bool decrease_small =
      costs.size() > past &&
      costs[costs.size() - 1 - past] - costs.back() <=
          options.function_tolerance * std::max(1.0, std::abs(fx));
  EXPECT_TRUE(gradient_small || decrease_small)
      << s.BriefReport() << "\n|g|_inf = " << g.lpNorm<Eigen::Infinity>() << ", " << costs.size()
      << " iterations";
}

TEST_P(SolverConformance, InvalidOptionsAreRefused) {
  Rosenbrock f(2);
  VecX x = Rosenbrock::start(2);
  const VecX x0 = x;
  SolverOptions options = precise_options();
  options.memory = 0;
  const SolverSummary s = make()->solve(f, x, options);
  EXPECT_EQ(s.status, SolverStatus::failed);
  EXPECT_FALSE(s.message.empty());
  EXPECT_EQ(x, x0);
}

INSTANTIATE_TEST_SUITE_P(AllRegistered, SolverConformance, ::testing::ValuesIn(solver_names()),
                         [](const ::testing::TestParamInfo<std::string>& info) {
                           return info.param;
                         });

// The external backends' own promises: each is registered, with a description, when its
// library is built in (core/build_config.hpp), and otherwise left out, so that asking for it
// says that it is not built in and what it takes; never both.
TEST(ExternalSolvers, RegisteredWhenBuiltInAndOtherwiseSaySo) {
  SolverRegistry registry("solver");
  register_external_solvers(registry);
  const std::pair<const char*, const build::OptionalLibrary*> backends[] = {
      {"nlopt_lbfgs", &build::kNlopt},     {"nlopt_tnewton", &build::kNlopt},
      {"nlopt_mma", &build::kNlopt},       {"nlopt_slsqp_constrained", &build::kNlopt},
      {"ipopt", &build::kIpopt},           {"ipopt_constrained", &build::kIpopt},
      {"ceres_lbfgs", &build::kCeres}};
  for (const auto& [name, library] : backends) {
    EXPECT_EQ(registry.contains(name), library->built_in) << name;
    EXPECT_EQ(registry.left_out().count(name), library->built_in ? 0u : 1u) << name;
    if (library->built_in) {
      EXPECT_EQ(registry.create(name)->name(), name);
      continue;
    }
    try {
      registry.create(name);
      ADD_FAILURE() << name << " was made";
    } catch (const UnknownNameError& e) {
      EXPECT_EQ(std::string(e.what()),
                std::string("solver '") + name + "' is not built in: " + library->what_it_takes);
    }
    EXPECT_NE(registry.known().find(name), std::string::npos) << registry.known();
  }
  EXPECT_EQ(registry.entries().size() + registry.left_out().size(), std::size(backends));
  for (const auto& e : registry.entries()) EXPECT_FALSE(e.description.empty()) << e.name;
  EXPECT_THROW(register_external_solvers(registry), std::runtime_error);
}

// Rosenbrock-2 that throws from its fourth call on.
class Throws : public Rosenbrock {
 public:
  double evaluate(const VecX& x, VecX& g) override {
    if (++calls_ > 3) throw std::domain_error("objective failed");
    return Rosenbrock::evaluate(x, g);
  }

 private:
  int calls_ = 0;
};

TEST(ExternalSolvers, ObjectiveExceptionsPropagate) {
  SolverRegistry registry("solver");
  register_external_solvers(registry);
  if (registry.entries().empty()) GTEST_SKIP() << "no external solver is built in";
  for (const auto& e : registry.entries()) {
    Throws f;
    VecX x = Rosenbrock::start(2);
    EXPECT_THROW(e.factory()->solve(f, x, precise_options()), std::domain_error) << e.name;
    // x is still the best point seen before the exception.
    EXPECT_TRUE(x.allFinite()) << e.name;
    EXPECT_EQ(f.value_at(x), f.lowest) << e.name;
  }
}

TEST(ExternalSolvers, ZeroIterationsReturnsTheStart) {
  SolverRegistry registry("solver");
  register_external_solvers(registry);
  if (registry.entries().empty()) GTEST_SKIP() << "no external solver is built in";
  for (const auto& e : registry.entries()) {
    Rosenbrock f(2);
    VecX x = Rosenbrock::start(2);
    const VecX x0 = x;
    SolverOptions options = precise_options();
    options.max_iterations = 0;
    const SolverSummary s = e.factory()->solve(f, x, options);
    EXPECT_EQ(s.status, SolverStatus::max_iterations) << e.name;
    EXPECT_EQ(s.iterations, 0) << e.name;
    EXPECT_EQ(s.final_cost, s.initial_cost) << e.name;
    EXPECT_EQ(x, x0) << e.name;
  }
}

}  // namespace
}  // namespace omnitraj
