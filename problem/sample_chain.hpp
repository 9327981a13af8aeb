// The one per-sample step between the sampled derivatives of z = [p; sigma] and the state a
// term sees, and back: the penalty objective, the constrained form and Trajectory all use it,
// so the attitude's branches (none, the second order with its cache, the third) live here.
#pragma once

#include "attitude/attitude_map.hpp"
#include "penalties/penalty.hpp"
#include "problem/piece_sampler.hpp"

namespace omnitraj {

// z^(k) at one sample for k = 0 .. 3, each 6 values (position, then sigma). z[3] may be null
// where nothing reads the third derivative (st.j then keeps its value).
using SampleRows = const double* [4];

// z -> st.p, st.v, st.a (st.j when z[3] is there); returns the jet of sigma (ddds zero
// without z[3]).
SigmaJet assemble_state(const SampleRows& z, SampleState& st);
// The attitude at the jet and `order`: st.q, R, omega, omega_dot (and omega_ddot at the third
// order), the cache as in AttitudeMap::forward.
void assemble_attitude(const AttitudeMap& map, const SigmaJet& jet, AttitudeOrder order,
                       AttitudeCache* cache, SampleState& st);

// A term's gradient at the sample -> dL/dz^(k), k = 0 .. 3, into gz: the parts on p .. j, and,
// with a map, the attitude's pulled back through it at `jet` (skipped where the attitude's
// adjoint is zero: the pull-back is linear). gz's sigma parts are zero otherwise.
void pull_back_state(const StateGradient& grad, const AttitudeMap* map, const SigmaJet& jet,
                     AttitudeOrder order, const AttitudeCache* cache, PieceSampler::Row6* gz);

}  // namespace omnitraj
