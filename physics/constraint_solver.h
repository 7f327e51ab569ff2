// The constraint solvers plugged into the physics' Bullet world (physics-internal: this header
// includes Bullet).
//
// Both solve the same mixed LCP that Bullet's btMLCPSolver sets up each step: A x = b + w with
// A = J M^-1 J^T (+ the world's CFM / dt on the diagonal), x within [lo, hi], one row per
// constraint row that btSequentialImpulseConstraintSolver built (the same rows, the same
// right-hand sides, the same bounds and friction dependencies). They differ only in how the
// work is organised:
// - kMlcp: btMLCPSolver's dense A, rebuilt every step, and Bullet's Dantzig on all rows
//   (EqualityAwareDantzigSolver below);
// - kStructured: StructuredMlcpSolver, which uses the sparsity of A (row i and row j couple
//   only where they act on a common body).
#ifndef DELTABENCH_PHYSICS_CONSTRAINT_SOLVER_H_
#define DELTABENCH_PHYSICS_CONSTRAINT_SOLVER_H_

#include <BulletDynamics/MLCPSolvers/btDantzigSolver.h>
#include <BulletDynamics/MLCPSolvers/btMLCPSolver.h>

#include <Eigen/Dense>
#include <Eigen/SparseCholesky>
#include <memory>
#include <optional>
#include <vector>

#include "physics/vehicle_config.h"

namespace deltabench::physics {

// a constraint impulse this large [N s] means a solve went wrong (as in btDantzigSolver)
inline constexpr double kMaxConstraintImpulse = 1000.0;
// one-sided rows (contacts, joint stops) and friction rows get their diagonal raised by this
// relative amount (constraint-force mixing on those rows only), see EqualityAwareDantzigSolver
inline constexpr double kBoundedRowRegularisation = 1e-6;

// Bullet's Dantzig solver, fed so that it can factor the equality rows at once.
//
// btDantzigLCP moves rows with lo = -BT_INFINITY, hi = +BT_INFINITY to the front and solves
// them by one LDL^T factorisation; only the bounded rows (motors, limits, contacts) are
// pivoted. btMLCPSolver marks unbounded rows with +-SIMD_INFINITY (DBL_MAX) instead, so
// the stock btDantzigSolver pivots every row (O(n) pivots of O(n^2)). This wrapper maps the
// bounds and is otherwise the same algorithm; a failed or non-finite solve returns false,
// and btMLCPSolver then falls back to its iterative solver (counted).
//
// One-sided rows (contacts, joint stops) and friction rows get their diagonal raised by a
// relative 1e-6 (constraint-force mixing on those rows only): redundant contacts, e.g. a
// box flat on the ground with four contact points, otherwise made the factorisation
// singular and the solve fell back to the iterative solver hundreds of times per second
// of ground contact. Equality rows (ball joints, hinges, fixed joints) and the
// torque-limited servo motors stay exact.
class EqualityAwareDantzigSolver : public btMLCPSolverInterface {
 public:
  bool solveMLCP(const btMatrixXu& A, const btVectorXu& b, btVectorXu& x, const btVectorXu& lo,
                 const btVectorXu& hi, const btAlignedObjectArray<int>& limitDependency,
                 int numIterations, bool useSparsity) override;

 private:
  std::vector<btScalar> a_, b_, x_, w_, lo_, hi_;
  std::vector<int> dependencies_;
  btDantzigScratchMemory scratch_;
};

// The same mixed LCP as btMLCPSolver + EqualityAwareDantzigSolver, solved by its structure.
//
// Per constraint set (the rows' bodies, which rows are equalities, the friction
// dependencies; a cheap signature of the row list is compared every step, so an attach, a
// release, a joint reaching its stop or a contact appearing rebuilds it): the sparsity
// pattern of A, an elimination order for the equality rows, the list of products that
// assemble each nonzero, all storage. Per step: A's nonzeros assembled into that storage
// (no allocation), the equality block A_EE factored with the fixed order, and, only when
// bounded rows (motors, stops, contacts) are present, the LCP of their Schur complement
// S = A_BB - A_BE A_EE^-1 A_EB solved with Bullet's Dantzig (the same bounds, friction
// dependencies and regularisation), then the equality impulses back-substituted. This is
// the solution of the same LCP as the dense Dantzig finds (which also factors the
// equality rows first and pivots only the bounded ones), up to rounding.
class StructuredMlcpSolver : public btMLCPSolver {
 public:
  explicit StructuredMlcpSolver(SolverFactor factor);

  // constraint sets seen (pattern and order builds)
  [[nodiscard]] long pattern_builds() const { return pattern_builds_; }
  // rows in the last solve: all, and the bounded ones
  [[nodiscard]] int rows() const { return n_; }
  [[nodiscard]] int bounded_rows() const { return static_cast<int>(bounded_.size()); }

