#pragma once
// The DODGE policy network (paper, section IV), d = 64:
//   embedding     H0 = X W_e + b_e                               (linear, section IV-A)
//   area encoder  3 single-head self-attention blocks, skip connection and layer norm after the
//                 attention and after the feed-forward sublayer  (eqs. 5-8)
//   subarea enc.  an LSTM fed each round with the embedded features of the agent's chosen node
//                 (its start first); its cell state is the decoder's query (section IV-B, IV-C)
//   decoder       additive attention a'_j = v^T tanh(W_r r_j + W_q c)                 (eq. 9)
//   guidance      a''_j = gamma a'_j + (1 - gamma) mean_{k in P_j} a'_k for candidates (eq. 10)
//                 nobody holds; a candidate another robot holds keeps a'_j (guide_held = false,
//                 policy format 2; format 1 guided every candidate, as the paper writes it)
//   policy        softmax over the candidates and the lazy node                        (eq. 11)
// Exact saving: the last encoder block is computed only for the rows the decoder and heuristic
// guidance read (candidates, their potential nodes, the lazy node); keys and values still span
// every node, so the decision is the same as with the full block.

#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <type_traits>
#include <vector>

#include "dodge/core/rng.hpp"
#include "dodge/policy/environment.hpp"
#include "dodge/policy/layers.hpp"
#include "dodge/policy/worker_pool.hpp"

namespace dodge::policy {

struct PolicyConfig {
  int d = 64;            // width of every embedding
  int d_ff = 128;        // hidden width of the feed-forward sublayers (not in the paper)
  int blocks = 3;        // self-attention blocks of the area encoder
  int max_robots = 20;   // C_l
  bool use_apf = true;   // w feature (ablation switch)
  bool use_hg = true;    // heuristic guidance (ablation switch)
  double gamma = 0.2;    // eq. (10)
  int lookahead = 2;     // f of eq. (10)
  int lookahead_side = 0;  // when positive, f from the grid's size instead (EnvConfig)
  // Eq. (10) also for candidates another robot holds. Off (format 2): such a candidate is scored
  // by its own a'. Its potential nodes are the free cells beyond it, so guidance scored a cell
  // whose claim is an overlap by cells it leads to; with the weights trained that way (format 1),
  // turning this off took the overlap on 20 20x20 terrains from 2.4-11.0% to none and the ratio
  // from 1.07-1.25 to 1.07-1.18 (README, "The learned policy on its own").
  bool guide_held = false;
  TurnOrder turn_order = TurnOrder::kIds;  // who acts next within a round (EnvConfig, format 4)
  // The lazy node may be chosen while a candidate nobody holds is open (the paper; files before
  // format 5). Off, a robot with such a candidate claims one (DecisionStep::decide): with the
  // episode 284800 weights, 61 of 300 validation plans at 20x20 got smaller and none larger
  // (README, "Lazy only when enclosed").
  bool lazy_with_free = true;
  // Compute the last encoder block only for the rows the decoder reads (same decisions, less
  // work); off computes it for every node, for benchmarks and the equivalence test.
  bool rows_only_last_block = true;
  int featureDim() const { return kPositionFeatures + max_robots + 1; }
  EnvConfig envConfig(bool training_horizon) const;
};

// All learnable tensors, views into one flat buffer in forEachTensor's order (llm.c's layout).
// The same struct holds gradients and Adam moments. Copies copy the buffer and view their own.
template <typename T>
struct PolicyParams {
  MatrixMap<T> embed_w{nullptr, 0, 0};  // [F×d] area embedding
  RowVectorMap<T> embed_b{nullptr, 0};
  std::vector<EncoderBlockParams<T>> blocks;
  MatrixMap<T> sub_w{nullptr, 0, 0};  // [F×d] subarea embedding (the LSTM's input)
  RowVectorMap<T> sub_b{nullptr, 0};
  MatrixMap<T> lstm_wx{nullptr, 0, 0}, lstm_wh{nullptr, 0, 0};  // [d×4d]
  RowVectorMap<T> lstm_b{nullptr, 0};                          // [1×4d]
  MatrixMap<T> dec_wr{nullptr, 0, 0}, dec_wq{nullptr, 0, 0};    // [d×d] W_r, W_q of eq. (9)
  VectorMap<T> dec_v{nullptr, 0};                               // [d] v of eq. (9)

