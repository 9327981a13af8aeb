// Tests of our L-BFGS and the shared solver layer (status names, options, registry).
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include <Eigen/QR>

#include "solver_test_options.hpp"
#include "solvers/lbfgs.hpp"
#include "solvers/solver.hpp"

#include "support/allocation_counter.hpp"

namespace omnitraj {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// The extended Rosenbrock function of More, Garbow and Hillstrom: n/2 independent 2-D valleys,
// unique minimum at (1, ..., 1) with f = 0.
class Rosenbrock : public Objective {
 public:
  explicit Rosenbrock(int n, std::chrono::microseconds sleep = {}) : n_(n), sleep_(sleep) {}
  int dimension() const override { return n_; }
  double evaluate(const VecX& x, VecX& g) override {
    ++evaluations;
    if (sleep_.count() > 0) std::this_thread::sleep_for(sleep_);
    double f = 0.0;
    for (int i = 0; i + 1 < n_; i += 2) {
      const double a = x(i + 1) - x(i) * x(i);
      const double b = 1.0 - x(i);
      f += 100.0 * a * a + b * b;
      g(i) = -400.0 * a * x(i) - 2.0 * b;
      g(i + 1) = 200.0 * a;
    }
    return f;
  }
  static VecX start(int n) {
    VecX x(n);
    for (int i = 0; i < n; ++i) x(i) = (i % 2 == 0) ? -1.2 : 1.0;
    return x;
  }
  int evaluations = 0;

 private:
  int n_;
  std::chrono::microseconds sleep_;
};

// 0.5 (x - c)' A (x - c) with A = Q diag(lambda) Q', lambda log-spaced from 1 to `condition`.
class Quadratic : public Objective {
 public:
  Quadratic(int n, double condition, unsigned seed) : c(n) {
    std::mt19937 rng(seed);
    std::normal_distribution<double> normal;
    MatX m(n, n);
    for (int i = 0; i < n; ++i) {
      c(i) = normal(rng);
      for (int j = 0; j < n; ++j) m(i, j) = normal(rng);
    }
    const MatX q = Eigen::HouseholderQR<MatX>(m).householderQ();
    VecX lambda(n);
    for (int i = 0; i < n; ++i) lambda(i) = std::pow(condition, double(i) / (n - 1));
    a = q * lambda.asDiagonal() * q.transpose();
    a = 0.5 * (a + a.transpose()).eval();
    e_ = VecX(n);
  }
  int dimension() const override { return int(c.size()); }
  double evaluate(const VecX& x, VecX& g) override {
    e_ = x - c;
    g.noalias() = a * e_;
    return 0.5 * e_.dot(g);
  }
  MatX a;
  VecX c;

 private:
  VecX e_;
};

// sqrt(1 + |x - c|^2), defined only inside the ball |x| < radius (NaN outside). Its curvature
// is tiny far from c, so the quasi-Newton step overshoots far out of the ball.
class PseudoHuberInBall : public Objective {
 public:
  PseudoHuberInBall(VecX centre, double radius) : c(std::move(centre)), radius_(radius) {}
  int dimension() const override { return int(c.size()); }
  double evaluate(const VecX& x, VecX& g) override {
    if (x.norm() >= radius_) {
      ++nan_evaluations;
      g.setConstant(kNaN);
      return kNaN;
    }
    const double r = std::sqrt(1.0 + (x - c).squaredNorm());
    g = (x - c) / r;
    return r;
  }
  VecX c;
  int nan_evaluations = 0;

 private:
  double radius_;
};

// Records every evaluation, to check the line search from the outside.
class Recorder : public Objective {
 public:
  explicit Recorder(Objective& inner) : inner_(inner) {}
  struct Sample {
    VecX x, g;
    double f;
  };
  int dimension() const override { return inner_.dimension(); }
  double evaluate(const VecX& x, VecX& g) override {
    const double f = inner_.evaluate(x, g);
    samples.push_back({x, g, f});
    return f;
  }
  std::vector<Sample> samples;