  // A test hook: every step also builds the dense matrix as btMLCPSolver does and solves it
  // with EqualityAwareDantzigSolver (the solver before), recording how far the impulses
  // are apart (N s) and the largest impulse.
  struct CrossCheckResult {
    bool on{false};
    long steps{0};
    long failures{0};  // steps the dense solve failed on
    double difference{0.0};
    double largest{0.0};
    explicit operator bool() const { return on; }
  };
  void EnableCrossCheck(bool on) { cross_check_.on = on; }
  [[nodiscard]] const CrossCheckResult& cross_check() const { return cross_check_; }

 protected:
  void createMLCPFast(const btContactSolverInfo& info) override;
  bool solveMLCP(const btContactSolverInfo& info) override;

 private:
  // one nonzero of A: dst = sum over terms [t0, t1) of J_u . (M^-1 J^T)_v, plus shift (the
  // world's CFM / dt on the diagonal)
  struct Entry {
    double* dst;
    int t0;
    int t1;
    double shift;
  };
  // an entry of one term
  struct SingleEntry {
    double* dst;
    int u;
    int v;
    double shift;
  };
  // a product of row sides: u, v index 6-vectors in jac_ / jac_minv_ (2 per row: A, B)
  struct Term {
    int u;
    int v;
  };

  [[nodiscard]] bool SameSet();
  [[nodiscard]] bool Touch(int i, int j) const;
  void Rebuild(const btContactSolverInfo& info);
  void EliminationOrder();
  bool Factor();
  void SolveEquality(const Eigen::VectorXd& rhs, Eigen::VectorXd* x) const;
  void SolveEquality(const Eigen::MatrixXd& rhs, Eigen::MatrixXd* x) const;
  void CrossCheck();
  void BlockPattern();
  bool BlockFactor();
  void BlockSolve(double* x) const;

  SolverFactor factor_;
  CrossCheckResult cross_check_;
  long pattern_builds_{0};
  int n_{0};

  // the row list's signature: per row its bodies' solver ids (-1: none), whether it is an
  // equality row, its friction dependency; plus the constraint blocks' sizes
  std::vector<int> signature_;
  std::vector<int> candidate_;

  std::vector<int> body_a_, body_b_;   // per row: solver body id, -1 where it has none
  std::vector<int> equality_;          // equality rows, in elimination order
  std::vector<int> bounded_;           // bounded rows, in row order
  std::vector<int> bounded_position_;  // per row: its index in bounded_, or -1
  std::vector<int> block_of_row_;      // per row: its constraint block
  std::vector<int> block_rows_;        // per block: its rows

  std::vector<Entry> entries_;  // of none or several terms
  std::vector<SingleEntry> single_;
  std::vector<Term> terms_;
  std::vector<double> jac_;       // per row and side: 6 entries of J
  std::vector<double> jac_minv_;  // per row and side: 6 entries of M^-1 J^T

  // A_EE: sparse upper triangle in elimination order, or dense (lower triangle used)
  Eigen::SparseMatrix<double> a_ee_sparse_;
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>, Eigen::Upper, Eigen::NaturalOrdering<int>>
      ldlt_;
  Eigen::MatrixXd a_ee_dense_;
  std::optional<Eigen::LLT<Eigen::MatrixXd>> llt_;  // dense: made by Rebuild
  // kBlock: the factor in place of a copy of a_ee_dense_ (unit L below the diagonal, D on
  // it); the supernodes: runs of columns [k0, k1) with the same rows below k1 (rows p0 .. p1
  // of pattern_rows_, ascending)
  struct Supernode {
    int k0;
    int k1;
    int p0;
    int p1;
  };
  Eigen::MatrixXd factor_ld_;
  std::vector<Supernode> supernodes_;
  std::vector<int> pattern_rows_;
  std::vector<double> gather_;  // a supernode's L and D L below it during the update
  std::vector<double*> fill_;   // entries of the factor outside A_EE's pattern
  Eigen::MatrixXd a_eb_;        // A_EB (equality rows in elimination order x bounded rows)
  Eigen::MatrixXd a_bb_;
  Eigen::MatrixXd y_;  // A_EE^-1 A_EB
  Eigen::MatrixXd schur_;
  Eigen::VectorXd rhs_e_, x_e_, rhs_b_;
  // the bounded rows' LCP for btSolveDantzigLCP
  std::vector<btScalar> lcp_a_, lcp_b_, lcp_x_, lcp_w_, lcp_lo_, lcp_hi_;
  std::vector<int> lcp_findex_;
  btDantzigScratchMemory scratch_;
};

// a new solver of the kind `world` selects (kMlcp: btMLCPSolver over `dantzig`, which must
// outlive it)
std::unique_ptr<btMLCPSolver> MakeConstraintSolver(const WorldConfig& world,
                                                   btMLCPSolverInterface* dantzig);

}  // namespace deltabench::physics

#endif  // DELTABENCH_PHYSICS_CONSTRAINT_SOLVER_H_
