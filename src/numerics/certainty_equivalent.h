// The certainty-equivalent control solve over many tasks (SPEC §8): the least-squares
// counterpart of the parametric LM step [T 48, 52].
//
// Given, for tasks k ∈ S, the regressor Φ_k (Na) and a local affine model of the plant
// Y ≈ Ĝ_k U + Ẑ_k, it finds the weights K (NU × Na) of U = KΦ that minimize
//   Σ_k ‖Ẑ_k + Ĝ_k K Φ_k‖² + ρ‖KΦ_k‖² + μ‖(K − K_old)Φ_k‖² + ε‖K − K_old‖²_F.
// μ bounds the step as in [T 48]; the small ridge ε makes the problem definite while the
// tasks seen do not span the network. With vec() column-major, vec(KΦ) = (Φᵀ ⊗ I)vec(K),
// the normal equations are (NU·Na unknowns, symmetric positive definite):
//   [Σ_k Φ_kΦ_kᵀ ⊗ (Ĝ_kᵀĜ_k + (ρ+μ)I) + εI] vec(K)
//       = vec(μ K_old ΣΦ_kΦ_kᵀ − Σ_k Ĝ_kᵀẐ_k Φ_kᵀ + ε K_old),
// solved here for the change K − K_old (the same system, its right side the negative
// gradient of the cost at K_old), which keeps the round-off proportional to the gradient.
// Only Ĝ_kᵀĜ_k and Ĝ_kᵀẐ_k enter, so a task is added as those. The block (j, l) of the
// matrix, Σ_k φ_kj φ_kl H_k, is assembled for all j ≤ l at once as one matrix product
// [H_1 … H_S] · W, W_k,(jl) = φ_kj φ_kl, then factored by Cholesky.
//
// For |S| = 1 and ε → 0 the minimizer's change at that task, (K − K_old)Φ, is the
// papers' step s of [T 52]. The offline floor (learners/best_fit.h) uses the same solve
// as its Gauss–Newton step, with Ĝ from finite differences.
#pragma once

#include <Eigen/Cholesky>
#include <Eigen/Core>

namespace taskff {

struct CertaintyEquivalentOptions {
  double rho = 1e-6;    // ρ: weight of ‖U‖² in the task cost [T 91]
  double mu = 1e-5;     // μ: step bound, weight of ‖(K − K_old)Φ_k‖²
  double ridge = 1e-9;  // ε: weight of ‖K − K_old‖²_F, makes the system definite
  bool IsValid(std::string* why) const;
};

class CertaintyEquivalentSolver {
 public:
  /// Sizes NU, Na; room for `capacity` tasks before the first reallocation.
  CertaintyEquivalentSolver(int nu, int na, int capacity = 64);

  void Clear() { size_ = 0; }
  int size() const { return size_; }
  /// Adds task k: Φ_k (Na), Ĝ_k (NY × NU), Ẑ_k (NY).
  void Add(const Eigen::Ref<const Eigen::VectorXd>& phi, const Eigen::Ref<const Eigen::MatrixXd>& g,
           const Eigen::Ref<const Eigen::VectorXd>& z);

  /// Solves the normal equations above into *k (NU × Na; may alias k_old).
  /// Returns false (and leaves *k unchanged) if the set is empty or the factorization
  /// fails. Throws std::invalid_argument on bad options.
  bool Solve(const CertaintyEquivalentOptions& options,
             const Eigen::Ref<const Eigen::MatrixXd>& k_old, Eigen::MatrixXd* k);

  /// The model cost Σ_k ‖Ẑ_k + Ĝ_k KΦ_k‖² + ρ‖KΦ_k‖², from the stored terms and the
  /// stored Σ‖Ẑ_k‖².
  double ModelCost(const Eigen::Ref<const Eigen::MatrixXd>& k, double rho) const;

 private:
  void Grow();
  void Assemble(const CertaintyEquivalentOptions& options,
                const Eigen::Ref<const Eigen::MatrixXd>& k_old);

  int nu_, na_, size_ = 0;
  Eigen::MatrixXd phi_;  // Na × capacity, column k = Φ_k
  Eigen::MatrixXd gtg_;  // NU² × capacity, column k = vec(Ĝ_kᵀĜ_k)
  Eigen::MatrixXd gtz_;  // NU × capacity, column k = Ĝ_kᵀẐ_k
  Eigen::VectorXd ztz_;  // capacity, ‖Ẑ_k‖²
  // Workspace.
  Eigen::MatrixXd w_;       // capacity × Na(Na+1)/2
  Eigen::MatrixXd blocks_;  // NU² × Na(Na+1)/2
  Eigen::MatrixXd a_;       // NU·Na × NU·Na
  Eigen::VectorXd b_;       // NU·Na
  Eigen::LLT<Eigen::MatrixXd> llt_;
};

}  // namespace taskff