 private:
  Objective& inner_;
};

double cost_at(Objective& f, const VecX& x) {
  VecX g(x.size());
  return f.evaluate(x, g);
}

SolverOptions tight() {
  SolverOptions o = precise_options();
  o.gradient_tolerance = 1e-8;
  o.function_tolerance = 0.0;
  return o;
}

TEST(SolverStatus, NamesAreStable) {
  EXPECT_STREQ(to_string(SolverStatus::converged), "converged");
  EXPECT_STREQ(to_string(SolverStatus::max_iterations), "max_iterations");
  EXPECT_STREQ(to_string(SolverStatus::time_limit), "time_limit");
  EXPECT_STREQ(to_string(SolverStatus::line_search_failed), "line_search_failed");
  EXPECT_STREQ(to_string(SolverStatus::stopped), "stopped");
  EXPECT_STREQ(to_string(SolverStatus::non_finite), "non_finite");
  EXPECT_STREQ(to_string(SolverStatus::failed), "failed");
}

TEST(SolverOptions, DefaultsAreValid) {
  std::string why = "unchanged";
  EXPECT_TRUE(SolverOptions().IsValid(&why));
  EXPECT_TRUE(why.empty());
  EXPECT_TRUE(SolverOptions().IsValid(nullptr));
}

TEST(SolverOptions, EachBadValueIsRejectedWithItsName) {
  struct Case {
    const char* field;
    void (*spoil)(SolverOptions&);
  };
  const Case cases[] = {
      {"max_iterations", [](SolverOptions& o) { o.max_iterations = -1; }},
      {"time_limit", [](SolverOptions& o) { o.time_limit = 0.0; }},
      {"time_limit", [](SolverOptions& o) { o.time_limit = kNaN; }},
      {"gradient_tolerance", [](SolverOptions& o) { o.gradient_tolerance = -1e-6; }},
      {"gradient_tolerance", [](SolverOptions& o) { o.gradient_tolerance = kNaN; }},
      {"function_tolerance", [](SolverOptions& o) { o.function_tolerance = -1.0; }},
      {"function_tolerance",
       [](SolverOptions& o) { o.function_tolerance = std::numeric_limits<double>::infinity(); }},
      {"past", [](SolverOptions& o) { o.past = -2; }},
      {"memory", [](SolverOptions& o) { o.memory = 0; }},
      {"wolfe_c1", [](SolverOptions& o) { o.wolfe_c1 = 0.0; }},
      {"wolfe_c1", [](SolverOptions& o) { o.wolfe_c1 = 0.95; }},  // >= c2 = 0.9
      {"wolfe_c2", [](SolverOptions& o) { o.wolfe_c2 = 1.0; }},
      {"wolfe_c2", [](SolverOptions& o) { o.wolfe_c2 = kNaN; }},
      {"max_line_search", [](SolverOptions& o) { o.max_line_search = 0; }},
  };
  for (const Case& c : cases) {
    SolverOptions o = precise_options();
    c.spoil(o);
    std::string why;
    EXPECT_FALSE(o.IsValid(&why)) << c.field;
    EXPECT_NE(why.find(c.field), std::string::npos) << why;
  }
  // Two bad options: both reported.
  SolverOptions o = precise_options();
  o.memory = -1;
  o.max_line_search = -1;
  std::string why;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("memory"), std::string::npos) << why;
  EXPECT_NE(why.find("max_line_search"), std::string::npos) << why;
}

TEST(Lbfgs, InvalidOptionsFailWithoutTouchingX) {
  Rosenbrock f(2);
  VecX x = Rosenbrock::start(2);
  const VecX x0 = x;
  SolverOptions o = precise_options();
  o.wolfe_c2 = 2.0;
  const SolverSummary s = LbfgsSolver().solve(f, x, o);
  EXPECT_EQ(s.status, SolverStatus::failed);
  EXPECT_FALSE(s.usable());
  EXPECT_NE(s.message.find("wolfe_c2"), std::string::npos) << s.message;
  EXPECT_EQ(x, x0);
  EXPECT_EQ(f.evaluations, 0);
}

