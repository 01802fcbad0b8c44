#include "dodge/plan/darp_planner.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "dodge/core/error.hpp"
#include "dodge/core/rng.hpp"
#include "dodge/map/cell_graph.hpp"
#include "dodge/plan/balance.hpp"
#include "dodge/plan/bottleneck.hpp"

namespace dodge::plan {
namespace {

using map::CellId;

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr int kNone = -1;
// Every this many iterations the evaluation matrices are brought back near 1, by powers of two
// (exact), so that m_i and the compounded factors can neither overflow nor underflow.
constexpr int kRescalePeriod = 256;
// Up to this many cut-off cells, their Euclidean distances are taken directly, not by a transform.
constexpr std::size_t kDirectSources = 6;

// With DarpOptions::balance: the balance pass over assignments the iteration meets, the best
// result kept. The target is what no plan can beat: ceil(F / m), or the passage bound where the
// rounding limit is unreachable (worked out only when a balanced result misses ceil(F / m), as the
// cut search costs about as much as a converged run on an open terrain).
class Finisher {
 public:
  Finisher(const Problem& problem, const DarpOptions& options)
      : problem_(problem),
        check_(options.balance_check),
        patience_(options.balance_patience),
        target_((problem.grid->freeCount() + static_cast<int>(problem.starts.size()) - 1) /
                static_cast<int>(problem.starts.size())) {}

  // Balances `own` (connected subareas, each holding its start), met at `iteration` over the whole
  // run; keeps the result when its largest subarea, then its sum of squared sizes, is smaller than
  // the kept one's.
  void offer(Partition own, long long iteration) {
    if (offered_ && own == last_offered_) return;
    offered_ = true;
    last_offered_ = own;
    ++runs_;
    int own_largest = 0;
    for (const Subarea& a : own.subareas) own_largest = std::max(own_largest, static_cast<int>(a.cells.size()));
    const int moves = balanceSubareas(*problem_.grid, problem_.starts, own);
    long long squares = 0;
    int largest = 0;
    for (const Subarea& a : own.subareas) {
      const auto k = static_cast<long long>(a.cells.size());
      squares += k * k;
      largest = std::max(largest, static_cast<int>(k));
    }
    if (kept_ && (largest > largest_ || (largest == largest_ && squares >= squares_))) return;
    if (!kept_ || largest < largest_) fell_at_ = iteration;
    kept_ = true;
    best_ = std::move(own);
    largest_ = largest;
    squares_ = squares;
    own_largest_ = own_largest;
    moves_ = moves;
    if (largest_ > target_ && !bound_checked_) {
      bound_checked_ = true;
      target_ = bottleneckBound(*problem_.grid, problem_.starts).cells;
    }
  }

  // A check falls on this iteration of a solver's run (counted from its first).
  bool due(int iterations) const { return iterations % check_ == 0; }
  // The kept result is at the target: no plan has a smaller largest subarea.
  bool atTarget() const { return kept_ && largest_ <= target_; }
  // The kept result's largest subarea has not fallen for balance_patience iterations up to `iteration`.
  bool stale(long long iteration) const { return kept_ && iteration - fell_at_ >= patience_; }

  // The kept result into `result`: partition, own_largest, balance_moves.
  void answer(DarpResult& result) {
    result.partition = std::move(best_);
    result.own_largest = own_largest_;
    result.balance_moves = moves_;
    result.balance_runs = runs_;
    result.balance_at_target = largest_ <= target_;
  }

 private:
  const Problem& problem_;
  int check_ = 1;
  int patience_ = 0;
  long long fell_at_ = 0;
  bool offered_ = false;
  Partition last_offered_;
  int target_ = 0;
  bool bound_checked_ = false;
  bool kept_ = false;
  Partition best_;
  int largest_ = 0;
  long long squares_ = 0;
  int own_largest_ = 0;
  int moves_ = 0;
  int runs_ = 0;
};

// One DARP run. Free cells are numbered 0..F-1 in ascending cell-id order ("slots"); per-cell,
// per-robot arrays are laid out [slot * m + robot], so the argmin over robots reads one run.
class DarpSolver {
 public:
  // `finisher`: where DarpOptions::balance checks what the iteration met; null for DARP's own.
  // `spent`: iterations of a run before this one (the geodesic fallback's), for the checks.
  DarpSolver(const Problem& problem, const DarpOptions& options, Finisher* finisher, int spent);
  DarpResult run();

