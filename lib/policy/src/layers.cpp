#include "dodge/policy/layers.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>
#include <type_traits>

#include "dodge/policy/worker_pool.hpp"

namespace dodge::policy {
namespace {

// Eigen's matrix product packs blocks of its operands into buffers of at most rows×depth and
// depth×cols scalars: on the stack up to EIGEN_STACK_ALLOCATION_LIMIT (128 KiB), from malloc on
// every call above it (e.g. Q K^T with 601 nodes). Tiling the product so that no tile passes the
// limit keeps it allocation-free at the same speed (measured: N = 601, d = 64, float and double).
// Each output tile sums its depth blocks in order, so a tile's result is the same whichever
// thread of the PoolScope's pool computes it; small products stay on the calling thread.
// task(i) for i in [0, n): on the PoolScope's pool when the work is worth threads, else inline.
template <typename Task>
void runTasks(int n, bool worth_threads, Task& task) {
  WorkerPool* pool = PoolScope::current();
  if (pool != nullptr && worth_threads) {
    pool->run(n, task);
  } else {
    for (int i = 0; i < n; ++i) task(i);
  }
}

template <typename Dst, typename Lhs, typename Rhs>
void product(Dst&& dst, const Lhs& lhs, const Rhs& rhs, bool accumulate) {
  using Scalar = typename std::decay_t<Dst>::Scalar;
  constexpr Index kTileScalars = EIGEN_STACK_ALLOCATION_LIMIT / sizeof(Scalar);
  // Multiply-adds below which threads cost more than they save: measured, 401 nodes (20x20) was
  // slower on 2 threads with 2^20, and 2402 nodes gains as much with 2^24.
  constexpr Index kParallelWork = Index{1} << 24;
  const Index rows = lhs.rows();
  const Index cols = rhs.cols();
  const Index depth = lhs.cols();
  assert(dst.rows() == rows && dst.cols() == cols && rhs.rows() == depth);
  if (depth == 0) {
    if (!accumulate) dst.setZero();
    return;
  }
  const Index kc = std::min<Index>(depth, 256);
  const Index tile = std::max<Index>(kTileScalars / kc, 8);
  const Index row_tiles = (rows + tile - 1) / tile;
  const Index col_tiles = (cols + tile - 1) / tile;
  auto one_tile = [&](int t) {
    const Index i0 = (t / col_tiles) * tile;
    const Index j0 = (t % col_tiles) * tile;
    const Index mm = std::min(tile, rows - i0);
    const Index nn = std::min(tile, cols - j0);
    auto block = dst.block(i0, j0, mm, nn);
    for (Index k0 = 0; k0 < depth; k0 += kc) {
      const Index kk = std::min(kc, depth - k0);
      if (accumulate || k0 > 0) {
        block.noalias() += lhs.block(i0, k0, mm, kk) * rhs.block(k0, j0, kk, nn);
      } else {
        block.noalias() = lhs.block(i0, k0, mm, kk) * rhs.block(k0, j0, kk, nn);
      }
    }
  };
  runTasks(static_cast<int>(row_tiles * col_tiles), rows * cols * depth >= kParallelWork, one_tile);
}

// dst = lhs rhs
template <typename Dst, typename Lhs, typename Rhs>
void multiply(Dst&& dst, const Lhs& lhs, const Rhs& rhs) {
  product(dst, lhs, rhs, false);
}

// dst += lhs rhs
template <typename Dst, typename Lhs, typename Rhs>
void multiplyAdd(Dst&& dst, const Lhs& lhs, const Rhs& rhs) {
  product(dst, lhs, rhs, true);
}

// dst.row(r) = src.row(rows[r]) ...
template <typename T>
void gatherRows(MatrixIn<T> src, RowList rows, Matrix<T>& dst) {
  assert(dst.rows() == static_cast<Index>(rows.size()) && dst.cols() == src.cols());
  for (std::size_t r = 0; r < rows.size(); ++r) dst.row(static_cast<Index>(r)) = src.row(rows[r]);
}

// ... and back: dst.row(rows[r]) += src.row(r), so repeated rows add up.
template <typename T>
void scatterAddRows(MatrixIn<T> src, RowList rows, MatrixOut<T> dst) {
  assert(src.rows() == static_cast<Index>(rows.size()) && dst.cols() == src.cols());
  for (std::size_t r = 0; r < rows.size(); ++r) dst.row(rows[r]) += src.row(static_cast<Index>(r));
}

// Row u becomes softmax(scale * u), eq. (7); the row maximum is subtracted first.
template <typename Row, typename T>
void softmaxRow(Row&& u, T scale) {
  auto row = u.array();
  const T top = row.maxCoeff();
  row = ((row - top) * scale).exp();
  row /= row.sum();
}

// Scores, softmax and output once cache.q holds the query rows (eqs. 6-8), a block of query rows
// at a time: each block's scores are still in cache when its softmax and its output read them
// (the whole [M×N] matrix is 23 MB at 2402 nodes). The blocks are as many rows as the output
// product's tiles, so each tile of Out sums the same depth blocks in the same order, and every
// weight a_ij still lands in c.a for the backward pass.
template <typename T>
void attentionCoreForward(MatrixIn<T> h, MatrixIn<T> wk, MatrixIn<T> wv, MatrixOut<T> out, AttentionCache<T>& c) {
  assert(c.k.rows() == h.rows() && c.a.cols() == h.rows() && c.a.rows() == c.q.rows());
  assert(out.rows() == c.q.rows() && out.cols() == wv.cols());
  multiply(c.k, h, wk);
  multiply(c.v, h, wv);
  constexpr Index kBlock = 128;
  const Index m = c.q.rows();
  const Index n = c.k.rows();
  const T scale = T(1) / std::sqrt(static_cast<T>(c.q.cols()));
  auto block = [&](int b) {
    const PoolScope alone(nullptr);  // this block's products stay on the thread that runs it
    const Index i0 = b * kBlock;
    const Index rows = std::min(kBlock, m - i0);
    auto a = c.a.middleRows(i0, rows);
    multiply(a, c.q.middleRows(i0, rows), c.k.transpose());
    for (Index i = 0; i < rows; ++i) softmaxRow(a.row(i), scale);
    multiply(out.middleRows(i0, rows), a, c.v);
  };
  // Threads for the same amount of work as in product().
  runTasks(static_cast<int>((m + kBlock - 1) / kBlock), 2 * m * n * c.q.cols() >= (Index{1} << 24), block);
}

// Leaves dQ in c.dq; accumulates the K and V paths into dH, dW^K, dW^V.
template <typename T>
void attentionCoreBackward(MatrixIn<T> dout, MatrixIn<T> h, MatrixIn<T> wk, MatrixIn<T> wv, AttentionCache<T>& c,
                           MatrixOut<T> dh, MatrixOut<T> dwk, MatrixOut<T> dwv) {
  const T scale = T(1) / std::sqrt(static_cast<T>(c.q.cols()));
  multiply(c.da, dout, c.v.transpose());  // dA
  multiply(c.dv, c.a.transpose(), dout);
  for (Index i = 0; i < c.a.rows(); ++i) {  // softmax backward; da becomes dU / sqrt(d)
    const auto a = c.a.row(i).array();
    auto g = c.da.row(i).array();
    const T dot = (a * g).sum();
    g = scale * a * (g - dot);
  }
  multiply(c.dq, c.da, c.k);
  multiply(c.dk, c.da.transpose(), c.q);
  multiplyAdd(dwk, h.transpose(), c.dk);
  multiplyAdd(dwv, h.transpose(), c.dv);
  multiplyAdd(dh, c.dk, wk.transpose());
  multiplyAdd(dh, c.dv, wv.transpose());
}

// Scores of the rows of r (all of them, or the gathered ones), eq. (9).
template <typename T>
void additiveCoreForward(MatrixIn<T> r, RowVectorIn<T> q, MatrixIn<T> wr, MatrixIn<T> wq, VectorIn<T> v,
                         VectorOut<T> scores, AdditiveAttentionCache<T>& c) {
  assert(c.t.rows() == r.rows() && c.t.cols() == wr.cols() && scores.size() == r.rows());
  c.qw.noalias() = q * wq;
  multiply(c.t, r, wr);
  for (Index i = 0; i < c.t.rows(); ++i) c.t.row(i).array() = (c.t.row(i) + c.qw).array().tanh();
  scores.noalias() = c.t * v;
}

template <typename T>
void additiveCoreBackward(VectorIn<T> dscores, MatrixIn<T> r, RowVectorIn<T> q, MatrixIn<T> wr, MatrixIn<T> wq,
                          VectorIn<T> v, AdditiveAttentionCache<T>& c, MatrixOut<T> dr, RowVectorOut<T> dq,
                          MatrixOut<T> dwr, MatrixOut<T> dwq, VectorOut<T> dv) {
  dv.noalias() += c.t.transpose() * dscores;
  const auto v_row = v.transpose().array();
  for (Index i = 0; i < c.t.rows(); ++i) {
    c.dpre.row(i).array() = dscores(i) * v_row * (T(1) - c.t.row(i).array().square());
  }
  multiplyAdd(dwr, r.transpose(), c.dpre);
  multiplyAdd(dr, c.dpre, wr.transpose());
  c.dqw = c.dpre.colwise().sum();
  dwq.noalias() += q.transpose() * c.dqw;
  dq.noalias() += c.dqw * wq.transpose();
}

// The block after the attention: LN1, feed-forward with its skip connection, LN2. Reads c.s1.
template <typename T>
void encoderTailForward(const EncoderBlockParams<T>& p, MatrixOut<T> out, EncoderBlockCache<T>& c) {
  layerNormForward<T>(c.s1, p.ln1_gain, p.ln1_bias, c.h1, c.ln1);
  feedForwardForward<T>(c.h1, p.w1, p.b1, p.w2, p.b2, c.s2, c.ff);
  c.s2 += c.h1;
  layerNormForward<T>(c.s2, p.ln2_gain, p.ln2_bias, out, c.ln2);
}

// Leaves dS1 in c.ds.
template <typename T>
void encoderTailBackward(MatrixIn<T> dout, const EncoderBlockParams<T>& p, EncoderBlockCache<T>& c,
                         EncoderBlockParams<T>& g) {
  c.ds.setZero();
  layerNormBackward<T>(dout, c.s2, p.ln2_gain, c.ln2, c.ds, g.ln2_gain, g.ln2_bias);
  c.dh1 = c.ds;  // the skip connection
  feedForwardBackward<T>(c.ds, c.h1, p.w1, p.w2, c.ff, c.dh1, g.w1, g.b1, g.w2, g.b2);
  c.ds.setZero();
  layerNormBackward<T>(c.dh1, c.s1, p.ln1_gain, c.ln1, c.ds, g.ln1_gain, g.ln1_bias);
}

}  // namespace

// ---- Linear ------------------------------------------------------------------------------------

template <typename T>
void linearForward(MatrixIn<T> x, MatrixIn<T> w, RowVectorIn<T> b, MatrixOut<T> y) {
  assert(b.size() == w.cols());
  multiply(y, x, w);
  y.rowwise() += b;
}

template <typename T>
void linearBackward(MatrixIn<T> dy, MatrixIn<T> x, MatrixIn<T> w, MatrixOut<T> dx, MatrixOut<T> dw,
                    RowVectorOut<T> db) {
  if (dx.size() != 0) multiplyAdd(dx, dy, w.transpose());
  multiplyAdd(dw, x.transpose(), dy);
  db += dy.colwise().sum();
}

// ---- Layer normalisation -----------------------------------------------------------------------

template <typename T>
void layerNormForward(MatrixIn<T> x, RowVectorIn<T> gain, RowVectorIn<T> bias, MatrixOut<T> y,
                      LayerNormCache<T>& cache) {
  assert(y.rows() == x.rows() && y.cols() == x.cols() && cache.mean.size() == x.rows());
  const T eps = static_cast<T>(kLayerNormEps);
  for (Index i = 0; i < x.rows(); ++i) {
    const auto xr = x.row(i).array();
    const T mean = xr.mean();
    const T rstd = T(1) / std::sqrt((xr - mean).square().mean() + eps);
    y.row(i).array() = (xr - mean) * rstd * gain.array() + bias.array();
    cache.mean(i) = mean;
    cache.rstd(i) = rstd;
  }
}

template <typename T>
void layerNormBackward(MatrixIn<T> dy, MatrixIn<T> x, RowVectorIn<T> gain, const LayerNormCache<T>& cache,
                       MatrixOut<T> dx, RowVectorOut<T> dgain, RowVectorOut<T> dbias) {
  for (Index i = 0; i < x.rows(); ++i) {
    const T rstd = cache.rstd(i);
    const auto dyr = dy.row(i).array();
    const auto xhat = (x.row(i).array() - cache.mean(i)) * rstd;
    const auto dxhat = dyr * gain.array();
    const T mean_dxhat = dxhat.mean();
    const T mean_dxhat_xhat = (dxhat * xhat).mean();
    dx.row(i).array() += rstd * (dxhat - mean_dxhat - xhat * mean_dxhat_xhat);
    dgain.array() += dyr * xhat;
    dbias.array() += dyr;
  }
}

// ---- Self-attention ----------------------------------------------------------------------------

template <typename T>
void selfAttentionForward(MatrixIn<T> h, MatrixIn<T> wq, MatrixIn<T> wk, MatrixIn<T> wv, MatrixOut<T> out,
                          AttentionCache<T>& cache) {
  multiply(cache.q, h, wq);
  attentionCoreForward<T>(h, wk, wv, out, cache);
}

template <typename T>
void selfAttentionBackward(MatrixIn<T> dout, MatrixIn<T> h, MatrixIn<T> wq, MatrixIn<T> wk, MatrixIn<T> wv,
                           AttentionCache<T>& cache, MatrixOut<T> dh, MatrixOut<T> dwq, MatrixOut<T> dwk,
                           MatrixOut<T> dwv) {
  attentionCoreBackward<T>(dout, h, wk, wv, cache, dh, dwk, dwv);
  multiplyAdd(dwq, h.transpose(), cache.dq);
  multiplyAdd(dh, cache.dq, wq.transpose());
}

template <typename T>
void selfAttentionRowsForward(MatrixIn<T> h, RowList rows, MatrixIn<T> wq, MatrixIn<T> wk, MatrixIn<T> wv,
                              MatrixOut<T> out, AttentionCache<T>& cache) {
  gatherRows<T>(h, rows, cache.hq);
  multiply(cache.q, cache.hq, wq);
  attentionCoreForward<T>(h, wk, wv, out, cache);
}

template <typename T>
void selfAttentionRowsBackward(MatrixIn<T> dout, MatrixIn<T> h, RowList rows, MatrixIn<T> wq, MatrixIn<T> wk,
                               MatrixIn<T> wv, AttentionCache<T>& cache, MatrixOut<T> dh, MatrixOut<T> dwq,
                               MatrixOut<T> dwk, MatrixOut<T> dwv) {
  attentionCoreBackward<T>(dout, h, wk, wv, cache, dh, dwk, dwv);
  multiplyAdd(dwq, cache.hq.transpose(), cache.dq);
  multiply(cache.dhq, cache.dq, wq.transpose());
  scatterAddRows<T>(cache.dhq, rows, dh);
}

// ---- Feed-forward ------------------------------------------------------------------------------

template <typename T>
void feedForwardForward(MatrixIn<T> x, MatrixIn<T> w1, RowVectorIn<T> b1, MatrixIn<T> w2, RowVectorIn<T> b2,
                        MatrixOut<T> y, FeedForwardCache<T>& cache) {
  assert(cache.hidden.rows() == x.rows() && cache.hidden.cols() == w1.cols());
  linearForward<T>(x, w1, b1, cache.hidden);
  cache.hidden.array() = cache.hidden.array().max(T(0));
  linearForward<T>(cache.hidden, w2, b2, y);
}

template <typename T>
void feedForwardBackward(MatrixIn<T> dy, MatrixIn<T> x, MatrixIn<T> w1, MatrixIn<T> w2, FeedForwardCache<T>& cache,
                         MatrixOut<T> dx, MatrixOut<T> dw1, RowVectorOut<T> db1, MatrixOut<T> dw2,
                         RowVectorOut<T> db2) {
  multiply(cache.dhidden, dy, w2.transpose());
  multiplyAdd(dw2, cache.hidden.transpose(), dy);
  db2 += dy.colwise().sum();
  cache.dhidden.array() *= (cache.hidden.array() > T(0)).template cast<T>();  // relu'
  linearBackward<T>(cache.dhidden, x, w1, dx, dw1, db1);
}

// ---- Encoder block -----------------------------------------------------------------------------

template <typename T>
void encoderBlockForward(MatrixIn<T> h, const EncoderBlockParams<T>& p, MatrixOut<T> out,
                         EncoderBlockCache<T>& cache) {
  selfAttentionForward<T>(h, p.wq, p.wk, p.wv, cache.s1, cache.attn);
  cache.s1 += h;
  encoderTailForward<T>(p, out, cache);
}

template <typename T>
void encoderBlockBackward(MatrixIn<T> dout, MatrixIn<T> h, const EncoderBlockParams<T>& p,
                          EncoderBlockCache<T>& cache, MatrixOut<T> dh, EncoderBlockParams<T>& grad) {
  encoderTailBackward<T>(dout, p, cache, grad);
  dh += cache.ds;  // the skip connection
  selfAttentionBackward<T>(cache.ds, h, p.wq, p.wk, p.wv, cache.attn, dh, grad.wq, grad.wk, grad.wv);
}

template <typename T>
void encoderBlockRowsForward(MatrixIn<T> h, RowList rows, const EncoderBlockParams<T>& p, MatrixOut<T> out,
                             EncoderBlockCache<T>& cache) {
  selfAttentionRowsForward<T>(h, rows, p.wq, p.wk, p.wv, cache.s1, cache.attn);
  cache.s1 += cache.attn.hq;
  encoderTailForward<T>(p, out, cache);
}

template <typename T>
void encoderBlockRowsBackward(MatrixIn<T> dout, MatrixIn<T> h, RowList rows, const EncoderBlockParams<T>& p,
                              EncoderBlockCache<T>& cache, MatrixOut<T> dh, EncoderBlockParams<T>& grad) {
  encoderTailBackward<T>(dout, p, cache, grad);
  scatterAddRows<T>(cache.ds, rows, dh);  // the skip connection
  selfAttentionRowsBackward<T>(cache.ds, h, rows, p.wq, p.wk, p.wv, cache.attn, dh, grad.wq, grad.wk, grad.wv);
}

// ---- LSTM cell ---------------------------------------------------------------------------------

template <typename T>
void lstmCellForward(RowVectorIn<T> x, RowVectorIn<T> h_prev, RowVectorIn<T> c_prev, MatrixIn<T> wx,
                     MatrixIn<T> wh, RowVectorIn<T> b, RowVectorOut<T> h, RowVectorOut<T> c, LstmCache<T>& cache) {
  const Index d = h_prev.size();
  assert(cache.gates.size() == 4 * d && wx.cols() == 4 * d && wh.rows() == d && wh.cols() == 4 * d);
  auto& z = cache.gates;
  z.noalias() = x * wx;
  z.noalias() += h_prev * wh;
  z += b;
  z.head(2 * d).array() = z.head(2 * d).array().logistic();  // i, f
  z.segment(2 * d, d).array() = z.segment(2 * d, d).array().tanh();  // g
  z.tail(d).array() = z.tail(d).array().logistic();  // o
  c.array() = z.segment(d, d).array() * c_prev.array() + z.head(d).array() * z.segment(2 * d, d).array();
  cache.tanh_c.array() = c.array().tanh();
  h.array() = z.tail(d).array() * cache.tanh_c.array();
}

template <typename T>
void lstmCellBackward(RowVectorIn<T> dh, RowVectorIn<T> dc, RowVectorIn<T> x, RowVectorIn<T> h_prev,
                      RowVectorIn<T> c_prev, MatrixIn<T> wx, MatrixIn<T> wh, LstmCache<T>& cache, RowVectorOut<T> dx,
                      RowVectorOut<T> dh_prev, RowVectorOut<T> dc_prev, MatrixOut<T> dwx, MatrixOut<T> dwh,
                      RowVectorOut<T> db) {
  const Index d = dh.size();
  const auto i = cache.gates.head(d).array();
  const auto f = cache.gates.segment(d, d).array();
  const auto g = cache.gates.segment(2 * d, d).array();
  const auto o = cache.gates.tail(d).array();
  const auto tanh_c = cache.tanh_c.array();
  cache.dc_total.array() = dc.array() + dh.array() * o * (T(1) - tanh_c.square());
  const auto dct = cache.dc_total.array();
  auto& dz = cache.dgates;  // gradient of the pre-activations
  dz.head(d).array() = dct * g * i * (T(1) - i);
  dz.segment(d, d).array() = dct * c_prev.array() * f * (T(1) - f);
  dz.segment(2 * d, d).array() = dct * i * (T(1) - g.square());
  dz.tail(d).array() = dh.array() * tanh_c * o * (T(1) - o);
  dc_prev.array() += dct * f;
  dwx.noalias() += x.transpose() * dz;
  dwh.noalias() += h_prev.transpose() * dz;
  db += dz;
  dx.noalias() += dz * wx.transpose();
  dh_prev.noalias() += dz * wh.transpose();
}

// ---- Additive attention ------------------------------------------------------------------------

template <typename T>
void additiveAttentionForward(MatrixIn<T> r, RowVectorIn<T> q, MatrixIn<T> wr, MatrixIn<T> wq, VectorIn<T> v,
                              VectorOut<T> scores, AdditiveAttentionCache<T>& cache) {
  additiveCoreForward<T>(r, q, wr, wq, v, scores, cache);
}

template <typename T>
void additiveAttentionBackward(VectorIn<T> dscores, MatrixIn<T> r, RowVectorIn<T> q, MatrixIn<T> wr,
                               MatrixIn<T> wq, VectorIn<T> v, AdditiveAttentionCache<T>& cache, MatrixOut<T> dr,
                               RowVectorOut<T> dq, MatrixOut<T> dwr, MatrixOut<T> dwq, VectorOut<T> dv) {
  additiveCoreBackward<T>(dscores, r, q, wr, wq, v, cache, dr, dq, dwr, dwq, dv);
}

template <typename T>
void additiveAttentionRowsForward(MatrixIn<T> r, RowList rows, RowVectorIn<T> q, MatrixIn<T> wr, MatrixIn<T> wq,
                                  VectorIn<T> v, VectorOut<T> scores, AdditiveAttentionCache<T>& cache) {
  gatherRows<T>(r, rows, cache.rg);
  additiveCoreForward<T>(cache.rg, q, wr, wq, v, scores, cache);
}

template <typename T>
void additiveAttentionRowsBackward(VectorIn<T> dscores, MatrixIn<T> r, RowList rows, RowVectorIn<T> q,
                                   MatrixIn<T> wr, MatrixIn<T> wq, VectorIn<T> v, AdditiveAttentionCache<T>& cache,
                                   MatrixOut<T> dr, RowVectorOut<T> dq, MatrixOut<T> dwr, MatrixOut<T> dwq,
                                   VectorOut<T> dv) {
  (void)r;  // the gathered rows in the cache stand in for it
  cache.drg.setZero();
  additiveCoreBackward<T>(dscores, cache.rg, q, wr, wq, v, cache, cache.drg, dq, dwr, dwq, dv);
  scatterAddRows<T>(cache.drg, rows, dr);
}

// ---- Masked softmax ----------------------------------------------------------------------------

template <typename T>
void maskedSoftmaxForward(VectorIn<T> logits, RowList allowed, VectorOut<T> p) {
  assert(!allowed.empty() && p.size() == logits.size());
  T top = -std::numeric_limits<T>::infinity();
  for (int j : allowed) top = std::max(top, logits(j));
  p.setZero();
  T sum = 0;
  for (int j : allowed) {
    p(j) = std::exp(logits(j) - top);
    sum += p(j);
  }
  // Divided, not multiplied by 1 / sum: one rounding per probability, the policy as trained.
  for (int j : allowed) p(j) /= sum;
}

template <typename T>
void logProbBackward(VectorIn<T> p, RowList allowed, Index action, std::type_identity_t<T> coef,
                     VectorOut<T> dlogits) {
  for (int j : allowed) dlogits(j) -= coef * p(j);
  dlogits(action) += coef;
}

template <typename T>
T labelSetBackward(VectorIn<T> p, RowList allowed, RowList labels, std::type_identity_t<T> coef, VectorOut<T> dlogits) {
  T mass = 0;
  for (int a : labels) mass += p(a);
  for (int j : allowed) dlogits(j) -= coef * p(j);
  const T n = static_cast<T>(labels.size());
  for (int a : labels) dlogits(a) += mass > T(0) ? coef * p(a) / mass : coef / n;
  return mass;
}

#define DODGE_INSTANTIATE_LAYERS(T)                                                                                  \
  template void linearForward<T>(MatrixIn<T>, MatrixIn<T>, RowVectorIn<T>, MatrixOut<T>);                            \
  template void linearBackward<T>(MatrixIn<T>, MatrixIn<T>, MatrixIn<T>, MatrixOut<T>, MatrixOut<T>,                 \
                                  RowVectorOut<T>);                                                                  \
  template void layerNormForward<T>(MatrixIn<T>, RowVectorIn<T>, RowVectorIn<T>, MatrixOut<T>, LayerNormCache<T>&);  \
  template void layerNormBackward<T>(MatrixIn<T>, MatrixIn<T>, RowVectorIn<T>, const LayerNormCache<T>&,             \
                                     MatrixOut<T>, RowVectorOut<T>, RowVectorOut<T>);                                \
  template void selfAttentionForward<T>(MatrixIn<T>, MatrixIn<T>, MatrixIn<T>, MatrixIn<T>, MatrixOut<T>,            \
                                        AttentionCache<T>&);                                                         \
  template void selfAttentionBackward<T>(MatrixIn<T>, MatrixIn<T>, MatrixIn<T>, MatrixIn<T>, MatrixIn<T>,            \
                                         AttentionCache<T>&, MatrixOut<T>, MatrixOut<T>, MatrixOut<T>,               \
                                         MatrixOut<T>);                                                              \
  template void selfAttentionRowsForward<T>(MatrixIn<T>, RowList, MatrixIn<T>, MatrixIn<T>, MatrixIn<T>,             \
                                            MatrixOut<T>, AttentionCache<T>&);                                       \
  template void selfAttentionRowsBackward<T>(MatrixIn<T>, MatrixIn<T>, RowList, MatrixIn<T>, MatrixIn<T>,            \
                                             MatrixIn<T>, AttentionCache<T>&, MatrixOut<T>, MatrixOut<T>,            \
                                             MatrixOut<T>, MatrixOut<T>);                                            \
  template void feedForwardForward<T>(MatrixIn<T>, MatrixIn<T>, RowVectorIn<T>, MatrixIn<T>, RowVectorIn<T>,         \
                                      MatrixOut<T>, FeedForwardCache<T>&);                                           \
  template void feedForwardBackward<T>(MatrixIn<T>, MatrixIn<T>, MatrixIn<T>, MatrixIn<T>, FeedForwardCache<T>&,     \
                                       MatrixOut<T>, MatrixOut<T>, RowVectorOut<T>, MatrixOut<T>, RowVectorOut<T>);  \
  template void encoderBlockForward<T>(MatrixIn<T>, const EncoderBlockParams<T>&, MatrixOut<T>,                      \
                                       EncoderBlockCache<T>&);                                                       \
  template void encoderBlockBackward<T>(MatrixIn<T>, MatrixIn<T>, const EncoderBlockParams<T>&,                      \
                                        EncoderBlockCache<T>&, MatrixOut<T>, EncoderBlockParams<T>&);                \
  template void encoderBlockRowsForward<T>(MatrixIn<T>, RowList, const EncoderBlockParams<T>&, MatrixOut<T>,         \
                                           EncoderBlockCache<T>&);                                                   \
  template void encoderBlockRowsBackward<T>(MatrixIn<T>, MatrixIn<T>, RowList, const EncoderBlockParams<T>&,         \
                                            EncoderBlockCache<T>&, MatrixOut<T>, EncoderBlockParams<T>&);            \
  template void lstmCellForward<T>(RowVectorIn<T>, RowVectorIn<T>, RowVectorIn<T>, MatrixIn<T>, MatrixIn<T>,         \
                                   RowVectorIn<T>, RowVectorOut<T>, RowVectorOut<T>, LstmCache<T>&);                 \
  template void lstmCellBackward<T>(RowVectorIn<T>, RowVectorIn<T>, RowVectorIn<T>, RowVectorIn<T>, RowVectorIn<T>,  \
                                    MatrixIn<T>, MatrixIn<T>, LstmCache<T>&, RowVectorOut<T>, RowVectorOut<T>,       \
                                    RowVectorOut<T>, MatrixOut<T>, MatrixOut<T>, RowVectorOut<T>);                   \
  template void additiveAttentionForward<T>(MatrixIn<T>, RowVectorIn<T>, MatrixIn<T>, MatrixIn<T>, VectorIn<T>,      \
                                            VectorOut<T>, AdditiveAttentionCache<T>&);                               \
  template void additiveAttentionBackward<T>(VectorIn<T>, MatrixIn<T>, RowVectorIn<T>, MatrixIn<T>, MatrixIn<T>,     \
                                             VectorIn<T>, AdditiveAttentionCache<T>&, MatrixOut<T>, RowVectorOut<T>, \
                                             MatrixOut<T>, MatrixOut<T>, VectorOut<T>);                              \
  template void additiveAttentionRowsForward<T>(MatrixIn<T>, RowList, RowVectorIn<T>, MatrixIn<T>, MatrixIn<T>,      \
                                                VectorIn<T>, VectorOut<T>, AdditiveAttentionCache<T>&);              \
  template void additiveAttentionRowsBackward<T>(VectorIn<T>, MatrixIn<T>, RowList, RowVectorIn<T>, MatrixIn<T>,     \
                                                 MatrixIn<T>, VectorIn<T>, AdditiveAttentionCache<T>&, MatrixOut<T>, \
                                                 RowVectorOut<T>, MatrixOut<T>, MatrixOut<T>, VectorOut<T>);         \
  template void maskedSoftmaxForward<T>(VectorIn<T>, RowList, VectorOut<T>);                                         \
  template void logProbBackward<T>(VectorIn<T>, RowList, Index, std::type_identity_t<T>, VectorOut<T>);              \
  template T labelSetBackward<T>(VectorIn<T>, RowList, RowList, std::type_identity_t<T>, VectorOut<T>);

DODGE_INSTANTIATE_LAYERS(float)
DODGE_INSTANTIATE_LAYERS(double)

#undef DODGE_INSTANTIATE_LAYERS

}  // namespace dodge::policy