TEST(Lbfgs, WrongSizeOfXFails) {
  Rosenbrock f(4);
  VecX x = VecX::Zero(3);
  const SolverSummary s = LbfgsSolver().solve(f, x, precise_options());
  EXPECT_EQ(s.status, SolverStatus::failed);
  EXPECT_NE(s.message.find("dimension"), std::string::npos) << s.message;
}

TEST(Lbfgs, Rosenbrock2D) {
  Rosenbrock f(2);
  VecX x = Rosenbrock::start(2);
  const SolverSummary s = LbfgsSolver().solve(f, x, tight());
  ASSERT_EQ(s.status, SolverStatus::converged) << s.BriefReport();
  EXPECT_LT((x - VecX::Ones(2)).norm(), 1e-6);
  EXPECT_LT(s.final_cost, 1e-12);
  EXPECT_DOUBLE_EQ(s.initial_cost, 24.2);
  EXPECT_EQ(s.evaluations, f.evaluations);
  EXPECT_EQ(s.raw_code, static_cast<int>(SolverStatus::converged));
  EXPECT_FALSE(s.message.empty());
  EXPECT_GT(s.iterations, 0);
}

TEST(Lbfgs, Rosenbrock100D) {
  Rosenbrock f(100);
  VecX x = Rosenbrock::start(100);
  const SolverSummary s = LbfgsSolver().solve(f, x, tight());
  ASSERT_EQ(s.status, SolverStatus::converged) << s.BriefReport();
  EXPECT_LT((x - VecX::Ones(100)).lpNorm<Eigen::Infinity>(), 1e-6);
  EXPECT_EQ(cost_at(f, x), s.final_cost);
  std::printf("Rosenbrock-100: %s\n", s.BriefReport().c_str());
}

TEST(Lbfgs, DefaultOptionsConvergeOnRosenbrock100D) {
  Rosenbrock f(100);
  VecX x = Rosenbrock::start(100);
  const SolverSummary s = LbfgsSolver().solve(f, x, precise_options());
  ASSERT_EQ(s.status, SolverStatus::converged) << s.BriefReport();
  EXPECT_LT((x - VecX::Ones(100)).lpNorm<Eigen::Infinity>(), 1e-4);
  std::printf("Rosenbrock-100 (default options): %s\n", s.BriefReport().c_str());
}

TEST(Lbfgs, IllConditionedQuadratic) {
  for (unsigned seed : {1u, 2u, 3u}) {
    Quadratic f(60, 1e4, seed);
    VecX x = VecX::Zero(60);
    SolverOptions o = tight();
    o.gradient_tolerance = 1e-10;
    o.max_iterations = 5000;
    const SolverSummary s = LbfgsSolver().solve(f, x, o);
    ASSERT_EQ(s.status, SolverStatus::converged) << s.BriefReport();
    // |x - c| <= |g| / lambda_min, and lambda_min = 1.
    EXPECT_LT((x - f.c).norm(), 1e-8 * std::sqrt(60.0) * std::max(1.0, f.c.lpNorm<Eigen::Infinity>()));
  }
}

TEST(Lbfgs, CopesWithNaNOutsideABall) {
  VecX c = VecX::Constant(5, 0.5);
  PseudoHuberInBall f(c, 30.0);
  VecX x = VecX::Zero(5);
  x(0) = 20.0;
  x(1) = -15.0;
  const SolverSummary s = LbfgsSolver().solve(f, x, tight());
  ASSERT_EQ(s.status, SolverStatus::converged) << s.BriefReport();
  EXPECT_GT(f.nan_evaluations, 0) << "the test did not reach the undefined region";
  EXPECT_LT((x - c).norm(), 1e-6);
  EXPECT_TRUE(std::isfinite(s.final_cost));
}

TEST(Lbfgs, NonFiniteAtTheStart) {
  PseudoHuberInBall f(VecX::Zero(3), 1.0);
  VecX x = VecX::Constant(3, 2.0);
  const VecX x0 = x;
  const SolverSummary s = LbfgsSolver().solve(f, x, precise_options());
  EXPECT_EQ(s.status, SolverStatus::non_finite);
  EXPECT_FALSE(s.usable());
  EXPECT_EQ(s.iterations, 0);
  EXPECT_EQ(s.evaluations, 1);
  EXPECT_EQ(x, x0);
  EXPECT_FALSE(s.message.empty());
}