 private:
  void restart();
  template <bool kUpdate>
  void assign();
  void evaluate();
  void correctFairShares(int threshold);
  void correctConnectivity(int robot);
  void correctConnectivityEuclidean(int robot, int home);
  bool meets(double worst, int threshold) const;
  struct Affine {
    double gain;
    double offset;
  };
  std::optional<Affine> multiplierScale(const std::vector<double>& d) const;
  int bfs(std::size_t sources, std::vector<int>& dist);
  double squaredDistanceTransform(std::vector<double>& d);
  void rescale();
  Partition partition(const std::vector<int>& owner) const;

  const map::CellGrid& grid_;
  DarpOptions options_;
  Finisher* finisher_;
  int spent_;
  Rng rng_;
  int m_ = 0;          // robots
  int f_ = 0;          // free cells, F
  double fair_ = 0.0;  // f = F / m

  std::vector<CellId> cell_of_;              // slot -> cell id
  std::vector<std::array<int, 4>> slot_nb_;  // 4-neighbour slots, kNone where there is none
  std::vector<int> start_;                   // robot -> slot of its start

  std::vector<double> initial_;  // E_i^0, [slot * m + robot]; +inf where robot i cannot go
  std::vector<double> eval_;     // E_i / m_i: the compounded C_i (.) R (.) E_i^0
  std::vector<double> scale_;    // m_i
  std::vector<double> random_;   // R of this iteration, [slot * m + robot] (+1: drawn in pairs)

  std::vector<int> owner_;       // A, per slot
  std::vector<int> count_;       // k_i
  std::vector<int> label_;       // per slot: 4-connected component among its owner's cells
  std::vector<int> components_;  // per robot
  int split_ = 0;                // robots whose cells are not connected
  double worst_ = 0.0;           // max_i |k_i - f|
  std::vector<int> stack_;       // scratch for labelling
  std::vector<int> queue_;       // BFS queue
  std::vector<int> q_sources_;   // Q_i, while R_i's BFS uses the queue
  std::vector<int> dist_r_;      // BFS distance to R_i per slot
  std::vector<int> dist_q_;      // BFS distance to Q_i per slot
  std::vector<double> diff_;     // dist(x, R_i) / max - dist(x, Q_i) / max per slot
  // Euclidean distances (connectivity_distance kEuclidean): per grid cell, rows x cols.
  std::vector<double> edt_r_;
  std::vector<double> edt_q_;
  std::vector<double> edt_f_;    // scratch: one row or column
  std::vector<double> edt_z_;
  std::vector<int> edt_v_;
  int first_threshold_ = 1;

