// The independent check's own numerics (verify/independent_check.hpp): the derivative stencil
// it compares the written derivatives with is exact for quartics at any spacing, at the ends
// too, and its error falls as h^4 (a 3-point stencil's falls as h^2 and falsely rejected a
// 0.2 s first piece; tests/suite_verified_test.cpp).
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "verify/independent_check.hpp"

namespace omnitraj::testing {
namespace {

using namespace independent_detail;

double at(const std::vector<double>& c, double t) {  // polynomial, ascending coefficients
  double v = 0.0;
  for (std::size_t i = c.size(); i-- > 0;) v = v * t + c[i];
  return v;
}

TEST(IndependentStencil, ExactForQuarticsAtUnevenSpacingAndAtTheEnds) {
  const std::vector<double> c = {0.3, -1.2, 2.5, 0.7, -4.0};  // degree 4
  const std::vector<double> dc = {-1.2, 5.0, 2.1, -16.0};
  // Even samples, then a short last interval, as the trajectory writer makes them.
  std::vector<double> t;
  for (int k = 0; k <= 10; ++k) t.push_back(0.01 * k);
  t.push_back(0.1037);
  for (int k = 0; k < static_cast<int>(t.size()); ++k) {
    const Stencil st = derivative_stencil(t, k);
    const double d = derivative<double>(st, [&](int i) { return at(c, t[i]); });
    EXPECT_NEAR(d, at(dc, t[k]), 1e-9) << "sample " << k;
  }
  // Fewer samples than five: the stencil uses them all.
  const std::vector<double> three = {0.0, 0.01, 0.02};
  const Stencil st = derivative_stencil(three, 1);
  EXPECT_EQ(st.size, 3);
  EXPECT_NEAR(derivative<double>(st, [&](int i) { return three[i] * three[i]; }), 0.02, 1e-12);
}

TEST(IndependentStencil, ANearlyRepeatedLastSampleIsSkipped) {
  // The writer's last interval can be as short as 1e-11 s: with both near-equal samples as
  // nodes the weights would be ~1e9 and the estimate noise.
  std::vector<double> t;
  for (int k = 0; k <= 20; ++k) t.push_back(0.01 * k);
  t.push_back(0.2 + 1e-11);
  const int n = static_cast<int>(t.size());
  for (int k : {n - 1, n - 2, n - 3}) {
    const Stencil st = derivative_stencil(t, k);
    EXPECT_EQ(st.size, 5);
    for (int j = 0; j < st.size; ++j)
      EXPECT_LT(std::abs(st.w[j]), 1e3) << "sample " << k << ", node " << st.node[j];
    const double d = derivative<double>(st, [&](int i) { return std::exp(3 * t[i]); });
    EXPECT_NEAR(d, 3 * std::exp(3 * t[k]), 1e-6) << "sample " << k;
  }
}

TEST(IndependentStencil, ErrorFallsAsTheFourthPower) {
  // f = exp(3t): every derivative is nonzero.
  double previous = 0.0;
  for (double h : {0.02, 0.01, 0.005}) {
    std::vector<double> t;
    for (int k = 0; k <= 8; ++k) t.push_back(h * k);
    const Stencil st = derivative_stencil(t, 4);
    const double err =
        std::abs(derivative<double>(st, [&](int i) { return std::exp(3 * t[i]); }) -
                 3 * std::exp(3 * t[4]));
    if (previous > 0.0) {  // halving h: 16 for fourth order (a 3-point stencil: 4)
      EXPECT_GT(previous / err, 13.0) << "h = " << h;
      EXPECT_LT(previous / err, 20.0) << "h = " << h;
    }
    previous = err;
  }
}

}  // namespace
}  // namespace omnitraj::testing
