#pragma once
// The layers of the policy network (paper section IV): linear embedding, layer normalisation,
// single-head self-attention (eqs. 5-8), feed-forward sublayer, the area-encoder block built from
// them, the LSTM cell of the subarea encoder, the decoder's additive attention (eq. 9, Bahdanau
// et al. 2015 / pointer networks) and the masked softmax over the allowed actions (eq. 11).
//
// Each layer is a pair of free functions xxxForward / xxxBackward (as in llm.c), templated on the
// scalar T and instantiated for float (the policy) and double (the gradient checks).
//
// Conventions, for every function here:
// - Features are rows: Y = X W + b, one node per row of a RowMajor matrix. The paper writes W x,
//   so a weight here is the transpose of the paper's.
// - The caller owns and sizes every buffer: outputs to the shape given in the comment, caches with
//   their resize(...) once. Forward and backward then allocate nothing and throw nothing; shapes
//   are checked only by assertions (debug builds).
// - Outputs of a forward are overwritten. Every gradient a backward writes, of a parameter or of
//   an input, is ACCUMULATED (+=): zero them before the first backward, then sum over decisions.
// - No output may alias an input. A backward takes the same inputs and the cache its forward used
//   (the forward's inputs must still hold their values).
// - Functions with a cache (or EncoderBlockParams) deduce T from it; the others are called as
//   linearForward<float>(...).
// - `rows` lists are indices into the node rows (repeats allowed); a "Rows" variant computes only
//   those query rows, row r of its result being row rows[r] of the full layer's result.

// GCC 12 with AVX-512 (-march=native on such a CPU) reports a false -Wmaybe-uninitialized inside
// its own intrinsics headers once Eigen's reductions are inlined (GCC bug 105593). The state that
// counts is the one where those headers are read, so it is set around the first include of Eigen.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
#include <Eigen/Core>
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif

#include <initializer_list>
#include <new>
#include <span>
#include <type_traits>

namespace dodge::policy {

using Index = Eigen::Index;

template <typename T>
using Matrix = Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
template <typename T>
using Vector = Eigen::Matrix<T, Eigen::Dynamic, 1>;
template <typename T>
using RowVector = Eigen::Matrix<T, 1, Eigen::Dynamic>;

// Argument types. A Matrix, a block of rows or columns, or a row binds without a copy; a type with
// another layout (a ColMajor matrix) would make Eigen copy into a temporary, which allocates.
// type_identity keeps T out of deduction so those conversions are allowed.
template <typename T>
using MatrixIn = Eigen::Ref<const Matrix<std::type_identity_t<T>>>;
template <typename T>
using MatrixOut = Eigen::Ref<Matrix<std::type_identity_t<T>>>;
template <typename T>
using RowVectorIn = Eigen::Ref<const RowVector<std::type_identity_t<T>>>;
template <typename T>
using RowVectorOut = Eigen::Ref<RowVector<std::type_identity_t<T>>>;
template <typename T>
using VectorIn = Eigen::Ref<const Vector<std::type_identity_t<T>>>;
template <typename T>
using VectorOut = Eigen::Ref<Vector<std::type_identity_t<T>>>;
using RowList = std::span<const int>;

// A parameter tensor: a view into one flat buffer that holds every parameter (llm.c's layout),
// so that gradient sums, clipping and the optimizer are one loop over that buffer. Each view
// starts on Eigen's alignment, as a tensor allocated on its own does, so Eigen computes with it
// exactly as with a Matrix.
template <typename T>
using MatrixMap = Eigen::Map<Matrix<T>, Eigen::AlignedMax>;
template <typename T>
using RowVectorMap = Eigen::Map<RowVector<T>, Eigen::AlignedMax>;
template <typename T>
using VectorMap = Eigen::Map<Vector<T>, Eigen::AlignedMax>;

// Places parameter views one after another in a flat buffer, each on Eigen's alignment (the
// values between two views are padding, kept at zero). On no buffer (nullptr) it only counts.
template <typename T>
class ParamLayout {
 public:
  explicit ParamLayout(T* base) : base_(base) {}
  // Views rows x cols values (a vector view takes rows * cols).
  template <typename View>
  void place(View& view, Index rows, Index cols) {
    T* at = base_ == nullptr ? nullptr : base_ + used_;
    if constexpr (View::IsVectorAtCompileTime) {
      new (&view) View(at, rows * cols);  // Eigen's way to re-point a Map
    } else {
      new (&view) View(at, rows, cols);
    }
    used_ += (rows * cols + kAlign - 1) / kAlign * kAlign;
  }
  // Values placed so far, padding included.
  Index size() const { return used_; }