// Finite only at the starting point: every trial of every line search is NaN.
class FiniteOnlyAt : public Objective {
 public:
  explicit FiniteOnlyAt(VecX p) : p_(std::move(p)) {}
  int dimension() const override { return int(p_.size()); }
  double evaluate(const VecX& x, VecX& g) override {
    if (x != p_) {
      g.setConstant(kNaN);
      return kNaN;
    }
    g.setOnes();
    return 1.0;
  }

 private:
  VecX p_;
};

TEST(Lbfgs, NonFiniteEverywhereButTheStart) {
  VecX x = VecX::Constant(2, 0.3);
  const VecX x0 = x;
  FiniteOnlyAt f(x0);
  const SolverSummary s = LbfgsSolver().solve(f, x, precise_options());
  EXPECT_EQ(s.status, SolverStatus::non_finite) << s.BriefReport();
  EXPECT_EQ(x, x0);
  EXPECT_EQ(s.final_cost, 1.0);
  EXPECT_EQ(s.evaluations, 1 + SolverOptions().max_line_search);
}

TEST(Lbfgs, MaxIterationsIsHonoured) {
  Rosenbrock f(10);
  VecX x = Rosenbrock::start(10);
  SolverOptions o = tight();
  o.max_iterations = 5;
  const SolverSummary s = LbfgsSolver().solve(f, x, o);
  EXPECT_EQ(s.status, SolverStatus::max_iterations) << s.BriefReport();
  EXPECT_EQ(s.iterations, 5);
  EXPECT_TRUE(s.usable());
  EXPECT_EQ(cost_at(f, x), s.final_cost);
  EXPECT_LT(s.final_cost, s.initial_cost);
}

TEST(Lbfgs, ZeroMaxIterationsReturnsTheStart) {
  Rosenbrock f(4);
  VecX x = Rosenbrock::start(4);
  const VecX x0 = x;
  SolverOptions o = precise_options();
  o.max_iterations = 0;
  const SolverSummary s = LbfgsSolver().solve(f, x, o);
  EXPECT_EQ(s.status, SolverStatus::max_iterations);
  EXPECT_EQ(s.iterations, 0);
  EXPECT_EQ(x, x0);
  EXPECT_EQ(s.final_cost, s.initial_cost);
}

TEST(Lbfgs, StationaryStartConvergesAtOnce) {
  Rosenbrock f(4);
  VecX x = VecX::Ones(4);
  const SolverSummary s = LbfgsSolver().solve(f, x, precise_options());
  EXPECT_EQ(s.status, SolverStatus::converged);
  EXPECT_EQ(s.iterations, 0);
  EXPECT_EQ(s.evaluations, 1);
}

TEST(Lbfgs, TimeLimitIsHonoured) {
  // 2 ms per evaluation; an unlimited run would take hundreds of evaluations.
  Rosenbrock f(100, std::chrono::milliseconds(2));
  VecX x = Rosenbrock::start(100);
  SolverOptions o = precise_options();
  o.gradient_tolerance = 0.0;
  o.function_tolerance = 0.0;
  o.max_iterations = 100000;
  o.time_limit = 0.05;
  const SolverSummary s = LbfgsSolver().solve(f, x, o);
  EXPECT_EQ(s.status, SolverStatus::time_limit) << s.BriefReport();
  EXPECT_LT(s.iterations, 100);  // the converging run needs more than that; see Rosenbrock100D
  EXPECT_TRUE(s.usable());
  EXPECT_EQ(cost_at(f, x), s.final_cost);
  EXPECT_LE(s.final_cost, s.initial_cost);
}