  std::vector<int> best_owner_;  // the most balanced connected assignment seen
  double best_worst_ = kInf;
  bool best_offered_ = false;    // best_owner_ has gone to the finisher
};

DarpSolver::DarpSolver(const Problem& problem, const DarpOptions& options, Finisher* finisher, int spent)
    : grid_(*problem.grid),
      options_(options),
      finisher_(finisher),
      spent_(spent),
      rng_(problem.seed),
      m_(static_cast<int>(problem.starts.size())),
      f_(grid_.freeCount()),
      fair_(static_cast<double>(grid_.freeCount()) / static_cast<double>(problem.starts.size())) {
  const auto m = static_cast<std::size_t>(m_);
  const auto f = static_cast<std::size_t>(f_);
  std::vector<int> slot_of(static_cast<std::size_t>(grid_.size()), kNone);
  cell_of_.reserve(f);
  for (CellId id = 0; id < grid_.size(); ++id) {
    if (grid_.isFree(id)) {
      slot_of[static_cast<std::size_t>(id)] = static_cast<int>(cell_of_.size());
      cell_of_.push_back(id);
    }
  }
  const map::CellGraph graph(grid_);
  slot_nb_.resize(f);
  for (std::size_t j = 0; j < f; ++j) {
    const auto& nb = graph.neighbours(cell_of_[j]);
    for (std::size_t k = 0; k < 4; ++k) {
      slot_nb_[j][k] = nb[k] == map::kNoCell ? kNone : slot_of[static_cast<std::size_t>(nb[k])];
    }
  }
  start_.resize(m);
  for (std::size_t r = 0; r < m; ++r) start_[r] = slot_of[static_cast<std::size_t>(problem.starts[r])];

  initial_.assign(f * m, kInf);
  std::vector<int> dist;
  std::vector<CellId> queue;
  if (options_.start_distance == DarpDistance::kGeodesic) {
    for (std::size_t r = 0; r < m; ++r) {
      graph.distances(std::span<const CellId>(&problem.starts[r], 1), {}, dist, queue);
      for (std::size_t j = 0; j < f; ++j) {
        const int d = dist[static_cast<std::size_t>(cell_of_[j])];
        if (d != map::kUnreachable) initial_[j * m + r] = d;
      }
    }
  } else {
    for (std::size_t r = 0; r < m; ++r) {
      const map::Cell s = grid_.cell(problem.starts[r]);
      for (std::size_t j = 0; j < f; ++j) {
        const map::Cell c = grid_.cell(cell_of_[j]);
        initial_[j * m + r] = std::hypot(static_cast<double>(c.row - s.row), static_cast<double>(c.col - s.col));
      }
    }
  }
  if (options_.connectivity_distance == DarpDistance::kEuclidean) {
    const auto g = static_cast<std::size_t>(grid_.size());
    const auto side = static_cast<std::size_t>(std::max(grid_.rows(), grid_.cols()));
    edt_r_.resize(g);
    edt_q_.resize(g);
    edt_f_.resize(side);
    edt_z_.resize(side + 1);
    edt_v_.resize(side);
  }
  if (options_.reference_goal) first_threshold_ = (f_ - m_) % m_ == 0 ? 0 : 1;

  eval_.resize(f * m);
  scale_.resize(m);
  random_.assign(f * m + 1, 1.0);
  owner_.assign(f, 0);
  count_.assign(m, 0);
  label_.assign(f, kNone);
  components_.assign(m, 0);
  stack_.resize(f);
  queue_.resize(f);
  q_sources_.resize(f);
  dist_r_.resize(f);
  dist_q_.resize(f);
  diff_.resize(f);
  best_owner_.assign(f, 0);
}

// E_i = E_i^0, m_i = 1 and the assignment they give: where every round starts (as each termThr
// round of the authors' Java implementation does). The random stream goes on.
void DarpSolver::restart() {
  std::copy(initial_.begin(), initial_.end(), eval_.begin());
  std::fill(scale_.begin(), scale_.end(), 1.0);
  assign<false>();
}

// A(x) = argmin_i m_i E_i(x). With kUpdate, E_i <- E_i (.) R first, fused into the same pass.
// Ties go to the lowest index; a cell every robot values at +inf keeps its owner.
template <bool kUpdate>
void DarpSolver::assign() {
  const auto m = static_cast<std::size_t>(m_);
  if constexpr (kUpdate) {
    // Two 32-bit uniforms from each 64-bit draw: ample resolution for factors within rl of 1.
    const double lo = 1.0 - options_.random_level;
    const double step = 2.0 * options_.random_level * 0x1.0p-32;
    for (std::size_t k = 0; k + 1 < random_.size(); k += 2) {
      const std::uint64_t x = rng_.next();
      random_[k] = lo + step * static_cast<double>(x >> 32);
      random_[k + 1] = lo + step * static_cast<double>(x & 0xFFFFFFFFU);
    }
  }
  for (std::size_t j = 0; j < static_cast<std::size_t>(f_); ++j) {
    double* row = &eval_[j * m];
    double best = kInf;
    int arg = owner_[j];
    for (std::size_t r = 0; r < m; ++r) {
      if constexpr (kUpdate) row[r] *= random_[j * m + r];
      const double e = scale_[r] * row[r];
      if (e < best) {
        best = e;
        arg = static_cast<int>(r);
      }
    }
    owner_[j] = arg;
  }
  for (std::size_t r = 0; r < m; ++r) owner_[static_cast<std::size_t>(start_[r])] = static_cast<int>(r);
}

// k_i, the 4-connected components of each robot's cells, and max_i |k_i - f|.
void DarpSolver::evaluate() {
  std::fill(count_.begin(), count_.end(), 0);
  std::fill(components_.begin(), components_.end(), 0);
  std::fill(label_.begin(), label_.end(), kNone);
  int next_label = 0;
  for (int s = 0; s < f_; ++s) {
    const int r = owner_[static_cast<std::size_t>(s)];
    ++count_[static_cast<std::size_t>(r)];
    if (label_[static_cast<std::size_t>(s)] != kNone) continue;
    ++components_[static_cast<std::size_t>(r)];
    std::size_t top = 0;
    label_[static_cast<std::size_t>(s)] = next_label;
    stack_[top++] = s;
    while (top > 0) {
      const int u = stack_[--top];
      for (int v : slot_nb_[static_cast<std::size_t>(u)]) {
        if (v != kNone && label_[static_cast<std::size_t>(v)] == kNone && owner_[static_cast<std::size_t>(v)] == r) {
          label_[static_cast<std::size_t>(v)] = next_label;
          stack_[top++] = v;
        }
      }
    }
    ++next_label;
  }
  split_ = 0;
  worst_ = 0.0;
  for (std::size_t r = 0; r < static_cast<std::size_t>(m_); ++r) {
    split_ += components_[r] > 1 ? 1 : 0;
    worst_ = std::max(worst_, std::abs(count_[r] - fair_));
  }
}

// m_i <- m_i * correctionMult_i with the Java implementation's rule (F for both its NoTiles and
// effectiveSize): correctionMult = 1 + signum(-divFairError) * (plainError / totalNegPlainErrors)
// * (TotalNegPerc / 2). Robots above upperThres grow E_i, robots below downThres shrink it, robots
// in between keep it.
void DarpSolver::correctFairShares(int threshold) {
  // The Python implementation: thresholds over every tile of the grid, errors over the free
  // cells other than the starts (its NoTiles and effectiveSize).
  const double n = options_.reference_goal ? grid_.size() : f_;
  const double eff = options_.reference_goal ? f_ - m_ : f_;
  const int own = options_.reference_goal ? 1 : 0;  // the start cell, left out of the counts
  const double down = (n - threshold * (m_ - 1.0)) / (n * m_);  // downThres
  const double up = (n + threshold) / (n * m_);                 // upperThres
  double total_neg_perc = 0.0;                                   // TotalNegPerc: sum of -divFairError where < 0
  double total_neg_plain = 0.0;                                  // totalNegPlainErrors
  for (int k : count_) {
    const double plain = (k - own) / eff;  // plainErrors
    if (plain > up) {
      total_neg_perc += plain - up;
      total_neg_plain += plain;
    }
  }
  if (total_neg_plain == 0.0) return;
  for (std::size_t r = 0; r < static_cast<std::size_t>(m_); ++r) {
    const double plain = (count_[r] - own) / eff;
    const double step = (plain / total_neg_plain) * (total_neg_perc / 2.0);
    if (plain > up) {
      scale_[r] *= 1.0 + step;
    } else if (plain < down || options_.shrink_in_band) {
      scale_[r] *= 1.0 - step;
    }
  }
}

// Multi-source BFS over all free cells from the slots queue_[0, sources); returns the largest
// distance (at least 1, for the normalisation).
int DarpSolver::bfs(std::size_t sources, std::vector<int>& dist) {
  std::size_t head = 0;
  std::size_t tail = sources;
  int du = 0;
  while (head < tail) {
    const int u = queue_[head++];
    du = dist[static_cast<std::size_t>(u)];
    for (int v : slot_nb_[static_cast<std::size_t>(u)]) {
      if (v != kNone && dist[static_cast<std::size_t>(v)] == kNone) {
        dist[static_cast<std::size_t>(v)] = du + 1;
        queue_[tail++] = v;
      }
    }
  }
  return std::max(du, 1);  // BFS order: the last cell taken is the farthest
}

// E_i <- E_i (.) C_i for a robot whose cells are split: C_i grows E_i near the cut-off parts Q_i
// and far from R_i and shrinks it near R_i, so the cut-off cells go to neighbours and R_i grows.
void DarpSolver::correctConnectivity(int robot) {
  const auto m = static_cast<std::size_t>(m_);
  const auto r = static_cast<std::size_t>(robot);
  const int home = label_[static_cast<std::size_t>(start_[r])];
  if (options_.connectivity_distance == DarpDistance::kEuclidean) {
    correctConnectivityEuclidean(robot, home);
    return;
  }
  std::fill(dist_r_.begin(), dist_r_.end(), kNone);
  std::fill(dist_q_.begin(), dist_q_.end(), kNone);
  // One pass for both source sets: R_i straight into the queue, Q_i aside until R_i's BFS is done.
  std::size_t n_r = 0;
  std::size_t n_q = 0;
  for (int s = 0; s < f_; ++s) {
    if (owner_[static_cast<std::size_t>(s)] != robot) continue;
    if (label_[static_cast<std::size_t>(s)] == home) {
      dist_r_[static_cast<std::size_t>(s)] = 0;
      queue_[n_r++] = s;
    } else {
      dist_q_[static_cast<std::size_t>(s)] = 0;
      q_sources_[n_q++] = s;
    }
  }
  const double inv_r = 1.0 / bfs(n_r, dist_r_);
  std::copy(q_sources_.begin(), q_sources_.begin() + static_cast<std::ptrdiff_t>(n_q), queue_.begin());
  const double inv_q = 1.0 / bfs(n_q, dist_q_);
  // dist(x, R_i) / max - dist(x, Q_i) / max, then scaled into [1 - cc, 1 + cc]. Cells in another
  // part of the free space (no distance: NaN) are left alone.
  for (std::size_t s = 0; s < static_cast<std::size_t>(f_); ++s) {
    diff_[s] = dist_r_[s] == kNone ? kNaN : dist_r_[s] * inv_r - dist_q_[s] * inv_q;
  }
  const auto scale = multiplierScale(diff_);
  if (!scale) return;
  for (std::size_t s = 0; s < static_cast<std::size_t>(f_); ++s) {
    if (!std::isnan(diff_[s])) eval_[s * m + r] *= diff_[s] * scale->gain + scale->offset;
  }
}

// Squared Euclidean distance of every grid cell to the nearest cell with d == 0, through
// obstacles (Felzenszwalb and Huttenlocher's two-pass transform); d holds 0 at the sources and a
// large value elsewhere on entry. Returns the largest distance (not squared), at least 1.
double DarpSolver::squaredDistanceTransform(std::vector<double>& d) {
  const int rows = grid_.rows();
  const int cols = grid_.cols();
  auto pass = [&](int n, int first, int stride) {
    double* f = edt_f_.data();
    double* z = edt_z_.data();
    int* v = edt_v_.data();
    for (int q = 0; q < n; ++q) f[q] = d[static_cast<std::size_t>(first + q * stride)];
    int k = 0;
    v[0] = 0;
    z[0] = -kInf;
    z[1] = kInf;
    // Where the parabola from q passes below the lower envelope's last one, that one is dropped.
    auto meet = [&](int q, int p) {
      return ((f[q] + static_cast<double>(q) * q) - (f[p] + static_cast<double>(p) * p)) / (2.0 * (q - p));
    };
    for (int q = 1; q < n; ++q) {
      double s = meet(q, v[k]);
      while (s <= z[k]) s = meet(q, v[--k]);  // z[0] = -inf ends it
      ++k;
      v[k] = q;
      z[k] = s;
      z[k + 1] = kInf;
    }
    k = 0;
    for (int q = 0; q < n; ++q) {
      while (z[k + 1] < q) ++k;
      const double dq = q - v[k];
      d[static_cast<std::size_t>(first + q * stride)] = dq * dq + f[v[k]];
    }
  };
  for (int c = 0; c < cols; ++c) pass(rows, c, cols);
  for (int r = 0; r < rows; ++r) pass(cols, r * cols, 1);
  return std::max(1.0, std::sqrt(*std::max_element(d.begin(), d.end())));
}

// C_i as the Python implementation computes it: Euclidean distance transforms over the whole grid
// (scipy's distance_transform_edt), the difference normalised over every tile.
void DarpSolver::correctConnectivityEuclidean(int robot, int home) {
  const auto m = static_cast<std::size_t>(m_);
  const auto r = static_cast<std::size_t>(robot);
  constexpr double kFar = 1e30;
  std::fill(edt_r_.begin(), edt_r_.end(), kFar);
  std::size_t n_q = 0;
  for (std::size_t s = 0; s < static_cast<std::size_t>(f_); ++s) {
    if (owner_[s] != robot) continue;
    if (label_[s] == home) {
      edt_r_[static_cast<std::size_t>(cell_of_[s])] = 0.0;
    } else {
      q_sources_[n_q++] = cell_of_[s];
    }
  }
  const double inv_r = 1.0 / squaredDistanceTransform(edt_r_);
  double inv_q = 0.0;
  if (n_q <= kDirectSources) {
    // A few cut-off cells (the usual case): the nearest of them directly, cheaper than a transform.
    const int cols = grid_.cols();
    double far = 0.0;
    for (int c = 0; c < grid_.size(); ++c) {
      const int row = c / cols;
      const int col = c % cols;
      double best = kFar;
      for (std::size_t k = 0; k < n_q; ++k) {
        const double dr = row - q_sources_[k] / cols;
        const double dc = col - q_sources_[k] % cols;
        best = std::min(best, dr * dr + dc * dc);
      }
      edt_q_[static_cast<std::size_t>(c)] = best;
      far = std::max(far, best);
    }
    inv_q = 1.0 / std::max(1.0, std::sqrt(far));
  } else {
    std::fill(edt_q_.begin(), edt_q_.end(), kFar);
    for (std::size_t k = 0; k < n_q; ++k) edt_q_[static_cast<std::size_t>(q_sources_[k])] = 0.0;
    inv_q = 1.0 / squaredDistanceTransform(edt_q_);
  }
  for (std::size_t c = 0; c < edt_r_.size(); ++c) edt_r_[c] = std::sqrt(edt_r_[c]) * inv_r - std::sqrt(edt_q_[c]) * inv_q;
  const auto scale = multiplierScale(edt_r_);
  if (!scale) return;
  for (std::size_t s = 0; s < static_cast<std::size_t>(f_); ++s) {
    eval_[s * m + r] *= edt_r_[static_cast<std::size_t>(cell_of_[s])] * scale->gain + scale->offset;
  }
}

// C_i = d * gain + offset maps the range of the d that are not NaN onto [1 - cc, 1 + cc]; none
// when they are all equal.
std::optional<DarpSolver::Affine> DarpSolver::multiplierScale(const std::vector<double>& d) const {
  double lo = kInf;
  double hi = -kInf;
  for (double v : d) {
    if (std::isnan(v)) continue;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  if (!(hi > lo)) return std::nullopt;
  const double cc = options_.connectivity_variation;
  const double gain = 2.0 * cc / (hi - lo);
  return Affine{gain, 1.0 - cc - lo * gain};
}

bool DarpSolver::meets(double worst, int threshold) const {
  // worst = max |k_i - f| = max |(k_i - 1) - (F - m) / m|: the same measure with or without starts.
  return options_.reference_goal ? worst <= threshold + 1e-9 : worst < threshold;
}

// Moves each column's magnitude into m_i and keeps the m_i near 1, by powers of two only, so every
// product m_i E_i and so every comparison stays exactly as it was.
void DarpSolver::rescale() {
  const auto m = static_cast<std::size_t>(m_);
  for (std::size_t r = 0; r < m; ++r) {
    double hi = 0.0;
    for (std::size_t s = 0; s < static_cast<std::size_t>(f_); ++s) {
      const double e = eval_[s * m + r];
      if (e != kInf) hi = std::max(hi, e);
    }
    if (hi == 0.0) continue;
    const int e = std::ilogb(hi);
    if (e < 64 && e > -64) continue;
    for (std::size_t s = 0; s < static_cast<std::size_t>(f_); ++s) eval_[s * m + r] = std::ldexp(eval_[s * m + r], -e);
    scale_[r] = std::ldexp(scale_[r], e);
  }
  const int e = std::ilogb(*std::max_element(scale_.begin(), scale_.end()));
  if (e >= 64 || e <= -64) {
    for (double& s : scale_) s = std::ldexp(s, -e);
  }
}

Partition DarpSolver::partition(const std::vector<int>& owner) const {
  Partition out;
  out.subareas.resize(static_cast<std::size_t>(m_));
  for (std::size_t s = 0; s < static_cast<std::size_t>(f_); ++s) {
    out.subareas[static_cast<std::size_t>(owner[s])].cells.push_back(cell_of_[s]);  // slots ascend: sorted
  }
  return out;
}

DarpResult DarpSolver::run() {
  DarpResult result;
  int budget = options_.max_iterations;
  if (budget == 0) {
    const double automatic = 6e8 / (static_cast<double>(f_) * m_);
    budget = static_cast<int>(std::clamp(automatic, 20000.0, 80000.0));
  }
  const long long total = options_.total_iterations > 0
                              ? options_.total_iterations
                              : std::max(1LL, static_cast<long long>(6e9 / (static_cast<double>(f_) * m_)));
  result.iteration_budget = static_cast<int>(std::min<long long>(total, std::numeric_limits<int>::max()));
  // With the checks: no connected assignment yet after connect_patience iterations.
  const auto unconnectedTooLong = [&] {
    return finisher_ != nullptr && best_worst_ == kInf && result.iterations >= options_.connect_patience;
  };
  auto answer = [&](const std::vector<int>& owner, double worst) {
    result.threshold_cells = static_cast<int>(std::floor(worst + 1e-9)) + 1;
    result.partition = partition(owner);
    return result;
  };
  for (int threshold = first_threshold_; threshold <= f_ + 1; ++threshold, budget = std::max(1, budget / 2)) {
    if (meets(best_worst_, threshold)) return answer(best_owner_, best_worst_);
    if (options_.last_threshold > 0 && threshold > options_.last_threshold) break;
    if (threshold == first_threshold_ || options_.restart_rounds) restart();
    int split_streak = 0;  // iterations in a row whose regions were not all connected
    for (int it = 0; it < budget; ++it) {
      if (result.iterations >= result.iteration_budget) {
        result.budget_spent = true;
        break;
      }
      evaluate();
      ++result.iterations;
      split_streak = split_ > 0 ? split_streak + 1 : 0;
      if (options_.stall_iterations > 0 && split_streak >= options_.stall_iterations) break;
      if (split_ == 0) {
        if (meets(worst_, threshold)) return answer(owner_, worst_);
        if (worst_ < best_worst_) {
          best_worst_ = worst_;
          best_owner_ = owner_;  // same size: no allocation
          best_offered_ = false;
        }
      }
      if (finisher_ != nullptr && finisher_->due(result.iterations)) {
        const long long at = static_cast<long long>(spent_) + result.iterations;
        if (!best_offered_ && best_worst_ < kInf) {
          best_offered_ = true;
          finisher_->offer(partition(best_owner_), at);
        }
        if (finisher_->atTarget() || finisher_->stale(at)) {
          result.balance_ended = true;
          break;
        }
      }
      if (unconnectedTooLong()) break;
      correctFairShares(threshold);
      for (int r = 0; r < m_; ++r) {
        if (components_[static_cast<std::size_t>(r)] > 1) correctConnectivity(r);
      }
      assign<true>();
      if (result.iterations % kRescalePeriod == 0) rescale();
    }
    if (result.budget_spent || result.balance_ended) break;
    if (unconnectedTooLong()) break;
  }
  // Reached with geodesic distances only after the last threshold: their first assignment is
  // connected (the cell before x on a shortest path from x's robot goes to the same robot), so
  // best_worst_ < F. Euclidean ones can keep a region split in every iteration.
  if (best_worst_ < kInf) return answer(best_owner_, best_worst_);
  result.connected = false;
  return result;
}

}  // namespace

DarpPlanner::DarpPlanner(DarpOptions options) : options_(options) {
  if (options_.max_iterations < 0) {
    throw UsageError("darp: max_iterations: expected 0 (automatic) or more, found " + std::to_string(options_.max_iterations));
  }
  if (options_.total_iterations < 0) {
    throw UsageError("darp: total_iterations: expected 0 (automatic) or more, found " + std::to_string(options_.total_iterations));
  }
  if (options_.last_threshold < 0) {
    throw UsageError("darp: last_threshold: expected 0 (none) or more, found " + std::to_string(options_.last_threshold));
  }
  if (options_.balance_check < 1) {
    throw UsageError("darp: balance_check: expected 1 or more, found " + std::to_string(options_.balance_check));
  }
  if (options_.balance_patience < 1) {
    throw UsageError("darp: balance_patience: expected 1 or more, found " + std::to_string(options_.balance_patience));
  }
  if (options_.connect_patience < 1) {
    throw UsageError("darp: connect_patience: expected 1 or more, found " + std::to_string(options_.connect_patience));
  }
  if (options_.stall_iterations < 0) {
    throw UsageError("darp: stall_iterations: expected 0 (off) or more, found " + std::to_string(options_.stall_iterations));
  }
  if (!(options_.connectivity_variation > 0.0 && options_.connectivity_variation < 1.0)) {
    throw UsageError("darp: connectivity_variation: expected a value in (0, 1), found " +
                     std::to_string(options_.connectivity_variation));
  }
  if (!(options_.random_level >= 0.0 && options_.random_level < 1.0)) {
    throw UsageError("darp: random_level: expected a value in [0, 1), found " + std::to_string(options_.random_level));
  }
}

DarpOptions darpVariant(std::string_view name, std::string_view field) {
  DarpOptions o;
  if (name == "dodge") return o;
  const bool reference = name == "reference";
  if (!reference && name != "geodesic") {
    throw UsageError(std::string(field) + ": expected one of dodge, reference, geodesic, found '" + std::string(name) + "'");
  }
  // The reference: alice-st/DARP's defaults (MaxIter 80000, dcells 2). Geodesic: the DARP here
  // before issue 19.
  o.max_iterations = reference ? 80000 : 20000;
  o.start_distance = reference ? DarpDistance::kEuclidean : DarpDistance::kGeodesic;
  o.connectivity_distance = o.start_distance;
  o.shrink_in_band = reference;
  o.restart_rounds = !reference;
  o.reference_goal = reference;
  o.last_threshold = reference ? 2 : 0;
  o.total_iterations = std::numeric_limits<int>::max();  // as they were: no budget over all rounds
  o.balance = false;
  return o;
}

Partition DarpPlanner::plan(const Problem& problem) const { return solve(problem).partition; }

namespace {

// DARP's own answer (with `finisher`, the checks made on the way), falling back to the geodesic
// variant where no iteration had every region connected.
DarpResult iterate(const Problem& problem, const DarpOptions& options, Finisher* finisher) {
  validateProblem(problem);  // also makes every free cell reachable, so some E_i^0 is finite there
  DarpResult result = DarpSolver(problem, options, finisher, 0).run();
  if (result.connected || result.balance_ended) return result;
  // No iteration had every region connected: the geodesic variant always has one (its first).
  // It gets what is left of the budget, and the same checks.
  const int spent = result.iterations;
  const int budget = result.iteration_budget;
  DarpOptions geodesic = darpVariant("geodesic", "darp-variant");
  geodesic.total_iterations = std::max(1, budget - spent);
  result = DarpSolver(problem, geodesic, finisher, spent).run();
  result.iterations += spent;
  result.iteration_budget = budget;
  result.geodesic_fallback = true;
  result.fallback_after = spent;
  return result;
}

}  // namespace

DarpResult DarpPlanner::solve(const Problem& problem) const {
  if (!options_.balance) {
    DarpResult result = iterate(problem, options_, nullptr);
    for (const Subarea& s : result.partition.subareas) {
      result.own_largest = std::max(result.own_largest, static_cast<int>(s.cells.size()));
    }
    return result;
  }
  Finisher finisher(problem, options_);
  DarpResult result = iterate(problem, options_, &finisher);
  // The iteration's last answer also goes through the pass, unless a checked one is already at
  // the target or the run ended on the checks.
  if (!result.balance_ended && !finisher.atTarget()) finisher.offer(std::move(result.partition), result.iterations);
  finisher.answer(result);
  return result;
}

}  // namespace dodge::plan