 private:
  static constexpr Index kAlign = EIGEN_MAX_ALIGN_BYTES > 0 ? EIGEN_MAX_ALIGN_BYTES / static_cast<Index>(sizeof(T)) : 1;
  T* base_;
  Index used_ = 0;
};

inline constexpr double kLayerNormEps = 1e-5;

// ---- Linear ------------------------------------------------------------------------------------
// Y[N×out] = X[N×in] W[in×out] + b[1×out].
template <typename T>
void linearForward(MatrixIn<T> x, MatrixIn<T> w, RowVectorIn<T> b, MatrixOut<T> y);
// dY[N×out] -> dX[N×in] +=, dW[in×out] +=, db[1×out] +=. Pass an empty (0×0) dX to skip the input
// gradient (the embedding of raw features needs none).
template <typename T>
void linearBackward(MatrixIn<T> dy, MatrixIn<T> x, MatrixIn<T> w, MatrixOut<T> dx, MatrixOut<T> dw,
                    RowVectorOut<T> db);

// ---- Layer normalisation (Ba et al. 2016), over each row ---------------------------------------
// y = (x - mean) / sqrt(var + kLayerNormEps) * gain + bias, var the biased variance of the row.
template <typename T>
struct LayerNormCache {
  Vector<T> mean;  // [N]
  Vector<T> rstd;  // [N] 1 / sqrt(var + eps)
  void resize(Index n) {
    mean.resize(n);
    rstd.resize(n);
  }
};
// X[N×d], gain[1×d], bias[1×d] -> Y[N×d]; cache sized for N.
template <typename T>
void layerNormForward(MatrixIn<T> x, RowVectorIn<T> gain, RowVectorIn<T> bias, MatrixOut<T> y,
                      LayerNormCache<T>& cache);
// dY[N×d], the forward's X -> dX[N×d] +=, dgain[1×d] +=, dbias[1×d] +=.
template <typename T>
void layerNormBackward(MatrixIn<T> dy, MatrixIn<T> x, RowVectorIn<T> gain, const LayerNormCache<T>& cache,
                       MatrixOut<T> dx, RowVectorOut<T> dgain, RowVectorOut<T> dbias);

// ---- Single-head self-attention, eqs. (5)-(8) --------------------------------------------------
// Q = H W^Q, K = H W^K, V = H W^V; U = Q K^T / sqrt(d); A = row softmax(U); Out = A V.
// M is the number of query rows (N for the full layer, rows.size() for the Rows variant).
template <typename T>
struct AttentionCache {
  Matrix<T> hq;      // [M×d] the query rows of H (Rows variant only)
  Matrix<T> q;       // [M×d]
  Matrix<T> k, v;    // [N×d]
  Matrix<T> a;       // [M×N] attention weights a_ij, eq. (7)
  Matrix<T> da;      // [M×N] backward scratch: dA, then dU / sqrt(d)
  Matrix<T> dq;      // [M×d] backward scratch
  Matrix<T> dk, dv;  // [N×d] backward scratch
  Matrix<T> dhq;     // [M×d] backward scratch (Rows variant only)
  void resize(Index n_queries, Index n_nodes, Index d) {
    hq.resize(n_queries, d);
    q.resize(n_queries, d);
    k.resize(n_nodes, d);
    v.resize(n_nodes, d);
    a.resize(n_queries, n_nodes);
    da.resize(n_queries, n_nodes);
    dq.resize(n_queries, d);
    dk.resize(n_nodes, d);
    dv.resize(n_nodes, d);
    dhq.resize(n_queries, d);
  }
};
// H[N×d], W^Q, W^K, W^V [d×d] -> Out[N×d]; cache sized (N, N, d).
template <typename T>
void selfAttentionForward(MatrixIn<T> h, MatrixIn<T> wq, MatrixIn<T> wk, MatrixIn<T> wv, MatrixOut<T> out,
                          AttentionCache<T>& cache);
// dOut[N×d] -> dH[N×d] +=, dW^Q, dW^K, dW^V [d×d] +=.
template <typename T>
void selfAttentionBackward(MatrixIn<T> dout, MatrixIn<T> h, MatrixIn<T> wq, MatrixIn<T> wk, MatrixIn<T> wv,
                           AttentionCache<T>& cache, MatrixOut<T> dh, MatrixOut<T> dwq, MatrixOut<T> dwk,
                           MatrixOut<T> dwv);
// Only the query rows `rows` [M]; keys and values still over all N rows. H[N×d] -> Out[M×d];
// cache sized (M, N, d).
template <typename T>
void selfAttentionRowsForward(MatrixIn<T> h, RowList rows, MatrixIn<T> wq, MatrixIn<T> wk, MatrixIn<T> wv,
                              MatrixOut<T> out, AttentionCache<T>& cache);
// dOut[M×d] -> dH[N×d] +=, dW^Q, dW^K, dW^V [d×d] +=.
template <typename T>
void selfAttentionRowsBackward(MatrixIn<T> dout, MatrixIn<T> h, RowList rows, MatrixIn<T> wq, MatrixIn<T> wk,
                               MatrixIn<T> wv, AttentionCache<T>& cache, MatrixOut<T> dh, MatrixOut<T> dwq,
                               MatrixOut<T> dwk, MatrixOut<T> dwv);

// ---- Feed-forward sublayer: Y = relu(X W1 + b1) W2 + b2 ----------------------------------------
template <typename T>
struct FeedForwardCache {
  Matrix<T> hidden;   // [N×d_ff] relu(X W1 + b1)
  Matrix<T> dhidden;  // [N×d_ff] backward scratch
  void resize(Index n, Index d_ff) {
    hidden.resize(n, d_ff);
    dhidden.resize(n, d_ff);
  }
};
// X[N×d], W1[d×d_ff], b1[1×d_ff], W2[d_ff×d], b2[1×d] -> Y[N×d]; cache sized (N, d_ff).
template <typename T>
void feedForwardForward(MatrixIn<T> x, MatrixIn<T> w1, RowVectorIn<T> b1, MatrixIn<T> w2, RowVectorIn<T> b2,
                        MatrixOut<T> y, FeedForwardCache<T>& cache);
// dY[N×d] -> dX[N×d] +=, dW1, db1, dW2, db2 +=.
template <typename T>
void feedForwardBackward(MatrixIn<T> dy, MatrixIn<T> x, MatrixIn<T> w1, MatrixIn<T> w2, FeedForwardCache<T>& cache,
                         MatrixOut<T> dx, MatrixOut<T> dw1, RowVectorOut<T> db1, MatrixOut<T> dw2,
                         RowVectorOut<T> db2);

// ---- Area-encoder block (section IV-A) ----------------------------------------------------------
// H1 = layerNorm1(H + selfAttention(H)); H2 = layerNorm2(H1 + feedForward(H1)).
// The same struct holds the parameters and their gradients: views into a flat buffer that its
// owner lays out with eachView.
template <typename T>
struct EncoderBlockParams {
  MatrixMap<T> wq{nullptr, 0, 0}, wk{nullptr, 0, 0}, wv{nullptr, 0, 0};  // [d×d] W^Q, W^K, W^V, eq. (5)
  MatrixMap<T> w1{nullptr, 0, 0};  // [d×d_ff]
  MatrixMap<T> w2{nullptr, 0, 0};  // [d_ff×d]
  RowVectorMap<T> b1{nullptr, 0};  // [1×d_ff]
  RowVectorMap<T> b2{nullptr, 0}, ln1_gain{nullptr, 0}, ln1_bias{nullptr, 0}, ln2_gain{nullptr, 0},
      ln2_bias{nullptr, 0};  // [1×d]
  // Visits every tensor in a fixed order (the policy file's): fn(name, view, rows, cols) with
  // the shape the view is to have.
  template <typename Fn>
  void eachView(Index d, Index d_ff, Fn&& fn) {
    fn("wq", wq, d, d);
    fn("wk", wk, d, d);
    fn("wv", wv, d, d);
    fn("ln1.gain", ln1_gain, 1, d);
    fn("ln1.bias", ln1_bias, 1, d);
    fn("ff.w1", w1, d, d_ff);
    fn("ff.b1", b1, 1, d_ff);
    fn("ff.w2", w2, d_ff, d);
    fn("ff.b2", b2, 1, d);
    fn("ln2.gain", ln2_gain, 1, d);
    fn("ln2.bias", ln2_bias, 1, d);
  }
};
template <typename T>
struct EncoderBlockCache {
  AttentionCache<T> attn;
  LayerNormCache<T> ln1, ln2;
  FeedForwardCache<T> ff;
  Matrix<T> s1;   // [M×d] H + selfAttention(H), the input of layerNorm1
  Matrix<T> h1;   // [M×d]
  Matrix<T> s2;   // [M×d] H1 + feedForward(H1), the input of layerNorm2
  Matrix<T> ds;   // [M×d] backward scratch: dS2, then dS1
  Matrix<T> dh1;  // [M×d] backward scratch
  // M query rows (N for encoderBlockForward, rows.size() for the Rows variant) over N nodes.
  void resize(Index n_queries, Index n_nodes, Index d, Index d_ff) {
    attn.resize(n_queries, n_nodes, d);
    ln1.resize(n_queries);
    ln2.resize(n_queries);
    ff.resize(n_queries, d_ff);
    for (Matrix<T>* m : {&s1, &h1, &s2, &ds, &dh1}) m->resize(n_queries, d);
  }
};
// H[N×d] -> H2[N×d]; cache sized (N, N, d, d_ff).
template <typename T>
void encoderBlockForward(MatrixIn<T> h, const EncoderBlockParams<T>& p, MatrixOut<T> out,
                         EncoderBlockCache<T>& cache);
// dH2[N×d] -> dH[N×d] +=, every tensor of grad +=.
template <typename T>
void encoderBlockBackward(MatrixIn<T> dout, MatrixIn<T> h, const EncoderBlockParams<T>& p,
                          EncoderBlockCache<T>& cache, MatrixOut<T> dh, EncoderBlockParams<T>& grad);
// The last block, for the rows the decoder reads: H[N×d] -> H2[M×d]; cache sized (M, N, d, d_ff).
template <typename T>
void encoderBlockRowsForward(MatrixIn<T> h, RowList rows, const EncoderBlockParams<T>& p, MatrixOut<T> out,
                             EncoderBlockCache<T>& cache);
// dH2[M×d] -> dH[N×d] +=, every tensor of grad +=.
template <typename T>
void encoderBlockRowsBackward(MatrixIn<T> dout, MatrixIn<T> h, RowList rows, const EncoderBlockParams<T>& p,
                              EncoderBlockCache<T>& cache, MatrixOut<T> dh, EncoderBlockParams<T>& grad);

// ---- LSTM cell (subarea encoder, section IV-B) --------------------------------------------------
// [i f g o] = x Wx + h_prev Wh + b, i, f, o through a sigmoid and g through tanh;
// c = f∘c_prev + i∘g; h = o∘tanh(c). The decoder's query is c (section IV-C).
template <typename T>
struct LstmCache {
  RowVector<T> gates;     // [1×4d] i, f, g, o after their activations
  RowVector<T> tanh_c;    // [1×d]
  RowVector<T> dgates;    // [1×4d] backward scratch: gradient of the pre-activations
  RowVector<T> dc_total;  // [1×d] backward scratch
  void resize(Index d) {
    gates.resize(4 * d);
    tanh_c.resize(d);
    dgates.resize(4 * d);
    dc_total.resize(d);
  }
};
// x[1×in], h_prev[1×d], c_prev[1×d], Wx[in×4d], Wh[d×4d], b[1×4d] -> h[1×d], c[1×d]; cache sized d.
template <typename T>
void lstmCellForward(RowVectorIn<T> x, RowVectorIn<T> h_prev, RowVectorIn<T> c_prev, MatrixIn<T> wx,
                     MatrixIn<T> wh, RowVectorIn<T> b, RowVectorOut<T> h, RowVectorOut<T> c, LstmCache<T>& cache);
// dh, dc [1×d] (upstream gradients of h and of c) -> dx[1×in] +=, dh_prev, dc_prev [1×d] +=,
// dWx[in×4d] +=, dWh[d×4d] +=, db[1×4d] +=.
template <typename T>
void lstmCellBackward(RowVectorIn<T> dh, RowVectorIn<T> dc, RowVectorIn<T> x, RowVectorIn<T> h_prev,
                      RowVectorIn<T> c_prev, MatrixIn<T> wx, MatrixIn<T> wh, LstmCache<T>& cache, RowVectorOut<T> dx,
                      RowVectorOut<T> dh_prev, RowVectorOut<T> dc_prev, MatrixOut<T> dwx, MatrixOut<T> dwh,
                      RowVectorOut<T> db);

// ---- Additive attention of the decoder, eq. (9) -------------------------------------------------
// score_j = v^T tanh(r_j W_r + q W_q) for each reference row r_j; q is the query (the LSTM's c).
// M is the number of scored rows (N, or rows.size() for the Rows variant).
template <typename T>
struct AdditiveAttentionCache {
  Matrix<T> rg;       // [M×d] the scored rows of R (Rows variant only)
  RowVector<T> qw;    // [1×d] q W_q
  Matrix<T> t;        // [M×d] tanh(R W_r + q W_q)
  Matrix<T> dpre;     // [M×d] backward scratch: gradient of the tanh's argument
  Matrix<T> drg;      // [M×d] backward scratch (Rows variant only)
  RowVector<T> dqw;   // [1×d] backward scratch
  void resize(Index n_rows, Index d) {
    rg.resize(n_rows, d);
    qw.resize(d);
    t.resize(n_rows, d);
    dpre.resize(n_rows, d);
    drg.resize(n_rows, d);
    dqw.resize(d);
  }
};
// R[N×d], q[1×d], W_r, W_q [d×d], v[d] -> scores[N]; cache sized (N, d).
template <typename T>
void additiveAttentionForward(MatrixIn<T> r, RowVectorIn<T> q, MatrixIn<T> wr, MatrixIn<T> wq, VectorIn<T> v,
                              VectorOut<T> scores, AdditiveAttentionCache<T>& cache);
// dscores[N] -> dR[N×d] +=, dq[1×d] +=, dW_r, dW_q [d×d] +=, dv[d] +=.
template <typename T>
void additiveAttentionBackward(VectorIn<T> dscores, MatrixIn<T> r, RowVectorIn<T> q, MatrixIn<T> wr,
                               MatrixIn<T> wq, VectorIn<T> v, AdditiveAttentionCache<T>& cache, MatrixOut<T> dr,
                               RowVectorOut<T> dq, MatrixOut<T> dwr, MatrixOut<T> dwq, VectorOut<T> dv);
// Only the rows `rows` [M] of R[N×d] -> scores[M]; cache sized (M, d).
template <typename T>
void additiveAttentionRowsForward(MatrixIn<T> r, RowList rows, RowVectorIn<T> q, MatrixIn<T> wr, MatrixIn<T> wq,
                                  VectorIn<T> v, VectorOut<T> scores, AdditiveAttentionCache<T>& cache);
// dscores[M] -> dR[N×d] +=, dq, dW_r, dW_q, dv +=. (R's rows are read from the cache's copy.)
template <typename T>
void additiveAttentionRowsBackward(VectorIn<T> dscores, MatrixIn<T> r, RowList rows, RowVectorIn<T> q,
                                   MatrixIn<T> wr, MatrixIn<T> wq, VectorIn<T> v, AdditiveAttentionCache<T>& cache,
                                   MatrixOut<T> dr, RowVectorOut<T> dq, MatrixOut<T> dwr, MatrixOut<T> dwq,
                                   VectorOut<T> dv);

// ---- Masked softmax, eq. (11) -------------------------------------------------------------------
// logits[N], allowed[K] (distinct, K >= 1) -> p[N]: softmax over logits[allowed], 0 elsewhere.
template <typename T>
void maskedSoftmaxForward(VectorIn<T> logits, RowList allowed, VectorOut<T> p);
// Gradient of coef * log p[action] with respect to the logits, p from maskedSoftmaxForward and
// action one of `allowed`: dlogits[j] += coef * ([j == action] - p[j]) for j in allowed.
template <typename T>
void logProbBackward(VectorIn<T> p, RowList allowed, Index action, std::type_identity_t<T> coef,
                     VectorOut<T> dlogits);
// Gradient of coef * log sum_{a in labels} p[a] (the probability of choosing any of `labels`, a
// non-empty subset of `allowed`): dlogits[j] += coef * (q[j] - p[j]) for j in allowed, where q is p
// on the labels renormalised to sum 1 (uniform on them if their probability underflows to 0).
// Returns sum_{a in labels} p[a].
template <typename T>
T labelSetBackward(VectorIn<T> p, RowList allowed, RowList labels, std::type_identity_t<T> coef, VectorOut<T> dlogits);

}  // namespace dodge::policy