  PolicyParams() = default;
  PolicyParams(const PolicyParams& other);
  PolicyParams(PolicyParams&& other) noexcept;
  PolicyParams& operator=(const PolicyParams& other);
  PolicyParams& operator=(PolicyParams&& other) noexcept;
  ~PolicyParams() = default;

  // Sizes every tensor for `config`, all zeros.
  void resize(const PolicyConfig& config);
  void setZero() { buffer_.setZero(); }
  // Xavier-uniform weights, zero biases, layer-norm gains 1, LSTM forget-gate bias 1.
  void initialize(const PolicyConfig& config, Rng& rng);
  // Every value of every tensor, in forEachTensor's order, with zeros between tensors where
  // alignment pads them: the one array that gradient sums, clipping and the optimizer walk.
  std::span<T> values() { return {buffer_.data(), static_cast<std::size_t>(buffer_.size())}; }
  std::span<const T> values() const { return {buffer_.data(), static_cast<std::size_t>(buffer_.size())}; }
  // Visits every tensor in a fixed order: fn(name, data pointer, value count, shape).
  template <typename Fn>
  void forEachTensor(Fn&& fn);
  template <typename Fn>
  void forEachTensor(Fn&& fn) const;
  // Values of the tensors, padding excluded.
  std::size_t valueCount() const;

 private:
  // Visits every view in forEachTensor's order: fn(name, view, rows, cols), the shape from the
  // sizes below.
  template <typename Fn>
  void eachView(Fn&& fn);
  // Points every view into buffer_ (null views when it is empty).
  void place();
  // Back to no tensors (what a move leaves behind).
  void clear();

  Index features_ = 0, d_ = 0, d_ff_ = 0;
  Vector<T> buffer_;  // Eigen-aligned, like a Matrix's own storage
};

// What one decision reads, built from the environment; buffers are reused between decisions.
template <typename T>
struct Observation {
  Matrix<T> features;               // [N×F] node features of V_s^t as this agent sees them
  std::vector<int> candidates;      // C_i^t, ascending; action k < K is candidates[k], K is lazy
  std::vector<std::uint8_t> candidate_free;  // [K] 1 where no robot held the candidate
  std::vector<int> potential_begin; // [K+1] CSR offsets into potential
  std::vector<int> potential;       // P_j of each candidate (node ids)
  std::vector<int> rows;            // nodes the decoder reads, padded to a multiple of kRowBucket
  std::vector<int> candidate_row;   // [K] index into rows
  std::vector<int> potential_row;   // index into rows for each entry of potential
  int lazy_row = 0;
  int used_rows = 0;                // rows before padding
  std::vector<int> row_of_node;     // scratch [N], -1 between builds
  int actions() const { return static_cast<int>(candidates.size()) + 1; }
  int lazyAction() const { return static_cast<int>(candidates.size()); }
  // The node an action stands for.
  int node(int action, int lazy_node) const {
    return action == lazyAction() ? lazy_node : candidates[static_cast<std::size_t>(action)];
  }
};
// Row lists are padded to a multiple of this, so one set of row-sized buffers serves a bucket.
inline constexpr int kRowBucket = 32;

template <typename T>
void observe(const CoverageEnv& env, int robot, const PolicyConfig& config, Observation<T>& obs);

template <typename T>
struct LstmState {
  RowVector<T> h, c;
  void reset(int d) {
    h.setZero(d);
    c.setZero(d);
  }
};

// One network evaluation at a time; owns every buffer it needs.
template <typename T>
class PolicyNet {
 public:
  explicit PolicyNet(const PolicyConfig& config);
  const PolicyConfig& config() const { return config_; }

  // Threads for forward() and backward() (1, the default: the calling thread alone). The
  // results are bit for bit the same for any count (worker_pool.hpp); measured, 2 threads take a
  // decision on 2402 nodes from 50 ms to 28, and change nothing up to 401 nodes (products too
  // small to split).
  // Throws std::invalid_argument below 1.
  void setThreads(int threads);
  int threads() const { return pool_ ? pool_->threads() : 1; }

  // Logits and probabilities over obs's actions (candidates, then lazy), with `query` the
  // agent's LSTM cell state.
  void forward(const PolicyParams<T>& p, const Observation<T>& obs, RowVectorIn<T> query);
  // [actions()] views into buffers sized once for the largest action count.
  auto logits() const { return logits_.head(actions_); }
  auto probs() const { return probs_.head(actions_); }
  int actions() const { return static_cast<int>(actions_); }
  // [actions()] 0, 1, ...: the policy softmaxes over every action of the observation.
  RowList actionList() const { return {all_actions_.data(), static_cast<std::size_t>(actions_)}; }

