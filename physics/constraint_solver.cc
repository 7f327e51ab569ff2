#include "physics/constraint_solver.h"

#include <BulletDynamics/MLCPSolvers/btDantzigLCP.h>

#include <Eigen/OrderingMethods>
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <utility>

namespace deltabench::physics {
namespace {

// the Dantzig's bounds: btMLCPSolver marks an unbounded side with +-SIMD_INFINITY (DBL_MAX),
// btDantzigLCP recognises +-BT_INFINITY
btScalar DantzigLo(btScalar lo) { return lo <= -SIMD_INFINITY ? -BT_INFINITY : lo; }
btScalar DantzigHi(btScalar hi) { return hi >= SIMD_INFINITY ? BT_INFINITY : hi; }

// a row whose diagonal gets kBoundedRowRegularisation: one-sided (contacts, joint stops) or
// friction; motors (two finite bounds) stay exact
bool Regularised(btScalar lo, btScalar hi, int dependency) {
  return lo == 0.0 || hi == 0.0 || dependency >= 0;
}

// (in pairs, so that it vectorises)
double Dot6(const double* a, const double* b) {
  return Eigen::Map<const Eigen::Matrix<double, 6, 1>>(a).dot(
      Eigen::Map<const Eigen::Matrix<double, 6, 1>>(b));
}

}  // namespace

bool EqualityAwareDantzigSolver::solveMLCP(const btMatrixXu& A, const btVectorXu& b, btVectorXu& x,
                                           const btVectorXu& lo, const btVectorXu& hi,
                                           const btAlignedObjectArray<int>& limitDependency,
                                           int /*numIterations*/, bool /*useSparsity*/) {
  const int n = b.rows();
  if (n == 0) return true;
  const auto size = static_cast<std::size_t>(n);
  a_.assign(A.getBufferPointer(), A.getBufferPointer() + size * size);
  b_.resize(size);
  x_.assign(size, 0.0);
  w_.assign(size, 0.0);
  lo_.resize(size);
  hi_.resize(size);
  dependencies_.resize(size);
  for (int i = 0; i < n; ++i) {
    const auto k = static_cast<std::size_t>(i);
    b_[k] = b[i];
    lo_[k] = DantzigLo(lo[i]);
    hi_[k] = DantzigHi(hi[i]);
    dependencies_[k] = limitDependency[i];
    if (Regularised(lo_[k], hi_[k], dependencies_[k])) {
      a_[k * size + k] *= 1.0 + kBoundedRowRegularisation;
    }
  }
  if (!btSolveDantzigLCP(n, a_.data(), x_.data(), b_.data(), w_.data(), 0, lo_.data(), hi_.data(),
                         dependencies_.data(), scratch_)) {
    return false;
  }
  for (double v : x_) {
    if (!std::isfinite(v) || std::abs(v) >= kMaxConstraintImpulse) return false;
  }
  for (int i = 0; i < n; ++i) x[i] = x_[static_cast<std::size_t>(i)];
  return true;
}

StructuredMlcpSolver::StructuredMlcpSolver(SolverFactor factor)
    : btMLCPSolver(nullptr), factor_(factor) {}

// rows i and j act on a common body
bool StructuredMlcpSolver::Touch(int i, int j) const {
  const auto ui = static_cast<std::size_t>(i);
  const auto uj = static_cast<std::size_t>(j);
  return (body_a_[ui] >= 0 && (body_a_[ui] == body_a_[uj] || body_a_[ui] == body_b_[uj])) ||
         (body_b_[ui] >= 0 && (body_b_[ui] == body_a_[uj] || body_b_[ui] == body_b_[uj]));
}

// the signature of this step's row list, in candidate_; true if it is the last one's
bool StructuredMlcpSolver::SameSet() {
  const int n = m_allConstraintPtrArray.size();
  candidate_.clear();
  candidate_.push_back(n);
  candidate_.push_back(m_tmpConstraintSizesPool.size());
  for (int c = 0; c < m_tmpConstraintSizesPool.size(); ++c) {
    candidate_.push_back(m_tmpConstraintSizesPool[c].m_numConstraintRows);
  }
  for (int i = 0; i < n; ++i) {
    const btSolverConstraint& c = *m_allConstraintPtrArray[i];
    const int a = m_tmpSolverBodyPool[c.m_solverBodyIdA].m_originalBody ? c.m_solverBodyIdA : -1;
    const int b = m_tmpSolverBodyPool[c.m_solverBodyIdB].m_originalBody ? c.m_solverBodyIdB : -1;
    const int dependency = m_limitDependencies[i];
    const bool equality =
        c.m_lowerLimit <= -SIMD_INFINITY && c.m_upperLimit >= SIMD_INFINITY && dependency < 0;
    candidate_.push_back(a);
    candidate_.push_back(b);
    candidate_.push_back(equality ? 1 : 0);
    candidate_.push_back(dependency);
  }
  return candidate_ == signature_;
}

// The elimination order of the equality rows (equality_ is filled in row order on entry).
// kDense: row order. kBlock, kSparseGraph: the constraint graph's (nodes: constraint blocks, joined
// where they act on a common body), eliminated by least degree in rows, the fill joined as
// it goes; each block's rows stay together. kSparseAmd: Eigen's approximate minimum degree
// on the rows' pattern.
void StructuredMlcpSolver::EliminationOrder() {
  const auto n_e = static_cast<int>(equality_.size());
  if (factor_ == SolverFactor::kDense || n_e == 0) return;
  if (factor_ == SolverFactor::kSparseAmd) {
    std::vector<Eigen::Triplet<double>> triplets;
    for (int p = 0; p < n_e; ++p) {
      for (int q = 0; q < n_e; ++q) {
        if (Touch(equality_[static_cast<std::size_t>(p)], equality_[static_cast<std::size_t>(q)]))
          triplets.emplace_back(p, q, 1.0);
      }
    }
    Eigen::SparseMatrix<double> pattern(n_e, n_e);
    pattern.setFromTriplets(triplets.begin(), triplets.end());
    Eigen::PermutationMatrix<Eigen::Dynamic, Eigen::Dynamic, int> p_inv;
    Eigen::AMDOrdering<int>()(pattern, p_inv);
    // AMD returns the inverse permutation: row p goes to position p_inv^-1(p)
    const Eigen::PermutationMatrix<Eigen::Dynamic, Eigen::Dynamic, int> perm = p_inv.inverse();
    std::vector<int> ordered(static_cast<std::size_t>(n_e));
    for (int p = 0; p < n_e; ++p) {
      ordered[static_cast<std::size_t>(perm.indices()[p])] = equality_[static_cast<std::size_t>(p)];
    }
    equality_ = std::move(ordered);
    return;
  }
  // kSparseGraph: blocks of the equality rows, their adjacency
  const int blocks = block_rows_.empty() ? 0 : static_cast<int>(block_rows_.size());
  std::vector<int> size(static_cast<std::size_t>(blocks), 0);
  for (int r : equality_)
    ++size[static_cast<std::size_t>(block_of_row_[static_cast<std::size_t>(r)])];
  std::vector<std::vector<char>> adjacent(static_cast<std::size_t>(blocks),
                                          std::vector<char>(static_cast<std::size_t>(blocks), 0));
  for (int r : equality_) {
    for (int s : equality_) {
      const int br = block_of_row_[static_cast<std::size_t>(r)];
      const int bs = block_of_row_[static_cast<std::size_t>(s)];
      if (br != bs && Touch(r, s)) {
        adjacent[static_cast<std::size_t>(br)][static_cast<std::size_t>(bs)] = 1;
      }
    }
  }
  std::vector<char> done(static_cast<std::size_t>(blocks), 0);
  std::vector<int> block_order;
  for (int k = 0; k < blocks; ++k) {
    int best = -1;
    int best_degree = 0;
    for (int b = 0; b < blocks; ++b) {
      const auto ub = static_cast<std::size_t>(b);
      if (done[ub] || size[ub] == 0) continue;
      int degree = 0;
      for (int c = 0; c < blocks; ++c) {
        const auto uc = static_cast<std::size_t>(c);
        if (!done[uc] && adjacent[ub][uc]) degree += size[uc];
      }
      if (best < 0 || degree < best_degree) {
        best = b;
        best_degree = degree;
      }
    }
    if (best < 0) break;
    const auto ubest = static_cast<std::size_t>(best);
    done[ubest] = 1;
    block_order.push_back(best);
    // eliminating it joins its remaining neighbours (the fill)
    for (int c = 0; c < blocks; ++c) {
      for (int d = 0; d < blocks; ++d) {
        const auto uc = static_cast<std::size_t>(c);
        const auto ud = static_cast<std::size_t>(d);
        if (c != d && !done[uc] && !done[ud] && adjacent[ubest][uc] && adjacent[ubest][ud]) {
          adjacent[uc][ud] = 1;
        }
      }
    }
  }
  std::vector<int> ordered;
  ordered.reserve(equality_.size());
  for (int b : block_order) {
    for (int r : equality_) {
      if (block_of_row_[static_cast<std::size_t>(r)] == b) ordered.push_back(r);
    }
  }
  equality_ = std::move(ordered);
}

void StructuredMlcpSolver::Rebuild(const btContactSolverInfo& info) {
  ++pattern_builds_;
  signature_ = candidate_;
  const int n = m_allConstraintPtrArray.size();
  const auto un = static_cast<std::size_t>(n);
  body_a_.assign(un, -1);
  body_b_.assign(un, -1);
  block_of_row_.assign(un, 0);
  block_rows_.clear();
  // blocks: each joint's rows, then each contact and friction row on its own
  int row = 0;
  for (int c = 0; c < m_tmpConstraintSizesPool.size(); ++c) {
    const int rows = m_tmpConstraintSizesPool[c].m_numConstraintRows;
    if (rows == 0) continue;
    for (int r = 0; r < rows; ++r)
      block_of_row_[static_cast<std::size_t>(row + r)] = static_cast<int>(block_rows_.size());
    block_rows_.push_back(rows);
    row += rows;
  }
  for (; row < n; ++row) {
    block_of_row_[static_cast<std::size_t>(row)] = static_cast<int>(block_rows_.size());
    block_rows_.push_back(1);
  }
  equality_.clear();
  bounded_.clear();
  bounded_position_.assign(un, -1);
  for (int i = 0; i < n; ++i) {
    const auto ui = static_cast<std::size_t>(i);
    const std::size_t at = 2 + static_cast<std::size_t>(m_tmpConstraintSizesPool.size()) + 4 * ui;
    body_a_[ui] = signature_[at];
    body_b_[ui] = signature_[at + 1];
    if (signature_[at + 2] != 0) {
      equality_.push_back(i);
    } else {
      bounded_position_[ui] = static_cast<int>(bounded_.size());
      bounded_.push_back(i);
    }
  }
  EliminationOrder();
  const auto n_e = static_cast<Eigen::Index>(equality_.size());
  const auto n_b = static_cast<Eigen::Index>(bounded_.size());

  jac_.assign(12 * un, 0.0);
  jac_minv_.assign(12 * un, 0.0);
  entries_.clear();
  terms_.clear();
  const double cfm = info.m_globalCfm / info.m_timeStep;
  // the products that make A(i, j): the sides of rows i and j on a common body
  auto add_entry = [&](double* dst, int i, int j, bool diagonal) {
    Entry e{dst, static_cast<int>(terms_.size()), 0, diagonal ? cfm : 0.0};
    const int bi[2] = {body_a_[static_cast<std::size_t>(i)], body_b_[static_cast<std::size_t>(i)]};
    const int bj[2] = {body_a_[static_cast<std::size_t>(j)], body_b_[static_cast<std::size_t>(j)]};
    for (int si = 0; si < 2; ++si) {
      for (int sj = 0; sj < 2; ++sj) {
        if (bi[si] >= 0 && bi[si] == bj[sj])
          terms_.push_back(Term{6 * (2 * i + si), 6 * (2 * j + sj)});
      }
    }
    e.t1 = static_cast<int>(terms_.size());
    if (e.t1 > e.t0 || diagonal) entries_.push_back(e);
  };

  // A_EE
  if (factor_ == SolverFactor::kDense || factor_ == SolverFactor::kBlock) {
    // kBlock assembles into the factor's storage; the fill entries are zeroed every step
    Eigen::MatrixXd* dst = &a_ee_dense_;
    if (factor_ == SolverFactor::kBlock) {
      BlockPattern();
      dst = &factor_ld_;
    } else {
      llt_.emplace(n_e);  // constructed in place: its storage sized for the rows once
    }
    dst->setZero(n_e, n_e);
    fill_.clear();
    for (Eigen::Index q = 0; q < n_e; ++q) {
      for (Eigen::Index p = q; p < n_e; ++p) {
        add_entry(&(*dst)(p, q), equality_[static_cast<std::size_t>(p)],
                  equality_[static_cast<std::size_t>(q)], p == q);
      }
    }
    if (factor_ == SolverFactor::kBlock) {
      for (const Supernode& node : supernodes_) {
        for (int k = node.k0; k < node.k1; ++k) {
          auto fill = [&](int i) {
            if (!Touch(equality_[static_cast<std::size_t>(i)],
                       equality_[static_cast<std::size_t>(k)])) {
              fill_.push_back(&factor_ld_(i, k));
            }
          };
          for (int i = k + 1; i < node.k1; ++i) fill(i);
          for (int p = node.p0; p < node.p1; ++p) fill(pattern_rows_[static_cast<std::size_t>(p)]);
        }
      }
    }
  } else {
    std::vector<Eigen::Triplet<double>> triplets;
    for (Eigen::Index q = 0; q < n_e; ++q) {
      for (Eigen::Index p = 0; p <= q; ++p) {
        if (p == q ||
            Touch(equality_[static_cast<std::size_t>(p)], equality_[static_cast<std::size_t>(q)])) {
          triplets.emplace_back(p, q, 0.0);
        }
      }
    }
    a_ee_sparse_.resize(n_e, n_e);
    a_ee_sparse_.setFromTriplets(triplets.begin(), triplets.end());
    a_ee_sparse_.makeCompressed();
    for (const auto& t : triplets) {
      add_entry(&a_ee_sparse_.coeffRef(t.row(), t.col()),
                equality_[static_cast<std::size_t>(t.row())],
                equality_[static_cast<std::size_t>(t.col())], t.row() == t.col());
    }
    ldlt_.analyzePattern(a_ee_sparse_);
  }
  // A_EB, A_BB (both triangles)
  a_eb_.setZero(n_e, n_b);
  a_bb_.setZero(n_b, n_b);
  for (Eigen::Index q = 0; q < n_b; ++q) {
    const int j = bounded_[static_cast<std::size_t>(q)];
    for (Eigen::Index p = 0; p < n_e; ++p) {
      add_entry(&a_eb_(p, q), equality_[static_cast<std::size_t>(p)], j, false);
    }
    for (Eigen::Index p = 0; p < n_b; ++p) {
      const int i = bounded_[static_cast<std::size_t>(p)];
      add_entry(&a_bb_(p, q), i, j, p == q);
    }
  }
  // the entries of one product, in a loop of their own
  single_.clear();
  std::vector<Entry> multiple;
  for (const Entry& e : entries_) {
    if (e.t1 == e.t0 + 1) {
      const Term& t = terms_[static_cast<std::size_t>(e.t0)];
      single_.push_back(SingleEntry{e.dst, t.u, t.v, e.shift});
    } else {
      multiple.push_back(e);
    }
  }
  entries_ = std::move(multiple);
  y_.resize(n_e, n_b);
  schur_.resize(n_b, n_b);
  rhs_e_.resize(n_e);
  x_e_.resize(n_e);
  rhs_b_.resize(n_b);
  const auto ub = static_cast<std::size_t>(n_b);
  lcp_a_.assign(ub * ub, 0.0);
  lcp_b_.assign(ub, 0.0);
  lcp_x_.assign(ub, 0.0);
  lcp_w_.assign(ub, 0.0);
  lcp_lo_.assign(ub, 0.0);
  lcp_hi_.assign(ub, 0.0);
  lcp_findex_.assign(ub, -1);
}

void StructuredMlcpSolver::createMLCPFast(const btContactSolverInfo& info) {
  // the dense matrix as btMLCPSolver builds it, for the cross-check in solveMLCP
  if (cross_check_) btMLCPSolver::createMLCPFast(info);
  const int n = m_allConstraintPtrArray.size();
  n_ = n;
  if (!SameSet()) Rebuild(info);
  m_b.resize(n);
  m_lo.resize(n);
  m_hi.resize(n);
  m_x.resize(n);
  for (int i = 0; i < n; ++i) {
    const btSolverConstraint& c = *m_allConstraintPtrArray[i];
    // the right-hand side as btMLCPSolver forms it (the velocity error the row removes)
    m_b[i] = btFuzzyZero(c.m_jacDiagABInv) ? 0.0 : c.m_rhs / c.m_jacDiagABInv;
    m_lo[i] = c.m_lowerLimit;
    m_hi[i] = c.m_upperLimit;
    // J and M^-1 J^T of both sides
    const auto k = static_cast<std::size_t>(12 * i);
    const int ids[2] = {body_a_[static_cast<std::size_t>(i)], body_b_[static_cast<std::size_t>(i)]};
    const btVector3* normal[2] = {&c.m_contactNormal1, &c.m_contactNormal2};
    const btVector3* cross[2] = {&c.m_relpos1CrossNormal, &c.m_relpos2CrossNormal};
    for (int s = 0; s < 2; ++s) {
      if (ids[s] < 0) continue;
      const btRigidBody* body = m_tmpSolverBodyPool[ids[s]].m_originalBody;
      const btScalar inv_mass = body->getInvMass();
      const btVector3 angular = *cross[s] * body->getInvInertiaTensorWorld();
      double* j = &jac_[k + static_cast<std::size_t>(6 * s)];
      double* jm = &jac_minv_[k + static_cast<std::size_t>(6 * s)];
      for (int r = 0; r < 3; ++r) {
        j[r] = (*normal[s])[r];
        j[3 + r] = (*cross[s])[r];
        jm[r] = (*normal[s])[r] * inv_mass;
        jm[3 + r] = angular[r];
      }
    }
  }
  // A's nonzeros (and zeros where its factor fills in)
  for (double* fill : fill_) *fill = 0.0;
  const double* jac = jac_.data();
  const double* jac_minv = jac_minv_.data();
  for (const SingleEntry& e : single_) *e.dst = Dot6(jac + e.u, jac_minv + e.v) + e.shift;
  for (const Entry& e : entries_) {
    double sum = 0.0;
    for (int t = e.t0; t < e.t1; ++t) {
      const Term& term = terms_[static_cast<std::size_t>(t)];
      sum += Dot6(jac + term.u, jac_minv + term.v);
    }
    *e.dst = sum + e.shift;
  }
}

// the fill pattern of A_EE's LDL^T in the elimination order: per column its rows below the
// diagonal
void StructuredMlcpSolver::BlockPattern() {
  const auto n = static_cast<int>(equality_.size());
  const auto un = static_cast<std::size_t>(n);
  std::vector<char> nonzero(un * un, 0);  // (i, j), i > j, column-major
  auto at = [&](int i, int j) -> char& {
    return nonzero[static_cast<std::size_t>(j) * un + static_cast<std::size_t>(i)];
  };
  for (int j = 0; j < n; ++j) {
    for (int i = j + 1; i < n; ++i) {
      at(i, j) =
          Touch(equality_[static_cast<std::size_t>(i)], equality_[static_cast<std::size_t>(j)]) ? 1
                                                                                                : 0;
    }
  }
  // eliminating k joins every pair of rows below it in its column
  for (int k = 0; k < n; ++k) {
    for (int j = k + 1; j < n; ++j) {
      if (!at(j, k)) continue;
      for (int i = j + 1; i < n; ++i) {
        if (at(i, k)) at(i, j) = 1;
      }
    }
  }
  // supernodes: column k joins k - 1's run where k - 1's rows are k and k's rows
  auto rows_below = [&](int k, int from) {
    std::vector<int> r;
    for (int i = from; i < n; ++i) {
      if (at(i, k)) r.push_back(i);
    }
    return r;
  };
  supernodes_.clear();
  pattern_rows_.clear();
  int widest = 0;
  int k0 = 0;
  while (k0 < n) {
    int k1 = k0 + 1;
    while (k1 < n && at(k1, k1 - 1)) {
      // k1 joins if column k1 - 1's rows are k1 .. and exactly column k1's rows
      bool same = true;
      for (int i = k1 + 1; i < n && same; ++i) same = at(i, k1 - 1) == at(i, k1);
      // and the run so far is dense (every column of it reaches every later one)
      for (int k = k0; k < k1 - 1 && same; ++k) same = at(k1, k) != 0;
      if (!same) break;
      ++k1;
    }
    const std::vector<int> below = rows_below(k1 - 1, k1);
    supernodes_.push_back(Supernode{k0, k1, static_cast<int>(pattern_rows_.size()),
                                    static_cast<int>(pattern_rows_.size() + below.size())});
    pattern_rows_.insert(pattern_rows_.end(), below.begin(), below.end());
    widest = std::max(widest, (k1 - k0) * static_cast<int>(below.size()));
    k0 = k1;
  }
  gather_.assign(2 * static_cast<std::size_t>(widest), 0.0);
  factor_ld_.setZero(n, n);
}

// LDL^T of a_ee_dense_ into factor_ld_ by supernodes (runs of columns whose rows below the
// run are the same: a joint's rows): each run's panel factored column by column, then the
// rows below it updated at once, one gathered dot product of the run's length per entry
bool StructuredMlcpSolver::BlockFactor() {
  const auto n = static_cast<Eigen::Index>(equality_.size());
  double* f = factor_ld_.data();
  for (const Supernode& node : supernodes_) {
    const int* rows = pattern_rows_.data() + node.p0;
    const int c = node.p1 - node.p0;
    const int width = node.k1 - node.k0;
    for (int k = node.k0; k < node.k1; ++k) {
      double* col_k = f + static_cast<Eigen::Index>(k) * n;
      const double d = col_k[k];
      if (!(d > 0.0) || !std::isfinite(d)) return false;
      const double inv_d = 1.0 / d;
      for (int j = k + 1; j < node.k1; ++j) {
        const double s = col_k[j] * inv_d;
        double* col_j = f + static_cast<Eigen::Index>(j) * n;
        for (int i = j; i < node.k1; ++i) col_j[i] -= s * col_k[i];
        for (int r = 0; r < c; ++r) col_j[rows[r]] -= s * col_k[rows[r]];
      }
      for (int i = k + 1; i < node.k1; ++i) col_k[i] *= inv_d;
      for (int r = 0; r < c; ++r) col_k[rows[r]] *= inv_d;
    }
    // the rows below: A(P, P) -= L(P, K) D_K L(P, K)^T
    double* g = gather_.data();
    double* w = gather_.data() + static_cast<std::size_t>(c * width);
    for (int r = 0; r < c; ++r) {
      for (int m = 0; m < width; ++m) {
        const Eigen::Index k = node.k0 + m;
        const double l = f[k * n + rows[r]];
        g[r * width + m] = l;
        w[r * width + m] = l * f[k * n + k];
      }
    }
    for (int a = 0; a < c; ++a) {
      double* col = f + static_cast<Eigen::Index>(rows[a]) * n;
      const double* wa = w + a * width;
      for (int b = a; b < c; ++b) {
        const double* gb = g + b * width;
        double sum = 0.0;
        for (int m = 0; m < width; ++m) sum += gb[m] * wa[m];
        col[rows[b]] -= sum;
      }
    }
  }
  return true;
}

// x := A_EE^-1 x with factor_ld_
void StructuredMlcpSolver::BlockSolve(double* x) const {
  const auto n = static_cast<Eigen::Index>(equality_.size());
  const double* f = factor_ld_.data();
  for (const Supernode& node : supernodes_) {
    const int* rows = pattern_rows_.data() + node.p0;
    const int c = node.p1 - node.p0;
    for (int k = node.k0; k < node.k1; ++k) {
      const double* col_k = f + static_cast<Eigen::Index>(k) * n;
      const double xk = x[k];
      for (int i = k + 1; i < node.k1; ++i) x[i] -= col_k[i] * xk;
      for (int r = 0; r < c; ++r) x[rows[r]] -= col_k[rows[r]] * xk;
    }
  }
  for (Eigen::Index k = 0; k < n; ++k) x[k] /= f[k * n + k];
  for (auto node = supernodes_.rbegin(); node != supernodes_.rend(); ++node) {
    const int* rows = pattern_rows_.data() + node->p0;
    const int c = node->p1 - node->p0;
    for (int k = node->k1 - 1; k >= node->k0; --k) {
      const double* col_k = f + static_cast<Eigen::Index>(k) * n;
      double sum = x[k];
      for (int i = k + 1; i < node->k1; ++i) sum -= col_k[i] * x[i];
      for (int r = 0; r < c; ++r) sum -= col_k[rows[r]] * x[rows[r]];
      x[k] = sum;
    }
  }
}

bool StructuredMlcpSolver::Factor() {
  if (equality_.empty()) return true;
  if (factor_ == SolverFactor::kBlock) return BlockFactor();
  if (factor_ == SolverFactor::kDense) {
    llt_->compute(a_ee_dense_);
    return llt_->info() == Eigen::Success;
  }
  ldlt_.factorize(a_ee_sparse_);
  return ldlt_.info() == Eigen::Success;
}

void StructuredMlcpSolver::SolveEquality(const Eigen::VectorXd& rhs, Eigen::VectorXd* x) const {
  if (factor_ == SolverFactor::kBlock) {
    *x = rhs;
    BlockSolve(x->data());
  } else if (factor_ == SolverFactor::kDense) {
    *x = llt_->solve(rhs);
  } else {
    *x = ldlt_.solve(rhs);
  }
}

void StructuredMlcpSolver::SolveEquality(const Eigen::MatrixXd& rhs, Eigen::MatrixXd* x) const {
  if (factor_ == SolverFactor::kBlock) {
    *x = rhs;
    for (Eigen::Index c = 0; c < x->cols(); ++c) BlockSolve(x->col(c).data());
  } else if (factor_ == SolverFactor::kDense) {
    *x = llt_->solve(rhs);
  } else {
    *x = ldlt_.solve(rhs);
  }
}

bool StructuredMlcpSolver::solveMLCP(const btContactSolverInfo& /*info*/) {
  if (m_allConstraintPtrArray.size() == 0) return true;
  if (!Factor()) return false;
  const auto n_e = static_cast<Eigen::Index>(equality_.size());
  const auto n_b = static_cast<Eigen::Index>(bounded_.size());
  for (Eigen::Index p = 0; p < n_e; ++p) rhs_e_[p] = m_b[equality_[static_cast<std::size_t>(p)]];
  if (n_e > 0) SolveEquality(rhs_e_, &x_e_);
  if (n_b > 0) {
    // the bounded rows' LCP on the Schur complement of the equality rows
    schur_ = a_bb_;
    for (Eigen::Index p = 0; p < n_b; ++p) {
      const int i = bounded_[static_cast<std::size_t>(p)];
      rhs_b_[p] = m_b[i];
      // the bounds of this step (a hinge's limit row is a motor's until the stop is reached)
      if (Regularised(DantzigLo(m_lo[i]), DantzigHi(m_hi[i]), m_limitDependencies[i])) {
        schur_(p, p) *= 1.0 + kBoundedRowRegularisation;
      }
    }
    if (n_e > 0) {
      SolveEquality(a_eb_, &y_);
      schur_.noalias() -= a_eb_.transpose() * y_;
    }
    if (n_e > 0) rhs_b_.noalias() -= a_eb_.transpose() * x_e_;
    const auto ub = static_cast<std::size_t>(n_b);
    for (std::size_t p = 0; p < ub; ++p) {
      const int i = bounded_[p];
      for (std::size_t q = 0; q < ub; ++q) {
        lcp_a_[p * ub + q] = schur_(static_cast<Eigen::Index>(p), static_cast<Eigen::Index>(q));
      }
      lcp_b_[p] = rhs_b_[static_cast<Eigen::Index>(p)];
      lcp_x_[p] = 0.0;
      lcp_w_[p] = 0.0;
      lcp_lo_[p] = DantzigLo(m_lo[i]);
      lcp_hi_[p] = DantzigHi(m_hi[i]);
      const int dependency = m_limitDependencies[i];
      lcp_findex_[p] =
          dependency >= 0 ? bounded_position_[static_cast<std::size_t>(dependency)] : -1;
    }
    if (!btSolveDantzigLCP(static_cast<int>(n_b), lcp_a_.data(), lcp_x_.data(), lcp_b_.data(),
                           lcp_w_.data(), 0, lcp_lo_.data(), lcp_hi_.data(), lcp_findex_.data(),
                           scratch_)) {
      return false;
    }
    for (std::size_t p = 0; p < ub; ++p) {
      const double v = lcp_x_[p];
      if (!std::isfinite(v) || std::abs(v) >= kMaxConstraintImpulse) return false;
      m_x[bounded_[p]] = v;
      rhs_b_[static_cast<Eigen::Index>(p)] = v;
    }
    if (n_e > 0) x_e_.noalias() -= y_ * rhs_b_;
  }
  for (Eigen::Index p = 0; p < n_e; ++p) {
    const double v = x_e_[p];
    if (!std::isfinite(v) || std::abs(v) >= kMaxConstraintImpulse) return false;
    m_x[equality_[static_cast<std::size_t>(p)]] = v;
  }
  if (cross_check_) CrossCheck();
  return true;
}

void StructuredMlcpSolver::CrossCheck() {
  const int n = m_allConstraintPtrArray.size();
  btVectorXu dense(n);
  EqualityAwareDantzigSolver dantzig;
  if (!dantzig.solveMLCP(m_A, m_b, dense, m_lo, m_hi, m_limitDependencies, 0, false)) {
    ++cross_check_.failures;
    return;
  }
  for (int i = 0; i < n; ++i) {
    cross_check_.difference = std::max(cross_check_.difference, std::abs(m_x[i] - dense[i]));
    cross_check_.largest = std::max(cross_check_.largest, std::abs(dense[i]));
  }
  ++cross_check_.steps;
}

std::unique_ptr<btMLCPSolver> MakeConstraintSolver(const WorldConfig& world,
                                                   btMLCPSolverInterface* dantzig) {
  if (world.solver == ConstraintSolver::kMlcp) return std::make_unique<btMLCPSolver>(dantzig);
  return std::make_unique<StructuredMlcpSolver>(world.solver_factor);
}

}  // namespace deltabench::physics
