// The interface's two passes (AttitudeMap::forward, backward) from a map's own pieces, so
// that each map writes only its mathematics. P provides
//   P::Second                          its second-order intermediates (trivially destructible),
//   P::forward2(jet, Second&, out)     the second order, keeping the intermediates,
//   P::backward2(Second, jet, adjoint, out)  its adjoint from them (ADDS into out),
//   P::forward3(jet, out), P::backward3(jet, adjoint, out)  the third order, which recomputes
//                                      in the reverse pass (the terms that read it are few).
#pragma once

#include "attitude/attitude_map.hpp"

namespace omnitraj {

template <class P>
void forward_passes(const SigmaJet& jet, AttitudeOrder order, AttitudeState& out,
                    AttitudeCache* cache) {
  if (order == AttitudeOrder::third) return P::forward3(jet, out);
  typename P::Second fw;
  P::forward2(jet, fw, out);
  if (cache) cache->put(fw);
}

template <class P>
void backward_passes(const SigmaJet& jet, AttitudeOrder order, const AttitudeAdjoint& adjoint,
                     const AttitudeCache* cache, SigmaJet& out) {
  if (order == AttitudeOrder::third) return P::backward3(jet, adjoint, out);
  if (cache) return P::backward2(cache->get<typename P::Second>(), jet, adjoint, out);
  typename P::Second fw;
  AttitudeState unused;
  P::forward2(jet, fw, unused);
  P::backward2(fw, jet, adjoint, out);
}

}  // namespace omnitraj