TEST(Lbfgs, CallbackStops) {
  Rosenbrock f(10);
  VecX x = Rosenbrock::start(10);
  SolverOptions o = tight();
  std::vector<IterationInfo> seen;
  o.callback = [&seen](const IterationInfo& info) {
    seen.push_back(info);
    return info.iteration < 3;
  };
  const SolverSummary s = LbfgsSolver().solve(f, x, o);
  EXPECT_EQ(s.status, SolverStatus::stopped) << s.BriefReport();
  EXPECT_EQ(s.iterations, 3);
  ASSERT_EQ(seen.size(), 3u);
  for (int k = 0; k < 3; ++k) {
    EXPECT_EQ(seen[k].iteration, k + 1);
    EXPECT_GT(seen[k].step, 0.0);
    EXPECT_GT(seen[k].gradient_norm, 0.0);
    if (k > 0) {
      EXPECT_LT(seen[k].cost, seen[k - 1].cost);
      EXPECT_GT(seen[k].evaluations, seen[k - 1].evaluations);
    }
  }
  EXPECT_EQ(seen.back().cost, s.final_cost);
  EXPECT_EQ(cost_at(f, x), s.final_cost);
  EXPECT_LT(s.final_cost, s.initial_cost);
}

TEST(Lbfgs, BestIterateReturnedWhenTheLineSearchGivesUp) {
  // One trial per line search is rarely enough for strong Wolfe with c2 = 0.1 on Rosenbrock:
  // the run must end early, not claim convergence, and still return its best point.
  Rosenbrock f(2);
  VecX x = Rosenbrock::start(2);
  SolverOptions o = tight();
  o.wolfe_c2 = 0.1;
  o.max_line_search = 1;
  const SolverSummary s = LbfgsSolver().solve(f, x, o);
  EXPECT_EQ(s.status, SolverStatus::line_search_failed) << s.BriefReport();
  EXPECT_TRUE(s.usable());
  EXPECT_EQ(cost_at(f, x), s.final_cost);
  EXPECT_LE(s.final_cost, s.initial_cost);
  EXPECT_FALSE(s.message.empty());
}

// f = |x|^2. From x0 = (3, 0) any first step shorter than 6 lowers f, but only one near 3
// meets the curvature condition with c2 = 0.1.
class Bowl : public Objective {
 public:
  int dimension() const override { return 2; }
  double evaluate(const VecX& x, VecX& g) override {
    g = 2.0 * x;
    return x.squaredNorm();
  }
};

TEST(Lbfgs, BestIterateIncludesRejectedTrialPoints) {
  // The only line search fails after one trial that lowered f: that trial is the best point
  // seen, so it must come back even though no iteration was completed.
  Bowl f;
  VecX x(2);
  x << 3.0, 0.0;
  SolverOptions o = precise_options();
  o.wolfe_c2 = 0.1;
  o.max_line_search = 1;
  const SolverSummary s = LbfgsSolver().solve(f, x, o);
  EXPECT_EQ(s.status, SolverStatus::line_search_failed) << s.BriefReport();
  EXPECT_EQ(s.iterations, 0);
  EXPECT_EQ(s.initial_cost, 9.0);
  EXPECT_LT(s.final_cost, s.initial_cost);
  EXPECT_EQ(cost_at(f, x), s.final_cost);
}

TEST(Lbfgs, StrongWolfeHoldsAtEveryAcceptedStep) {
  for (double c2 : {0.9, 0.5, 0.1}) {
    Rosenbrock inner(20);
    Recorder f(inner);
    VecX x = Rosenbrock::start(20);
    SolverOptions o = tight();
    o.wolfe_c2 = c2;
    // The accepted point of an iteration is the last one evaluated before the callback.
    std::vector<size_t> accepted{0};
    o.callback = [&](const IterationInfo& info) {
      accepted.push_back(f.samples.size() - 1);
      EXPECT_EQ(f.samples.back().f, info.cost);
      return true;
    };
    const SolverSummary s = LbfgsSolver().solve(f, x, o);
    ASSERT_EQ(s.status, SolverStatus::converged) << s.BriefReport();
    ASSERT_EQ(int(accepted.size()), s.iterations + 1);
    for (size_t k = 0; k + 1 < accepted.size(); ++k) {
      const Recorder::Sample& a = f.samples[accepted[k]];
      const Recorder::Sample& b = f.samples[accepted[k + 1]];
      // Along the step p = x_{k+1} - x_k (the conditions do not depend on how p is scaled).
      const VecX p = b.x - a.x;
      const double slope0 = a.g.dot(p);
      ASSERT_LT(slope0, 0.0) << "iteration " << k + 1;
      EXPECT_LE(b.f, a.f + o.wolfe_c1 * slope0) << "sufficient decrease, iteration " << k + 1;
      EXPECT_LE(std::abs(b.g.dot(p)), c2 * std::abs(slope0)) << "curvature, iteration " << k + 1;
    }
  }
}

