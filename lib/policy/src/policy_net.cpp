#include "dodge/policy/policy_net.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <string>

namespace dodge::policy {

EnvConfig PolicyConfig::envConfig(bool training_horizon) const {
  EnvConfig c;
  c.max_robots = max_robots;
  c.use_apf = use_apf;
  c.lookahead = lookahead;
  c.lookahead_side = lookahead_side;
  c.turn_order = turn_order;
  c.training_horizon = training_horizon;
  return c;
}

template <typename T>
PolicyParams<T>::PolicyParams(const PolicyParams& other)
    : blocks(other.blocks.size()), features_(other.features_), d_(other.d_), d_ff_(other.d_ff_), buffer_(other.buffer_) {
  place();
}

template <typename T>
PolicyParams<T>::PolicyParams(PolicyParams&& other) noexcept
    : blocks(other.blocks.size()),
      features_(other.features_),
      d_(other.d_),
      d_ff_(other.d_ff_),
      buffer_(std::move(other.buffer_)) {
  place();
  other.clear();
}

template <typename T>
PolicyParams<T>& PolicyParams<T>::operator=(const PolicyParams& other) {
  if (this != &other) *this = PolicyParams(other);
  return *this;
}

template <typename T>
PolicyParams<T>& PolicyParams<T>::operator=(PolicyParams&& other) noexcept {
  if (this == &other) return *this;
  blocks.resize(other.blocks.size());
  features_ = other.features_;
  d_ = other.d_;
  d_ff_ = other.d_ff_;
  buffer_ = std::move(other.buffer_);
  place();
  other.clear();
  return *this;
}

template <typename T>
void PolicyParams<T>::clear() {
  blocks.clear();
  features_ = d_ = d_ff_ = 0;
  buffer_.resize(0);
  place();
}

template <typename T>
void PolicyParams<T>::place() {
  ParamLayout<T> layout(buffer_.size() > 0 ? buffer_.data() : nullptr);
  eachView([&](const std::string&, auto& view, Index rows, Index cols) { layout.place(view, rows, cols); });
}

template <typename T>
void PolicyParams<T>::resize(const PolicyConfig& config) {
  features_ = config.featureDim();
  d_ = config.d;
  d_ff_ = config.d_ff;
  blocks.resize(static_cast<std::size_t>(config.blocks));
  ParamLayout<T> count(nullptr);
  eachView([&](const std::string&, auto& view, Index rows, Index cols) { count.place(view, rows, cols); });
  buffer_.setZero(count.size());
  place();
}

template <typename T>
std::size_t PolicyParams<T>::valueCount() const {
  std::size_t total = 0;
  forEachTensor([&](const std::string&, const T*, std::size_t n, const std::vector<int>&) { total += n; });
  return total;
}

template <typename T>
void PolicyParams<T>::initialize(const PolicyConfig& config, Rng& rng) {
  resize(config);
  forEachTensor([&](const std::string& name, T* data, std::size_t n, const std::vector<int>& shape) {
    const bool gain = name.find(".gain") != std::string::npos;
    if (gain) {
      std::fill(data, data + n, T(1));
      return;
    }
    const bool weight = shape.size() == 2 || name == "dec.v";
    if (!weight) return;  // biases stay 0
    const double fan_in = shape[0];
    const double fan_out = shape.size() == 2 ? shape[1] : 1.0;
    const double a = std::sqrt(6.0 / (fan_in + fan_out));
    for (std::size_t i = 0; i < n; ++i) data[i] = static_cast<T>((2.0 * rng.unit() - 1.0) * a);
  });
  // A forget-gate bias of 1 keeps the subarea memory from fading at the start of training.
  lstm_b.segment(config.d, config.d).setConstant(T(1));
}

template <typename T>
void observe(const CoverageEnv& env, int robot, const PolicyConfig& config, Observation<T>& obs) {
  const int n = env.nodes();
  const int f = env.featureDim();
  if (obs.features.rows() != n || obs.features.cols() != f) obs.features.resize(n, f);
  if constexpr (std::is_same_v<T, float>) {
    env.features(robot, std::span<float>(obs.features.data(), static_cast<std::size_t>(n) * static_cast<std::size_t>(f)));
  } else {
    std::vector<float> row(static_cast<std::size_t>(f));
    for (int node = 0; node < n; ++node) {
      env.nodeFeatures(robot, node, row);
      for (int k = 0; k < f; ++k) obs.features(node, k) = static_cast<T>(row[static_cast<std::size_t>(k)]);
    }
  }
  env.candidates(robot, obs.candidates);
  obs.candidate_free.clear();
  for (int cell : obs.candidates) obs.candidate_free.push_back(env.holders(cell) == 0 ? 1 : 0);
  obs.potential_begin.clear();
  obs.potential.clear();
  static thread_local std::vector<int> reach;
  for (int cell : obs.candidates) {
    obs.potential_begin.push_back(static_cast<int>(obs.potential.size()));
    // No potential nodes: the candidate keeps its own score (forward() below).
    if (config.use_hg && (config.guide_held || env.holders(cell) == 0)) {
      env.potentialNodes(robot, cell, reach);
      obs.potential.insert(obs.potential.end(), reach.begin(), reach.end());
    }
  }
  obs.potential_begin.push_back(static_cast<int>(obs.potential.size()));

  obs.row_of_node.resize(static_cast<std::size_t>(n), -1);
  obs.rows.clear();
  const auto rowOf = [&](int node) {
    int& r = obs.row_of_node[static_cast<std::size_t>(node)];
    if (r < 0) {
      r = static_cast<int>(obs.rows.size());
      obs.rows.push_back(node);
    }
    return r;
  };
  obs.candidate_row.clear();
  for (int cell : obs.candidates) obs.candidate_row.push_back(rowOf(cell));
  obs.potential_row.clear();
  for (int node : obs.potential) obs.potential_row.push_back(rowOf(node));
  obs.lazy_row = rowOf(env.lazyNode());
  obs.used_rows = static_cast<int>(obs.rows.size());
  for (int node : obs.rows) obs.row_of_node[static_cast<std::size_t>(node)] = -1;
  // Padding repeats the lazy node; padded rows get no gradient because nothing reads them.
  while (obs.rows.size() % kRowBucket != 0) obs.rows.push_back(env.lazyNode());
}

template <typename T>
PolicyNet<T>::PolicyNet(const PolicyConfig& config) : config_(config) {
  h_.resize(static_cast<std::size_t>(config.blocks));
  dh_.resize(static_cast<std::size_t>(config.blocks));
  cache_.resize(static_cast<std::size_t>(config.blocks));
}

template <typename T>
void PolicyNet<T>::setThreads(int threads) {
  if (threads < 1) throw std::invalid_argument("PolicyNet: threads must be at least 1, found " + std::to_string(threads));
  pool_ = threads == 1 ? nullptr : std::make_unique<WorkerPool>(threads);
}

template <typename T>
void PolicyNet<T>::sizeFor(Index nodes, Index rows) {
  const Index d = config_.d;
  if (nodes != nodes_) {
    for (std::size_t b = 0; b < h_.size(); ++b) {
      h_[b].resize(nodes, d);
      dh_[b].resize(nodes, d);
    }
    for (std::size_t b = 0; b + 1 < cache_.size(); ++b) cache_[b].resize(nodes, nodes, d, config_.d_ff);
    if (!config_.rows_only_last_block) {
      cache_.back().resize(nodes, nodes, d, config_.d_ff);
      full_top_.resize(nodes, d);
      dfull_top_.resize(nodes, d);
    }
    logits_.resize(nodes + 1);
    probs_.resize(nodes + 1);
    all_actions_.resize(static_cast<std::size_t>(nodes) + 1);
    std::iota(all_actions_.begin(), all_actions_.end(), 0);
    by_bucket_.clear();
    nodes_ = nodes;
  }
  const auto bucket = static_cast<std::size_t>(rows / kRowBucket);
  if (by_bucket_.size() <= bucket) by_bucket_.resize(bucket + 1);
  auto& slot = by_bucket_[bucket];
  if (!slot) {
    slot = std::make_unique<RowBuffers>();
    if (config_.rows_only_last_block) slot->last.resize(rows, nodes, d, config_.d_ff);
    slot->top.resize(rows, d);
    slot->dtop.resize(rows, d);
    slot->dec.resize(rows, d);
    slot->scores.resize(rows);
    slot->dscores.resize(rows);
  }
  rows_ = slot.get();
}

template <typename T>
void PolicyNet<T>::forward(const PolicyParams<T>& p, const Observation<T>& obs, RowVectorIn<T> query) {
  const PoolScope threads(pool_.get());
  const Index n = obs.features.rows();
  sizeFor(n, static_cast<Index>(obs.rows.size()));
  const std::size_t last = h_.size() - 1;
  linearForward<T>(obs.features, p.embed_w, p.embed_b, h_[0]);
  for (std::size_t b = 0; b < last; ++b) encoderBlockForward(h_[b], p.blocks[b], h_[b + 1], cache_[b]);
  if (config_.rows_only_last_block) {
    encoderBlockRowsForward(h_[last], obs.rows, p.blocks[last], rows_->top, rows_->last);
  } else {
    encoderBlockForward(h_[last], p.blocks[last], full_top_, cache_[last]);
    for (std::size_t r = 0; r < obs.rows.size(); ++r) rows_->top.row(static_cast<Index>(r)) = full_top_.row(obs.rows[r]);
  }
  additiveAttentionForward(rows_->top, query, p.dec_wr, p.dec_wq, p.dec_v, rows_->scores, rows_->dec);

  const int k_count = static_cast<int>(obs.candidates.size());
  actions_ = k_count + 1;
  const T gamma = static_cast<T>(config_.gamma);
  for (int k = 0; k < k_count; ++k) {
    const T own = rows_->scores(obs.candidate_row[static_cast<std::size_t>(k)]);
    const int b0 = obs.potential_begin[static_cast<std::size_t>(k)];
    const int b1 = obs.potential_begin[static_cast<std::size_t>(k) + 1];
    if (!config_.use_hg || b1 == b0) {
      logits_(k) = own;
      continue;
    }
    T sum = 0;
    for (int j = b0; j < b1; ++j) sum += rows_->scores(obs.potential_row[static_cast<std::size_t>(j)]);
    logits_(k) = gamma * own + (T(1) - gamma) * sum / static_cast<T>(b1 - b0);
  }
  logits_(k_count) = rows_->scores(obs.lazy_row);  // no guidance on the lazy node
  maskedSoftmaxForward<T>(logits_.head(actions_), actionList(), probs_.head(actions_));  // eq. (11)
}

template <typename T>
void PolicyNet<T>::backward(const PolicyParams<T>& p, const Observation<T>& obs, RowVectorIn<T> query,
                            VectorIn<T> dlogits, PolicyParams<T>& grad, RowVectorOut<T> dquery) {
  const PoolScope threads(pool_.get());
  const int k_count = static_cast<int>(obs.candidates.size());
  const T gamma = static_cast<T>(config_.gamma);
  rows_->dscores.setZero();
  for (int k = 0; k < k_count; ++k) {
    const T g = dlogits(k);
    const int row = obs.candidate_row[static_cast<std::size_t>(k)];
    const int b0 = obs.potential_begin[static_cast<std::size_t>(k)];
    const int b1 = obs.potential_begin[static_cast<std::size_t>(k) + 1];
    if (!config_.use_hg || b1 == b0) {
      rows_->dscores(row) += g;
      continue;
    }
    rows_->dscores(row) += gamma * g;
    const T share = (T(1) - gamma) * g / static_cast<T>(b1 - b0);
    for (int j = b0; j < b1; ++j) rows_->dscores(obs.potential_row[static_cast<std::size_t>(j)]) += share;
  }
  rows_->dscores(obs.lazy_row) += dlogits(k_count);

  const std::size_t last = h_.size() - 1;
  rows_->dtop.setZero();
  additiveAttentionBackward(rows_->dscores, rows_->top, query, p.dec_wr, p.dec_wq, p.dec_v, rows_->dec, rows_->dtop,
                            dquery, grad.dec_wr, grad.dec_wq, grad.dec_v);
  dh_[last].setZero();
  if (config_.rows_only_last_block) {
    encoderBlockRowsBackward(rows_->dtop, h_[last], obs.rows, p.blocks[last], rows_->last, dh_[last], grad.blocks[last]);
  } else {
    dfull_top_.setZero();
    for (std::size_t r = 0; r < obs.rows.size(); ++r) dfull_top_.row(obs.rows[r]) += rows_->dtop.row(static_cast<Index>(r));
    encoderBlockBackward(dfull_top_, h_[last], p.blocks[last], cache_[last], dh_[last], grad.blocks[last]);
  }
  for (std::size_t b = last; b-- > 0;) {
    dh_[b].setZero();
    encoderBlockBackward(dh_[b + 1], h_[b], p.blocks[b], cache_[b], dh_[b], grad.blocks[b]);
  }
  linearBackward<T>(dh_[0], obs.features, p.embed_w, no_dx_, grad.embed_w, grad.embed_b);
}

template <typename T>
void PolicyNet<T>::subareaStep(const PolicyParams<T>& p, RowVectorIn<T> node_features, const LstmState<T>& prev,
                               LstmState<T>& next, LstmCache<T>& cache, RowVector<T>& input) const {
  const Index d = config_.d;
  if (input.size() != d) input.resize(d);
  if (cache.gates.size() != 4 * d) cache.resize(d);
  if (next.h.size() != d) next.reset(static_cast<int>(d));
  input.noalias() = node_features * p.sub_w;
  input += p.sub_b;
  lstmCellForward(RowVectorIn<T>(input), prev.h, prev.c, p.lstm_wx, p.lstm_wh, p.lstm_b, next.h, next.c, cache);
}

template <typename T>
void PolicyNet<T>::subareaStepBackward(const PolicyParams<T>& p, RowVectorIn<T> node_features,
                                       const LstmState<T>& prev, LstmCache<T>& cache, const RowVector<T>& input,
                                       RowVectorIn<T> dh, RowVectorIn<T> dc, LstmState<T>& dprev,
                                       PolicyParams<T>& grad) const {
  if (dinput_.size() != config_.d) dinput_.resize(config_.d);
  dinput_.setZero();
  lstmCellBackward(dh, dc, RowVectorIn<T>(input), prev.h, prev.c, p.lstm_wx, p.lstm_wh, cache, dinput_, dprev.h,
                   dprev.c, grad.lstm_wx, grad.lstm_wh, grad.lstm_b);
  grad.sub_w.noalias() += node_features.transpose() * dinput_;
  grad.sub_b += dinput_;
}

template struct PolicyParams<float>;
template struct PolicyParams<double>;
template class PolicyNet<float>;
template class PolicyNet<double>;
template void observe<float>(const CoverageEnv&, int, const PolicyConfig&, Observation<float>&);
template void observe<double>(const CoverageEnv&, int, const PolicyConfig&, Observation<double>&);

}  // namespace dodge::policy