  // After forward() on the same arguments: dlogits [actions] -> grad +=, dquery +=.
  void backward(const PolicyParams<T>& p, const Observation<T>& obs, RowVectorIn<T> query, VectorIn<T> dlogits,
                PolicyParams<T>& grad, RowVectorOut<T> dquery);

  // The subarea encoder's step: feeds the features of a node (all zeros for the lazy node).
  void subareaStep(const PolicyParams<T>& p, RowVectorIn<T> node_features, const LstmState<T>& prev,
                   LstmState<T>& next, LstmCache<T>& cache, RowVector<T>& input) const;
  // dnext (h and c) -> dprev +=, grad +=.
  void subareaStepBackward(const PolicyParams<T>& p, RowVectorIn<T> node_features, const LstmState<T>& prev,
                           LstmCache<T>& cache, const RowVector<T>& input, RowVectorIn<T> dh, RowVectorIn<T> dc,
                           LstmState<T>& dprev, PolicyParams<T>& grad) const;

 private:
  void sizeFor(Index nodes, Index rows);

  PolicyConfig config_;
  std::unique_ptr<WorkerPool> pool_;  // none: one thread
  Index nodes_ = -1;
  std::vector<Matrix<T>> h_;  // h_[b] input of block b; h_[0] the embedding
  std::vector<EncoderBlockCache<T>> cache_;  // all blocks but the last (and the last, all rows)
  // Everything sized by the decoder's row count M, one set per row bucket, made the first time a
  // bucket is met: after that the decision loop allocates nothing.
  struct RowBuffers {
    EncoderBlockCache<T> last;    // the last block on M rows
    Matrix<T> top, dtop;          // [M×d] its output rows (obs.rows) and their gradient
    AdditiveAttentionCache<T> dec;
    Vector<T> scores, dscores;    // [M]
  };
  std::vector<std::unique_ptr<RowBuffers>> by_bucket_;
  RowBuffers* rows_ = nullptr;
  Matrix<T> full_top_;        // [N×d] the last block over every node (rows_only_last_block off)
  Matrix<T> dfull_top_;
  Vector<T> logits_, probs_;  // capacity N + 1, first actions_ used
  std::vector<int> all_actions_;  // 0 to N
  Index actions_ = 0;
  // backward scratch
  std::vector<Matrix<T>> dh_;
  Matrix<T> no_dx_;
  mutable RowVector<T> dinput_;
};

template <typename T>
template <typename Fn>
void PolicyParams<T>::eachView(Fn&& fn) {
  const Index f = features_;
  const Index d = d_;
  fn("embed.w", embed_w, f, d);
  fn("embed.b", embed_b, 1, d);
  for (std::size_t b = 0; b < blocks.size(); ++b) {
    const std::string pre = "block" + std::to_string(b) + ".";
    blocks[b].eachView(d, d_ff_, [&](const char* name, auto& view, Index rows, Index cols) { fn(pre + name, view, rows, cols); });
  }
  fn("sub.w", sub_w, f, d);
  fn("sub.b", sub_b, 1, d);
  fn("lstm.wx", lstm_wx, d, 4 * d);
  fn("lstm.wh", lstm_wh, d, 4 * d);
  fn("lstm.b", lstm_b, 1, 4 * d);
  fn("dec.wr", dec_wr, d, d);
  fn("dec.wq", dec_wq, d, d);
  fn("dec.v", dec_v, d, 1);
}

template <typename T>
template <typename Fn>
void PolicyParams<T>::forEachTensor(Fn&& fn) {
  eachView([&](const std::string& name, auto& view, Index rows, Index cols) {
    using View = std::remove_reference_t<decltype(view)>;
    const std::vector<int> shape = View::IsVectorAtCompileTime
                                       ? std::vector<int>{static_cast<int>(rows * cols)}
                                       : std::vector<int>{static_cast<int>(rows), static_cast<int>(cols)};
    fn(name, view.data(), static_cast<std::size_t>(view.size()), shape);
  });
}

template <typename T>
template <typename Fn>
void PolicyParams<T>::forEachTensor(Fn&& fn) const {
  const_cast<PolicyParams<T>*>(this)->forEachTensor(
      [&](const std::string& name, T* data, std::size_t size, const std::vector<int>& shape) {
        fn(name, static_cast<const T*>(data), size, shape);
      });
}

}  // namespace dodge::policy
