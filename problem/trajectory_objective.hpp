// The objective of the paper's problem (its Eq. 13) as a function of the decision vector, with
// the whole chain rule: x -> (q, T) -> c (MINCO) -> sampled states -> terms, and back.
// Terms see states only; the attitude map owns R(sigma) and its derivatives; this file owns
// every chain rule into coefficients and durations.
#pragma once

#include <array>
#include <vector>

#include "core/cache_line.hpp"
#include "math/minco.hpp"
#include "problem/piece_pool.hpp"
#include "problem/piece_sampler.hpp"
#include "problem/problem_model.hpp"
#include "solvers/solver.hpp"

namespace omnitraj {

struct CostParts {
  double total = 0.0;
  double energy = 0.0;        // int |z^(s)|^2
  double time = 0.0;          // time_weight * sum T
  double regulariser = 0.0;   // keeps |xi| near 1 (no effect on the trajectory)
  std::vector<double> terms;  // weight * integral, one per ProblemModel::terms entry
};

class TrajectoryObjective final : public Objective {
 public:
  explicit TrajectoryObjective(const ProblemModel& model);

  int dimension() const override { return model_.layout.dimension; }
  double evaluate(const VecX& x, VecX& g) override;

  // x -> joint points ((M-1) x 6) and durations (M).
  void decode(const VecX& x, Minco::RowMat& points, VecX& durations) const;
  // Builds the trajectory coefficients for x (no gradient).
  const Minco& trajectory_of(const VecX& x);

  const CostParts& parts() const { return data_.parts; }  // of the last evaluate()
  // How many samples of the last evaluate() skipped the attitude map because every term that
  // reads it was shown inactive there (AttitudeMap::angular_speed_bound,
  // Penalty::inactive_for_any_attitude). 0 when no term reads the attitude.
  std::size_t samples_without_attitude() const;

  // Per-(term, piece) factors on the terms' weights, for the feasibility loop
  // (planner/feasibility.hpp) to press harder where the dense check fails. All exactly 1.0
  // unless set, so that the objective is then bit-identical to the unweighted one.
  // multiplier(k, i): term k (ProblemModel::terms order), piece i.
  double multiplier(std::size_t term, int piece) const {
    return carry_.multipliers[term * static_cast<std::size_t>(model_.layout.pieces) + piece];
  }
  void set_multiplier(std::size_t term, int piece, double factor);  // > 0, finite
  void reset_multipliers();

  // Per-piece sample counts, for the feasibility loop to look between the samples where the
  // dense check finds a violation that they miss: piece i is sampled at
  // samples_per_piece * 2^level intervals, level in [0, max_refinement()]. Every sampler is
  // made at construction, so evaluate() allocates nothing; with every level 0 the objective is
  // bit-identical to the unrefined one.
  static constexpr int kMaxRefinement = 3;  // 8 times the samples
  int max_refinement() const { return fixed_.max_level; }
  int refinement(int piece) const { return carry_.levels[static_cast<std::size_t>(piece)]; }
  int samples_of(int piece) const {  // the piece's kappa
    return model_.spec.settings.samples_per_piece << refinement(piece);
  }
  void set_refinement(int piece, int level);  // level in [0, max_refinement()]
  void reset_refinement();
  const ProblemModel& model() const { return model_; }

 private:
  // Every piece's energy and terms with their gradients, in parallel blocks of pieces.
  void add_pieces();
  void add_penalties(int begin, int end, int worker);
  struct Scratch;
  double add_sample(int piece, int sample, int kappa, Scratch& scratch);
  bool attitude_here(const SigmaJet& jet, Scratch& scratch);

  // The objective in three parts (after Crocoddyl's split of a model from its data): what is
  // fixed at construction, what one evaluation writes, and what carries from one evaluation to
  // the next.
  const ProblemModel& model_;
  // Fixed: what follows from every term, enabled or not (Planner::set_enabled remakes the
  // objective when that changes).
  struct Fixed {
    int deriv = 2;  // highest state derivative a term reads (3 when one reads jerk)
    int max_level = 0;  // the refinement levels made: samples_per_piece << level <= 1024
    std::vector<bool> term_reads_attitude;  // per term
  } fixed_;
  // Per thread (PiecePool worker index): the sampler and the per-sample state, on cache lines
  // of its own (core/cache_line.hpp).
  struct alignas(kCacheLine) Scratch {
    SampleState state;
    StateGradient grad;
    AttitudeCache cache;
    bool needs_attitude = false;  // an enabled term reads the attitude (set per block)
    AttitudeOrder order = AttitudeOrder::second;  // how far the map goes for them
    std::size_t without_attitude = 0;  // samples of the last evaluate() that skipped it
    // Per term (the first kCounted): samples where it stopped the culling.
    static constexpr std::size_t kCounted = 32;
    std::array<std::size_t, kCounted> refused;
    LineVector<double> terms;  // the piece's integral of each term, while it is sampled
    // One sampler per refinement level (samples_per_piece << level intervals); `sampler`
    // points at the one of the piece being sampled.
    std::array<PieceSampler, kMaxRefinement + 1> samplers;
    PieceSampler* sampler = nullptr;
  };
  // Written by each evaluation: MINCO's state, the gradients on the way back, the pieces' sums
  // and the threads' scratch.
  struct Data {
    Minco minco;
    Minco::RowMat points, gc, gq;
    VecX T, gT;
    CostParts parts;
    std::vector<double> piece_terms;  // pieces x terms
    VecX piece_energy;
    std::vector<double> joint_regulariser;  // per joint, summed in joint order
    VecX start;  // start time of each piece
    std::vector<Scratch> scratch;
  } data_;
  // Carried between evaluations: the feasibility loop's factors, and the culling's statistics
  // (they order its tests and change no result).
  struct Carry {
    std::vector<double> multipliers;     // terms x pieces, row-major by term
    std::vector<int> levels;             // per piece: its refinement level
    std::vector<std::size_t> culling;    // the terms that read the attitude, in culling order
    std::vector<std::size_t> refused;    // per term, summed over the threads
  } carry_;
  void order_culling_tests();
  // settings.threads: the pieces' energy and terms and the durations' and joints' gradients
  // are evaluated in parallel blocks (piece_pool.hpp), each piece's integrals kept apart and
  // summed in piece order. MINCO's factorisation and solves stay on the calling thread.
  PiecePool pool_;
  PiecePool::Balance balance_;  // the pieces' partition follows their measured cost
};

}  // namespace omnitraj
