#include "penalties/corridor.hpp"

#include <algorithm>
#include <cstring>
#include <limits>

namespace omnitraj {

CorridorPenalty::CorridorPenalty(const PenaltyContext& ctx)
    : shape_(ctx.vehicle.shape), given_(ctx.corridor), shrunk_(ctx.shrunk) {
  Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  for (const auto& v : shape_) {
    radius_ = std::max(radius_, v.norm());
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
  if (shape_.empty()) lo = hi = Vec3::Zero();
  box_centre_ = 0.5 * (lo + hi);
  box_half_ = 0.5 * (hi - lo);
  plane_begin_.push_back(0);
  for (const ConvexPolytope& P : shrunk_) {
    const auto add = [&](double x, double y, double z, double d) {
      nx_.push_back(x), ny_.push_back(y), nz_.push_back(z), d_.push_back(d);
    };
    for (int k = 0; k < P.size(); ++k)
      add(P.normals(k, 0), P.normals(k, 1), P.normals(k, 2), P.offsets[k]);
    if (P.size() % 2 != 0) add(0.0, 0.0, 0.0, std::numeric_limits<double>::infinity());
    plane_begin_.push_back(d_.size());
  }
}

namespace {

// Two doubles per operation (GCC and Clang vector extensions: SSE2 on x86-64, NEON on
// AArch64). Every lane's arithmetic is the scalar one, so the bits are those of one plane
// at a time.
typedef double Pair __attribute__((vector_size(16)));
typedef long long PairBits __attribute__((vector_size(16)));

Pair load(const double* p) {
  Pair v;
  std::memcpy(&v, p, sizeof v);
  return v;
}

Pair both(double x) { return Pair{x, x}; }

Pair abs(Pair x) {
  const PairBits magnitude = {0x7fffffffffffffffLL, 0x7fffffffffffffffLL};
  return reinterpret_cast<Pair>(reinterpret_cast<PairBits>(x) & magnitude);
}

// n . p - d for two planes, summed as Vec3::dot sums.
Pair bases(Pair nx, Pair ny, Pair nz, Pair d, Pair px, Pair py, Pair pz) {
  return ((nx * px + ny * py) + nz * pz) - d;
}

}  // namespace

// Plane k (an index into nx_ ..) at n . p - d = base, with m = R^T n: every vertex beyond it,
// added to f in place (one sum over all planes and vertices, in their order).
void CorridorPenalty::vertices(std::size_t k, double base, const Vec3& m, double scale,
                               StateGradient& grad, double& f) const {
  const Vec3 n(nx_[k], ny_[k], nz_[k]);
  for (const Vec3& v : shape_) {
    const double g = base + m.dot(v);
    if (g <= 0.0) continue;
    const double w = scale * 3.0 * g * g;
    grad.p += w * n;
    grad.R.noalias() += w * n * v.transpose();
    f += g * g * g;
  }
}

// Two planes at a time: which the body can reach (its circumradius), and of those which its
// bounding box reaches in the body frame (a flat body passes most planes parallel to its
// broad side); the vertex loop for the rest. The sums are formed as Vec3::dot and R^T n
// form them.
double CorridorPenalty::evaluate(const SampleState& s, double scale, StateGradient& grad) const {
  const std::size_t begin = plane_begin_[s.polytope], end = plane_begin_[s.polytope + 1];
  const Pair px = both(s.p.x()), py = both(s.p.y()), pz = both(s.p.z()), r = both(radius_);
  // Broadcast once here: vertices() writes through grad, which the compiler cannot tell apart
  // from s.R or this term's members, so it would reload and broadcast them for every pair.
  const Mat3& R = s.R;
  const Pair r00 = both(R(0, 0)), r10 = both(R(1, 0)), r20 = both(R(2, 0));
  const Pair r01 = both(R(0, 1)), r11 = both(R(1, 1)), r21 = both(R(2, 1));
  const Pair r02 = both(R(0, 2)), r12 = both(R(1, 2)), r22 = both(R(2, 2));
  const Pair cx = both(box_centre_.x()), cy = both(box_centre_.y()), cz = both(box_centre_.z());
  const Pair hx = both(box_half_.x()), hy = both(box_half_.y()), hz = both(box_half_.z());
  const double *nxs = nx_.data(), *nys = ny_.data(), *nzs = nz_.data(), *ds = d_.data();
  double f = 0.0;
  for (std::size_t k = begin; k < end; k += 2) {
    const Pair nx = load(nxs + k), ny = load(nys + k), nz = load(nzs + k);
    const Pair base = bases(nx, ny, nz, load(ds + k), px, py, pz);
    const auto far = base + r <= 0.0;  // no vertex can reach the plane (lane: all bits set)
    if (far[0] && far[1]) continue;
    // m = R^T n, so that n . (R v) = m . v.
    const Pair mx = (r00 * nx + r10 * ny) + r20 * nz;
    const Pair my = (r01 * nx + r11 * ny) + r21 * nz;
    const Pair mz = (r02 * nx + r12 * ny) + r22 * nz;
    const Pair centre = (mx * cx + my * cy) + mz * cz;
    const Pair spread = (abs(mx) * hx + abs(my) * hy) + abs(mz) * hz;
    const auto inside = (base + centre) + spread <= 0.0;
    for (int l = 0; l < 2; ++l)
      if (!far[l] && !inside[l])
        vertices(k + l, base[l], Vec3(mx[l], my[l], mz[l]), scale, grad, f);
  }
  return f;
}

bool CorridorPenalty::inactive_for_any_attitude(const SampleState& s,
                                                const AttitudeBounds& /*bounds*/) const {
  // The test evaluate() makes per plane before its box test, for all planes at once.
  const std::size_t begin = plane_begin_[s.polytope], end = plane_begin_[s.polytope + 1];
  const Pair px = both(s.p.x()), py = both(s.p.y()), pz = both(s.p.z()), r = both(radius_);
  for (std::size_t k = begin; k < end; k += 2) {
    const auto near =
        bases(load(&nx_[k]), load(&ny_[k]), load(&nz_[k]), load(&d_[k]), px, py, pz) + r > 0.0;
    if (near[0] || near[1]) return false;
  }
  return true;
}

int CorridorPenalty::residual_count(int polytope) const {
  return shrunk_[polytope].size() * static_cast<int>(shape_.size());
}

void CorridorPenalty::residuals(const SampleState& s, double* r, StateGradient* rows) const {
  const ConvexPolytope& P = shrunk_[s.polytope];
  int idx = 0;
  for (int k = 0; k < P.size(); ++k) {
    const Vec3 n = P.normals.row(k).transpose();
    const double base = n.dot(s.p) - P.offsets[k];
    const Vec3 m = s.R.transpose() * n;
    for (const Vec3& v : shape_) {
      r[idx] = base + m.dot(v);
      if (rows) {
        rows[idx].p += n;
        rows[idx].R.noalias() += n * v.transpose();
      }
      ++idx;
    }
  }
}

double CorridorPenalty::violation(const SampleState& s) const {
  return given_[s.polytope].signed_distance(shape_, s.p, s.R);
}

}  // namespace omnitraj