TEST(Lbfgs, IterationsDoNotAllocate) {
#ifndef OMNITRAJ_COUNTS_MALLOC
  GTEST_SKIP() << "allocation counting needs glibc and no sanitizer";
#endif
  {  // the counter sees Eigen's allocations
    const long before = g_mallocs.load();
    VecX probe = VecX::Random(64);
    EXPECT_GT(g_mallocs.load(), before);
    EXPECT_TRUE(probe.allFinite());
  }
  Rosenbrock f(50);
  VecX x = Rosenbrock::start(50);
  SolverOptions o = tight();
  std::vector<long> count;
  count.reserve(10000);
  o.callback = [&count](const IterationInfo&) {
    count.push_back(g_mallocs.load());
    return true;
  };
  const SolverSummary s = LbfgsSolver().solve(f, x, o);
  ASSERT_EQ(s.status, SolverStatus::converged);
  ASSERT_GT(count.size(), 10u);
  EXPECT_EQ(count.back(), count.front());
}

TEST(Lbfgs, BriefReportNamesTheOutcome) {
  Rosenbrock f(2);
  VecX x = Rosenbrock::start(2);
  const SolverSummary s = LbfgsSolver().solve(f, x, precise_options());
  const std::string r = s.BriefReport();
  EXPECT_NE(r.find("converged"), std::string::npos) << r;
  EXPECT_NE(r.find(std::to_string(s.iterations) + " iterations"), std::string::npos) << r;
  EXPECT_NE(r.find(s.message), std::string::npos) << r;
}

TEST(SolverRegistry, CreatesLbfgsAndListsKnownNamesForUnknownOnes) {
  SolverRegistry registry("solver");
  register_builtin_solvers(registry);
  ASSERT_TRUE(registry.contains("lbfgs"));
  auto solver = registry.create("lbfgs");
  ASSERT_TRUE(solver);
  EXPECT_EQ(solver->name(), "lbfgs");
  for (const auto& e : registry.entries()) EXPECT_FALSE(e.description.empty()) << e.name;

  try {
    registry.create("no_such_solver");
    FAIL() << "expected UnknownNameError";
  } catch (const UnknownNameError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("no_such_solver"), std::string::npos) << what;
    EXPECT_NE(what.find("lbfgs"), std::string::npos) << what;
  }
  // Registering twice is an error, not a silent replacement.
  EXPECT_THROW(register_builtin_solvers(registry), std::runtime_error);

  // The created solver works.
  Rosenbrock f(2);
  VecX x = Rosenbrock::start(2);
  EXPECT_EQ(solver->solve(f, x, precise_options()).status, SolverStatus::converged);
}

// What one call to solvers() registers, every later call and every thread sees (a registry
// made per call or per thread would lose plugins' and built-ins' entries).
TEST(SolverRegistry, ProcessWideRegistryKeepsItsEntriesAcrossCallsAndThreads) {
  EXPECT_EQ(solvers().kind(), "solver");
  if (!solvers().contains("lbfgs")) register_builtin_solvers(solvers());
  ASSERT_TRUE(solvers().contains("lbfgs"));
  // The entries persist: registering them again is refused.
  EXPECT_THROW(register_builtin_solvers(solvers()), std::runtime_error);
  bool seen_in_thread = false;
  std::string created;
  std::thread other([&] {
    seen_in_thread = solvers().contains("lbfgs");
    if (seen_in_thread) created = solvers().create("lbfgs")->name();
  });
  other.join();
  EXPECT_TRUE(seen_in_thread);
  EXPECT_EQ(created, "lbfgs");
}

}  // namespace
}  // namespace omnitraj
