#include "dodge/policy/layers.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "dodge/core/rng.hpp"

// ---- Allocation counter -------------------------------------------------------------------------
// The forward and backward passes must not allocate. With glibc the test binary interposes malloc
// (every operator new and Eigen allocation goes through it) and counts calls while a window is
// open. Sanitizers bring their own malloc, so there the check is compiled out and skipped.
#if defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer) || __has_feature(memory_sanitizer)
#define DODGE_LAYERS_TEST_SANITIZED 1
#endif
#endif
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define DODGE_LAYERS_TEST_SANITIZED 1
#endif
#if defined(__GLIBC__) && !defined(DODGE_LAYERS_TEST_SANITIZED)
#define DODGE_LAYERS_TEST_COUNTS_MALLOC 1
namespace {
std::atomic<bool> g_count_mallocs{false};
std::atomic<long> g_mallocs{0};
}  // namespace
extern "C" void* __libc_malloc(std::size_t size) noexcept;
extern "C" void* malloc(std::size_t size) noexcept {
  if (g_count_mallocs.load(std::memory_order_relaxed)) g_mallocs.fetch_add(1, std::memory_order_relaxed);
  return __libc_malloc(size);
}
#endif

namespace dodge::policy {
namespace {

using Md = Matrix<double>;
using Rd = RowVector<double>;
using Vd = Vector<double>;

// ---- Random data and the finite-difference check ------------------------------------------------

template <typename M>
void fillUniform(M& m, Rng& rng, double scale = 1.0) {
  for (Index k = 0; k < m.size(); ++k) m.data()[k] = scale * (2.0 * rng.unit() - 1.0);
}

template <typename M>
M uniform(Index rows, Index cols, Rng& rng, double scale = 1.0) {
  M m(rows, cols);
  fillUniform(m, rng, scale);
  return m;
}

Md randomMatrix(Index rows, Index cols, Rng& rng, double scale = 1.0) { return uniform<Md>(rows, cols, rng, scale); }
Rd randomRow(Index n, Rng& rng, double scale = 1.0) { return uniform<Rd>(1, n, rng, scale); }
Vd randomVector(Index n, Rng& rng, double scale = 1.0) { return uniform<Vd>(n, 1, rng, scale); }

// L = sum(G ∘ Y): its gradient with respect to Y is G.
template <typename A, typename B>
double weightedSum(const A& g, const B& y) {
  return (g.array() * y.array()).sum();
}

constexpr double kStep = 1e-6;
constexpr double kTolerance = 1e-6;

struct WorstError {
  double error = 0.0;
  std::string where;
};
WorstError& worstError() {
  static WorstError worst;
  return worst;
}

// Central differences of loss() with respect to every coefficient of x, against the analytic
// gradient: max |numeric - analytic| over the tensor, relative to max |numeric|.
template <typename X, typename G, typename Loss>
double finiteDifferenceError(X& x, const G& analytic, Loss&& loss) {
  double max_diff = 0.0;
  double max_numeric = 0.0;
  for (Index k = 0; k < x.size(); ++k) {
    double& xk = x.data()[k];
    const double saved = xk;
    xk = saved + kStep;
    const double up = loss();
    xk = saved - kStep;
    const double down = loss();
    xk = saved;
    const double numeric = (up - down) / (2.0 * kStep);
    max_diff = std::max(max_diff, std::abs(numeric - analytic.data()[k]));
    max_numeric = std::max(max_numeric, std::abs(numeric));
  }
  return max_diff / std::max(max_numeric, 1e-12);
}

template <typename X, typename G, typename Loss>
void expectGradient(const std::string& name, X& x, const G& analytic, Loss&& loss) {
  ASSERT_EQ(x.size(), analytic.size()) << name;
  const double error = finiteDifferenceError(x, analytic, loss);
  const auto* test = testing::UnitTest::GetInstance()->current_test_info();
  const std::string where = std::string(test->test_suite_name()) + "." + test->name() + ": " + name;
  if (error > worstError().error) worstError() = {error, where};
  EXPECT_LT(error, kTolerance) << where;
}

// Prints the worst relative error of the whole run, for the record.
class WorstErrorReport : public testing::Environment {
 public:
  void TearDown() override {
    std::printf("[ layers   ] largest finite-difference relative error: %.3g (%s)\n", worstError().error,
                worstError().where.c_str());
  }
};
[[maybe_unused]] testing::Environment* const g_report = testing::AddGlobalTestEnvironment(new WorstErrorReport);

double maxAbsDiff(const auto& a, const auto& b) { return (a - b).cwiseAbs().maxCoeff(); }

// ---- Encoder-block helpers ----------------------------------------------------------------------

// An encoder block with a buffer of its own, laid out as PolicyParams lays out its blocks.
template <typename T>
struct OwnedBlock : EncoderBlockParams<T> {
  Vector<T> values;
  OwnedBlock(Index d, Index d_ff) {
    ParamLayout<T> count(nullptr);
    this->eachView(d, d_ff, [&](const char*, auto& view, Index rows, Index cols) { count.place(view, rows, cols); });
    values.setZero(count.size());
    ParamLayout<T> layout(values.data());
    this->eachView(d, d_ff, [&](const char*, auto& view, Index rows, Index cols) { layout.place(view, rows, cols); });
  }
  OwnedBlock(const OwnedBlock&) = delete;
  OwnedBlock(OwnedBlock&&) noexcept = default;  // the buffer moves, the views stay on it
};

template <typename T>
OwnedBlock<T> zeroParams(Index d, Index d_ff) {
  return OwnedBlock<T>(d, d_ff);
}

OwnedBlock<double> randomParams(Index d, Index d_ff, Rng& rng) {
  auto p = zeroParams<double>(d, d_ff);
  for (MatrixMap<double>* m : {&p.wq, &p.wk, &p.wv, &p.w1, &p.w2}) fillUniform(*m, rng, 0.6);
  for (RowVectorMap<double>* r : {&p.b1, &p.b2, &p.ln1_bias, &p.ln2_bias}) fillUniform(*r, rng, 0.3);
  for (RowVectorMap<double>* r : {&p.ln1_gain, &p.ln2_gain}) {
    fillUniform(*r, rng, 0.3);
    r->array() += 1.0;
  }
  return p;
}

template <typename T>
OwnedBlock<T> castParams(const OwnedBlock<double>& p) {
  OwnedBlock<T> q(p.wq.rows(), p.w1.cols());
  q.wq = p.wq.cast<T>();
  q.wk = p.wk.cast<T>();
  q.wv = p.wv.cast<T>();
  q.w1 = p.w1.cast<T>();
  q.w2 = p.w2.cast<T>();
  q.b1 = p.b1.cast<T>();
  q.b2 = p.b2.cast<T>();
  q.ln1_gain = p.ln1_gain.cast<T>();
  q.ln1_bias = p.ln1_bias.cast<T>();
  q.ln2_gain = p.ln2_gain.cast<T>();
  q.ln2_bias = p.ln2_bias.cast<T>();
  return q;
}

// Every tensor of the block with its name, for checks that walk them all.
template <typename T, typename F>
void forEachTensor(EncoderBlockParams<T>& p, EncoderBlockParams<T>& g, F&& f) {
  f("wq", p.wq, g.wq);
  f("wk", p.wk, g.wk);
  f("wv", p.wv, g.wv);
  f("w1", p.w1, g.w1);
  f("w2", p.w2, g.w2);
  f("b1", p.b1, g.b1);
  f("b2", p.b2, g.b2);
  f("ln1_gain", p.ln1_gain, g.ln1_gain);
  f("ln1_bias", p.ln1_bias, g.ln1_bias);
  f("ln2_gain", p.ln2_gain, g.ln2_gain);
  f("ln2_bias", p.ln2_bias, g.ln2_bias);
}

// Full-layer upstream gradient that equals a Rows variant's: row rows[r] collects dOut_rows row r.
Md scatterRows(const Md& rows_grad, const std::vector<int>& rows, Index n) {
  Md full = Md::Zero(n, rows_grad.cols());
  for (std::size_t r = 0; r < rows.size(); ++r) full.row(rows[r]) += rows_grad.row(static_cast<Index>(r));
  return full;
}

// ---- Linear -------------------------------------------------------------------------------------

TEST(Linear, GradientsMatchFiniteDifferences) {
  Rng rng(11);
  const Index n = 5, in = 3, out = 4;
  Md x = randomMatrix(n, in, rng), w = randomMatrix(in, out, rng), gy = randomMatrix(n, out, rng);
  Rd b = randomRow(out, rng);
  Md y(n, out);
  auto loss = [&] {
    linearForward<double>(x, w, b, y);
    return weightedSum(gy, y);
  };
  loss();
  Md dx = Md::Zero(n, in), dw = Md::Zero(in, out);
  Rd db = Rd::Zero(out);
  linearBackward<double>(gy, x, w, dx, dw, db);
  expectGradient("dX", x, dx, loss);
  expectGradient("dW", w, dw, loss);
  expectGradient("db", b, db, loss);
}

TEST(Linear, EmptyInputGradientIsSkipped) {
  Rng rng(12);
  Md x = randomMatrix(4, 3, rng), w = randomMatrix(3, 2, rng), gy = randomMatrix(4, 2, rng), y(4, 2);
  Rd b = randomRow(2, rng);
  linearForward<double>(x, w, b, y);
  Md none, dw = Md::Zero(3, 2), dw_ref = Md::Zero(3, 2), dx = Md::Zero(4, 3);
  Rd db = Rd::Zero(2), db_ref = Rd::Zero(2);
  linearBackward<double>(gy, x, w, none, dw, db);
  linearBackward<double>(gy, x, w, dx, dw_ref, db_ref);
  EXPECT_EQ(none.size(), 0);
  EXPECT_EQ(maxAbsDiff(dw, dw_ref), 0.0);
  EXPECT_EQ(maxAbsDiff(db, db_ref), 0.0);
}

// ---- Layer normalisation ------------------------------------------------------------------------

TEST(LayerNorm, GradientsMatchFiniteDifferences) {
  Rng rng(21);
  const Index n = 4, d = 6;
  Md x = randomMatrix(n, d, rng, 2.0), gy = randomMatrix(n, d, rng), y(n, d);
  Rd gain = randomRow(d, rng, 0.5), bias = randomRow(d, rng);
  gain.array() += 1.0;
  LayerNormCache<double> cache;
  cache.resize(n);
  auto loss = [&] {
    layerNormForward(x, gain, bias, y, cache);
    return weightedSum(gy, y);
  };
  loss();
  Md dx = Md::Zero(n, d);
  Rd dgain = Rd::Zero(d), dbias = Rd::Zero(d);
  layerNormBackward(gy, x, gain, cache, dx, dgain, dbias);
  expectGradient("dX", x, dx, loss);
  expectGradient("dgain", gain, dgain, loss);
  expectGradient("dbias", bias, dbias, loss);
}

TEST(LayerNorm, RowsHaveZeroMeanAndUnitVariance) {
  Rng rng(22);
  const Index n = 3, d = 8;
  Md x = randomMatrix(n, d, rng, 5.0), y(n, d);
  x.row(1).array() += 100.0;  // a large offset must not matter
  LayerNormCache<double> cache;
  cache.resize(n);
  layerNormForward(x, Rd::Ones(d), Rd::Zero(d), y, cache);
  for (Index i = 0; i < n; ++i) {
    EXPECT_NEAR(y.row(i).mean(), 0.0, 1e-12);
    EXPECT_NEAR(y.row(i).array().square().mean(), 1.0, 1e-5);  // var / (var + eps)
  }
}

// ---- Self-attention -----------------------------------------------------------------------------

TEST(SelfAttention, GradientsMatchFiniteDifferences) {
  Rng rng(31);
  const Index n = 5, d = 4;
  Md h = randomMatrix(n, d, rng), wq = randomMatrix(d, d, rng), wk = randomMatrix(d, d, rng);
  Md wv = randomMatrix(d, d, rng), gy = randomMatrix(n, d, rng), y(n, d);
  AttentionCache<double> cache;
  cache.resize(n, n, d);
  auto loss = [&] {
    selfAttentionForward(h, wq, wk, wv, y, cache);
    return weightedSum(gy, y);
  };
  loss();
  Md dh = Md::Zero(n, d), dwq = Md::Zero(d, d), dwk = Md::Zero(d, d), dwv = Md::Zero(d, d);
  selfAttentionBackward(gy, h, wq, wk, wv, cache, dh, dwq, dwk, dwv);
  expectGradient("dH", h, dh, loss);
  expectGradient("dWq", wq, dwq, loss);
  expectGradient("dWk", wk, dwk, loss);
  expectGradient("dWv", wv, dwv, loss);
}

TEST(SelfAttention, WeightsAreAStableRowSoftmax) {
  Rng rng(32);
  const Index n = 6, d = 4;
  Md h = randomMatrix(n, d, rng, 30.0), w = randomMatrix(d, d, rng, 3.0), y(n, d);  // scores in the 1000s
  AttentionCache<double> cache;
  cache.resize(n, n, d);
  selfAttentionForward(h, w, w, w, y, cache);
  ASSERT_TRUE(cache.a.allFinite());
  ASSERT_TRUE(y.allFinite());
  EXPECT_GE(cache.a.minCoeff(), 0.0);
  for (Index i = 0; i < n; ++i) EXPECT_NEAR(cache.a.row(i).sum(), 1.0, 1e-12) << "row " << i;
}

// Scores, softmax and output go a block of 128 query rows at a time; over several blocks (the last
// one partial) the layer is still eqs. (6)-(8) computed plainly, and every weight is kept for the
// backward pass.
TEST(SelfAttention, BlocksOfQueryRowsMatchThePlainComputation) {
  Rng rng(34);
  const Index n = 300, d = 8;
  Md h = randomMatrix(n, d, rng), wq = randomMatrix(d, d, rng), wk = randomMatrix(d, d, rng);
  Md wv = randomMatrix(d, d, rng), y(n, d);
  AttentionCache<double> cache;
  cache.resize(n, n, d);
  selfAttentionForward(h, wq, wk, wv, y, cache);
  const Md q = h * wq, k = h * wk, v = h * wv;
  Md a = q * k.transpose() / std::sqrt(static_cast<double>(d));
  for (Index i = 0; i < n; ++i) {
    a.row(i).array() = (a.row(i).array() - a.row(i).maxCoeff()).exp();
    a.row(i) /= a.row(i).sum();
  }
  EXPECT_LT(maxAbsDiff(cache.a, a), 1e-14);
  EXPECT_LT(maxAbsDiff(y, a * v), 1e-12);
}

TEST(SelfAttention, RowsVariantEqualsFullLayerOnThoseRows) {
  Rng rng(33);
  const Index n = 7, d = 4;
  const std::vector<int> rows{5, 0, 5, 2};  // a repeat on purpose
  const auto m = static_cast<Index>(rows.size());
  Md h = randomMatrix(n, d, rng), wq = randomMatrix(d, d, rng), wk = randomMatrix(d, d, rng);
  Md wv = randomMatrix(d, d, rng), gy = randomMatrix(m, d, rng);
  AttentionCache<double> full, part;
  full.resize(n, n, d);
  part.resize(m, n, d);
  Md y_full(n, d), y_part(m, d);
  selfAttentionForward(h, wq, wk, wv, y_full, full);
  selfAttentionRowsForward(h, rows, wq, wk, wv, y_part, part);
  for (Index r = 0; r < m; ++r) EXPECT_LT(maxAbsDiff(y_part.row(r), y_full.row(rows[r])), 1e-14) << "row " << r;

  Md dh_full = Md::Zero(n, d), dwq_full = Md::Zero(d, d), dwk_full = Md::Zero(d, d), dwv_full = Md::Zero(d, d);
  Md dh_part = Md::Zero(n, d), dwq_part = Md::Zero(d, d), dwk_part = Md::Zero(d, d), dwv_part = Md::Zero(d, d);
  selfAttentionBackward(scatterRows(gy, rows, n), h, wq, wk, wv, full, dh_full, dwq_full, dwk_full, dwv_full);
  selfAttentionRowsBackward(gy, h, rows, wq, wk, wv, part, dh_part, dwq_part, dwk_part, dwv_part);
  EXPECT_LT(maxAbsDiff(dh_part, dh_full), 1e-13);
  EXPECT_LT(maxAbsDiff(dwq_part, dwq_full), 1e-13);
  EXPECT_LT(maxAbsDiff(dwk_part, dwk_full), 1e-13);
  EXPECT_LT(maxAbsDiff(dwv_part, dwv_full), 1e-13);
}

// ---- Feed-forward -------------------------------------------------------------------------------

TEST(FeedForward, GradientsMatchFiniteDifferences) {
  Rng rng(41);
  const Index n = 5, d = 4, d_ff = 6;
  Md x = randomMatrix(n, d, rng), w1 = randomMatrix(d, d_ff, rng), w2 = randomMatrix(d_ff, d, rng);
  Md gy = randomMatrix(n, d, rng), y(n, d);
  Rd b1 = randomRow(d_ff, rng, 0.5), b2 = randomRow(d, rng);
  FeedForwardCache<double> cache;
  cache.resize(n, d_ff);
  auto loss = [&] {
    feedForwardForward(x, w1, b1, w2, b2, y, cache);
    return weightedSum(gy, y);
  };
  loss();
  ASSERT_GT((cache.hidden.array() == 0.0).count(), 0) << "no unit is switched off: the relu is not exercised";
  Md dx = Md::Zero(n, d), dw1 = Md::Zero(d, d_ff), dw2 = Md::Zero(d_ff, d);
  Rd db1 = Rd::Zero(d_ff), db2 = Rd::Zero(d);
  feedForwardBackward(gy, x, w1, w2, cache, dx, dw1, db1, dw2, db2);
  expectGradient("dX", x, dx, loss);
  expectGradient("dW1", w1, dw1, loss);
  expectGradient("db1", b1, db1, loss);
  expectGradient("dW2", w2, dw2, loss);
  expectGradient("db2", b2, db2, loss);
}

// ---- Encoder block ------------------------------------------------------------------------------

TEST(EncoderBlock, GradientsMatchFiniteDifferences) {
  Rng rng(51);
  const Index n = 5, d = 4, d_ff = 6;
  Md h = randomMatrix(n, d, rng), gy = randomMatrix(n, d, rng), y(n, d);
  auto p = randomParams(d, d_ff, rng);
  auto grad = zeroParams<double>(d, d_ff);
  EncoderBlockCache<double> cache;
  cache.resize(n, n, d, d_ff);
  auto loss = [&] {
    encoderBlockForward(h, p, y, cache);
    return weightedSum(gy, y);
  };
  loss();
  Md dh = Md::Zero(n, d);
  encoderBlockBackward(gy, h, p, cache, dh, grad);
  expectGradient("dH", h, dh, loss);
  forEachTensor(p, grad, [&](const char* name, auto& x, auto& g) { expectGradient(name, x, g, loss); });
}

TEST(EncoderBlock, RowsVariantEqualsFullBlockOnThoseRows) {
  Rng rng(52);
  const Index n = 6, d = 4, d_ff = 6;
  const std::vector<int> rows{4, 1, 4};
  const auto m = static_cast<Index>(rows.size());
  Md h = randomMatrix(n, d, rng), gy = randomMatrix(m, d, rng), y_full(n, d), y_part(m, d);
  auto p = randomParams(d, d_ff, rng);
  EncoderBlockCache<double> full, part;
  full.resize(n, n, d, d_ff);
  part.resize(m, n, d, d_ff);
  encoderBlockForward(h, p, y_full, full);
  encoderBlockRowsForward(h, rows, p, y_part, part);
  for (Index r = 0; r < m; ++r) EXPECT_LT(maxAbsDiff(y_part.row(r), y_full.row(rows[r])), 1e-13) << "row " << r;

  auto g_full = zeroParams<double>(d, d_ff);
  auto g_part = zeroParams<double>(d, d_ff);
  Md dh_full = Md::Zero(n, d), dh_part = Md::Zero(n, d);
  encoderBlockBackward(scatterRows(gy, rows, n), h, p, full, dh_full, g_full);
  encoderBlockRowsBackward(gy, h, rows, p, part, dh_part, g_part);
  EXPECT_LT(maxAbsDiff(dh_part, dh_full), 1e-12);
  forEachTensor(g_part, g_full, [](const char* name, auto& a, auto& b) {
    EXPECT_LT(maxAbsDiff(a, b), 1e-12) << name;
  });

  // And straight against finite differences.
  auto loss = [&] {
    encoderBlockRowsForward(h, rows, p, y_part, part);
    return weightedSum(gy, y_part);
  };
  expectGradient("dH", h, dh_part, loss);
  forEachTensor(p, g_part, [&](const char* name, auto& x, auto& g) { expectGradient(name, x, g, loss); });
}

// ---- LSTM cell ----------------------------------------------------------------------------------

TEST(LstmCell, GradientsMatchFiniteDifferences) {
  Rng rng(61);
  const Index in = 3, d = 4;
  Rd x = randomRow(in, rng), h_prev = randomRow(d, rng), c_prev = randomRow(d, rng, 2.0);
  Md wx = randomMatrix(in, 4 * d, rng), wh = randomMatrix(d, 4 * d, rng);
  Rd b = randomRow(4 * d, rng), gh = randomRow(d, rng), gc = randomRow(d, rng), h(d), c(d);
  LstmCache<double> cache;
  cache.resize(d);
  auto loss = [&] {
    lstmCellForward(x, h_prev, c_prev, wx, wh, b, h, c, cache);
    return weightedSum(gh, h) + weightedSum(gc, c);  // the decoder reads c, the next step h and c
  };
  loss();
  Rd dx = Rd::Zero(in), dh_prev = Rd::Zero(d), dc_prev = Rd::Zero(d), db = Rd::Zero(4 * d);
  Md dwx = Md::Zero(in, 4 * d), dwh = Md::Zero(d, 4 * d);
  lstmCellBackward(gh, gc, x, h_prev, c_prev, wx, wh, cache, dx, dh_prev, dc_prev, dwx, dwh, db);
  expectGradient("dx", x, dx, loss);
  expectGradient("dh_prev", h_prev, dh_prev, loss);
  expectGradient("dc_prev", c_prev, dc_prev, loss);
  expectGradient("dWx", wx, dwx, loss);
  expectGradient("dWh", wh, dwh, loss);
  expectGradient("db", b, db, loss);
}

TEST(LstmCell, MatchesTheGateEquations) {
  Rng rng(62);
  const Index in = 2, d = 3;
  Rd x = randomRow(in, rng), h_prev = randomRow(d, rng), c_prev = randomRow(d, rng), b = randomRow(4 * d, rng);
  Md wx = randomMatrix(in, 4 * d, rng), wh = randomMatrix(d, 4 * d, rng);
  Rd h(d), c(d);
  LstmCache<double> cache;
  cache.resize(d);
  lstmCellForward(x, h_prev, c_prev, wx, wh, b, h, c, cache);
  const Rd z = x * wx + h_prev * wh + b;
  auto sigmoid = [](double v) { return 1.0 / (1.0 + std::exp(-v)); };
  for (Index j = 0; j < d; ++j) {
    const double i = sigmoid(z(j)), f = sigmoid(z(d + j)), g = std::tanh(z(2 * d + j)), o = sigmoid(z(3 * d + j));
    const double c_expected = f * c_prev(j) + i * g;
    EXPECT_NEAR(c(j), c_expected, 1e-14);
    EXPECT_NEAR(h(j), o * std::tanh(c_expected), 1e-14);
  }
}

// ---- Additive attention -------------------------------------------------------------------------

TEST(AdditiveAttention, GradientsMatchFiniteDifferences) {
  Rng rng(71);
  const Index n = 6, d = 4;
  Md r = randomMatrix(n, d, rng), wr = randomMatrix(d, d, rng), wq = randomMatrix(d, d, rng);
  Rd q = randomRow(d, rng);
  Vd v = randomVector(d, rng), gs = randomVector(n, rng), scores(n);
  AdditiveAttentionCache<double> cache;
  cache.resize(n, d);
  auto loss = [&] {
    additiveAttentionForward(r, q, wr, wq, v, scores, cache);
    return weightedSum(gs, scores);
  };
  loss();
  Md dr = Md::Zero(n, d), dwr = Md::Zero(d, d), dwq = Md::Zero(d, d);
  Rd dq = Rd::Zero(d);
  Vd dv = Vd::Zero(d);
  additiveAttentionBackward(gs, r, q, wr, wq, v, cache, dr, dq, dwr, dwq, dv);
  expectGradient("dR", r, dr, loss);
  expectGradient("dq", q, dq, loss);
  expectGradient("dWr", wr, dwr, loss);
  expectGradient("dWq", wq, dwq, loss);
  expectGradient("dv", v, dv, loss);
}

TEST(AdditiveAttention, RowsVariantEqualsFullLayerOnThoseRows) {
  Rng rng(72);
  const Index n = 7, d = 4;
  const std::vector<int> rows{6, 2, 2, 0};
  const auto m = static_cast<Index>(rows.size());
  Md r = randomMatrix(n, d, rng), wr = randomMatrix(d, d, rng), wq = randomMatrix(d, d, rng);
  Rd q = randomRow(d, rng);
  Vd v = randomVector(d, rng), gs = randomVector(m, rng), s_full(n), s_part(m);
  AdditiveAttentionCache<double> full, part;
  full.resize(n, d);
  part.resize(m, d);
  additiveAttentionForward(r, q, wr, wq, v, s_full, full);
  additiveAttentionRowsForward(r, rows, q, wr, wq, v, s_part, part);
  for (Index k = 0; k < m; ++k) EXPECT_NEAR(s_part(k), s_full(rows[k]), 1e-14) << "row " << k;

  Vd gs_full = Vd::Zero(n);
  for (Index k = 0; k < m; ++k) gs_full(rows[k]) += gs(k);
  Md dr_full = Md::Zero(n, d), dwr_full = Md::Zero(d, d), dwq_full = Md::Zero(d, d);
  Md dr_part = Md::Zero(n, d), dwr_part = Md::Zero(d, d), dwq_part = Md::Zero(d, d);
  Rd dq_full = Rd::Zero(d), dq_part = Rd::Zero(d);
  Vd dv_full = Vd::Zero(d), dv_part = Vd::Zero(d);
  additiveAttentionBackward(gs_full, r, q, wr, wq, v, full, dr_full, dq_full, dwr_full, dwq_full, dv_full);
  additiveAttentionRowsBackward(gs, r, rows, q, wr, wq, v, part, dr_part, dq_part, dwr_part, dwq_part, dv_part);
  EXPECT_LT(maxAbsDiff(dr_part, dr_full), 1e-13);
  EXPECT_LT(maxAbsDiff(dq_part, dq_full), 1e-13);
  EXPECT_LT(maxAbsDiff(dwr_part, dwr_full), 1e-13);
  EXPECT_LT(maxAbsDiff(dwq_part, dwq_full), 1e-13);
  EXPECT_LT(maxAbsDiff(dv_part, dv_full), 1e-13);
}

// ---- Masked softmax -----------------------------------------------------------------------------

TEST(MaskedSoftmax, SumsToOneOnTheAllowedSetAndIsZeroElsewhere) {
  Rng rng(81);
  const std::vector<int> allowed{0, 2, 3, 6};
  Vd logits = randomVector(7, rng, 3.0), p(7);
  logits(2) += 1000.0;  // stable: no overflow
  maskedSoftmaxForward<double>(logits, allowed, p);
  ASSERT_TRUE(p.allFinite());
  double sum = 0.0;
  for (int j : allowed) sum += p(j);
  EXPECT_NEAR(sum, 1.0, 1e-15);
  EXPECT_NEAR(p(2), 1.0, 1e-12);
  for (int j : {1, 4, 5}) EXPECT_EQ(p(j), 0.0) << "index " << j;
}

TEST(MaskedSoftmax, LogProbGradientMatchesFiniteDifferences) {
  Rng rng(82);
  const std::vector<int> allowed{0, 2, 3, 6};
  const Index action = 3;
  const double coef = -0.7;  // e.g. minus an advantage
  Vd logits = randomVector(7, rng, 2.0), p(7);
  auto loss = [&] {
    maskedSoftmaxForward<double>(logits, allowed, p);
    return coef * std::log(p(action));
  };
  loss();
  Vd dlogits = Vd::Zero(7);
  logProbBackward<double>(p, allowed, action, coef, dlogits);
  for (int j : {1, 4, 5}) EXPECT_EQ(dlogits(j), 0.0) << "masked index " << j;
  expectGradient("dlogits", logits, dlogits, loss);
}

// The imitation loss over a set of labels: its gradient matches finite differences, a single
// label gives logProbBackward's, and labels whose probability underflows share the pull evenly.
TEST(MaskedSoftmax, LabelSetGradientMatchesFiniteDifferences) {
  Rng rng(83);
  const std::vector<int> allowed{0, 2, 3, 6};
  const std::vector<int> labels{2, 6};
  const double coef = -1.3;
  Vd logits = randomVector(7, rng, 2.0), p(7);
  auto loss = [&] {
    maskedSoftmaxForward<double>(logits, allowed, p);
    return coef * std::log(p(2) + p(6));
  };
  loss();
  Vd dlogits = Vd::Zero(7);
  EXPECT_NEAR(labelSetBackward<double>(p, allowed, labels, coef, dlogits), p(2) + p(6), 1e-15);
  for (int j : {1, 4, 5}) EXPECT_EQ(dlogits(j), 0.0) << "masked index " << j;
  expectGradient("dlogits", logits, dlogits, loss);

  Vd single = Vd::Zero(7), expected = Vd::Zero(7);
  labelSetBackward<double>(p, allowed, std::vector<int>{3}, coef, single);
  logProbBackward<double>(p, allowed, 3, coef, expected);
  for (int j = 0; j < 7; ++j) EXPECT_NEAR(single(j), expected(j), 1e-15) << "index " << j;

  Vd hard = Vd::Zero(7), q(7);
  hard(0) = 800.0;  // p(2) and p(6) are exactly 0
  maskedSoftmaxForward<double>(hard, allowed, q);
  ASSERT_EQ(q(2) + q(6), 0.0);
  Vd dhard = Vd::Zero(7);
  EXPECT_EQ(labelSetBackward<double>(q, allowed, labels, coef, dhard), 0.0);
  EXPECT_NEAR(dhard(2), coef / 2, 1e-15);
  EXPECT_NEAR(dhard(6), coef / 2, 1e-15);
  EXPECT_NEAR(dhard(0), -coef, 1e-15);
}

// ---- Conventions --------------------------------------------------------------------------------

// Calling a backward twice adds the same gradient again: every gradient doubles.
TEST(Conventions, BackwardAccumulates) {
  Rng rng(91);
  const Index n = 5, d = 4, d_ff = 6;
  {
    Md h = randomMatrix(n, d, rng), gy = randomMatrix(n, d, rng), y(n, d);
    auto p = randomParams(d, d_ff, rng);
    EncoderBlockCache<double> cache;
    cache.resize(n, n, d, d_ff);
    encoderBlockForward(h, p, y, cache);
    auto once = zeroParams<double>(d, d_ff);
    auto twice = zeroParams<double>(d, d_ff);
    Md dh_once = Md::Zero(n, d), dh_twice = Md::Zero(n, d);
    encoderBlockBackward(gy, h, p, cache, dh_once, once);
    encoderBlockBackward(gy, h, p, cache, dh_twice, twice);
    encoderBlockBackward(gy, h, p, cache, dh_twice, twice);
    EXPECT_LT(maxAbsDiff(dh_twice, 2.0 * dh_once), 1e-14);
    forEachTensor(twice, once, [](const char* name, auto& a, auto& b) {
      EXPECT_LT(maxAbsDiff(a, 2.0 * b), 1e-14) << "encoder " << name;
    });
  }
  {
    Rd x = randomRow(3, rng), h_prev = randomRow(d, rng), c_prev = randomRow(d, rng), b = randomRow(4 * d, rng);
    Md wx = randomMatrix(3, 4 * d, rng), wh = randomMatrix(d, 4 * d, rng);
    Rd gh = randomRow(d, rng), gc = randomRow(d, rng), h(d), c(d);
    LstmCache<double> cache;
    cache.resize(d);
    lstmCellForward(x, h_prev, c_prev, wx, wh, b, h, c, cache);
    Rd dx = Rd::Zero(3), dhp = Rd::Zero(d), dcp = Rd::Zero(d), db = Rd::Zero(4 * d);
    Md dwx = Md::Zero(3, 4 * d), dwh = Md::Zero(d, 4 * d);
    lstmCellBackward(gh, gc, x, h_prev, c_prev, wx, wh, cache, dx, dhp, dcp, dwx, dwh, db);
    const Rd dx1 = dx, dhp1 = dhp, dcp1 = dcp, db1 = db;
    const Md dwx1 = dwx, dwh1 = dwh;
    lstmCellBackward(gh, gc, x, h_prev, c_prev, wx, wh, cache, dx, dhp, dcp, dwx, dwh, db);
    EXPECT_LT(maxAbsDiff(dx, 2.0 * dx1), 1e-14);
    EXPECT_LT(maxAbsDiff(dhp, 2.0 * dhp1), 1e-14);
    EXPECT_LT(maxAbsDiff(dcp, 2.0 * dcp1), 1e-14);
    EXPECT_LT(maxAbsDiff(dwx, 2.0 * dwx1), 1e-14);
    EXPECT_LT(maxAbsDiff(dwh, 2.0 * dwh1), 1e-14);
    EXPECT_LT(maxAbsDiff(db, 2.0 * db1), 1e-14);
  }
  {
    Md r = randomMatrix(n, d, rng), wr = randomMatrix(d, d, rng), wq = randomMatrix(d, d, rng);
    Rd q = randomRow(d, rng);
    Vd v = randomVector(d, rng), gs = randomVector(n, rng), s(n);
    AdditiveAttentionCache<double> cache;
    cache.resize(n, d);
    additiveAttentionForward(r, q, wr, wq, v, s, cache);
    Md dr = Md::Zero(n, d), dwr = Md::Zero(d, d), dwq = Md::Zero(d, d);
    Rd dq = Rd::Zero(d);
    Vd dv = Vd::Zero(d);
    additiveAttentionBackward(gs, r, q, wr, wq, v, cache, dr, dq, dwr, dwq, dv);
    const Md dr1 = dr, dwr1 = dwr, dwq1 = dwq;
    const Rd dq1 = dq;
    const Vd dv1 = dv;
    additiveAttentionBackward(gs, r, q, wr, wq, v, cache, dr, dq, dwr, dwq, dv);
    EXPECT_LT(maxAbsDiff(dr, 2.0 * dr1), 1e-14);
    EXPECT_LT(maxAbsDiff(dq, 2.0 * dq1), 1e-14);
    EXPECT_LT(maxAbsDiff(dwr, 2.0 * dwr1), 1e-14);
    EXPECT_LT(maxAbsDiff(dwq, 2.0 * dwq1), 1e-14);
    EXPECT_LT(maxAbsDiff(dv, 2.0 * dv1), 1e-14);
  }
  {
    Md x = randomMatrix(n, 3, rng), w = randomMatrix(3, d, rng), gy = randomMatrix(n, d, rng), y(n, d);
    Rd b = randomRow(d, rng);
    linearForward<double>(x, w, b, y);
    Md dx = Md::Zero(n, 3), dw = Md::Zero(3, d);
    Rd db = Rd::Zero(d);
    linearBackward<double>(gy, x, w, dx, dw, db);
    const Md dx1 = dx, dw1 = dw;
    const Rd db1 = db;
    linearBackward<double>(gy, x, w, dx, dw, db);
    EXPECT_LT(maxAbsDiff(dx, 2.0 * dx1), 1e-14);
    EXPECT_LT(maxAbsDiff(dw, 2.0 * dw1), 1e-14);
    EXPECT_LT(maxAbsDiff(db, 2.0 * db1), 1e-14);
  }
  {
    const std::vector<int> allowed{1, 2, 4};
    Vd logits = randomVector(5, rng), p(5), dl = Vd::Zero(5);
    maskedSoftmaxForward<double>(logits, allowed, p);
    logProbBackward<double>(p, allowed, 2, 0.5, dl);
    const Vd dl1 = dl;
    logProbBackward<double>(p, allowed, 2, 0.5, dl);
    EXPECT_LT(maxAbsDiff(dl, 2.0 * dl1), 1e-15);
  }
}

// The policy runs in float: at the model's width its forward agrees with double to ~1e-5.
TEST(Conventions, FloatForwardMatchesDouble) {
  Rng rng(92);
  const Index n = 24, d = 64, d_ff = 128, in = 8;
  using Mf = Matrix<float>;
  using Rf = RowVector<float>;
  using Vf = Vector<float>;
  const double tol = 1e-5;
  const std::vector<int> rows{3, 17, 0};
  const auto m = static_cast<Index>(rows.size());

  // Embedding, then an encoder block and the last block on `rows`.
  const Md x = randomMatrix(n, in, rng), we = randomMatrix(in, d, rng, 0.5);
  const Rd be = randomRow(d, rng, 0.1);
  const auto p = randomParams(d, d_ff, rng);
  const auto pf = castParams<float>(p);
  Md e(n, d), h1(n, d), h2(m, d);
  Mf ef(n, d), h1f(n, d), h2f(m, d);
  linearForward<double>(x, we, be, e);
  linearForward<float>(x.cast<float>(), we.cast<float>(), be.cast<float>(), ef);
  EXPECT_LT(maxAbsDiff(ef.cast<double>(), e), tol) << "linear";
  EncoderBlockCache<double> cache;
  EncoderBlockCache<float> cache_f;
  cache.resize(n, n, d, d_ff);
  cache_f.resize(n, n, d, d_ff);
  encoderBlockForward(e, p, h1, cache);
  encoderBlockForward(ef, pf, h1f, cache_f);
  EXPECT_LT(maxAbsDiff(h1f.cast<double>(), h1), tol) << "encoder block";
  cache.resize(m, n, d, d_ff);
  cache_f.resize(m, n, d, d_ff);
  encoderBlockRowsForward(h1, rows, p, h2, cache);
  encoderBlockRowsForward(h1f, rows, pf, h2f, cache_f);
  EXPECT_LT(maxAbsDiff(h2f.cast<double>(), h2), tol) << "encoder block, rows";

  // LSTM step, decoder scores on `rows` with the cell state as query, masked softmax.
  const Md wx = randomMatrix(d, 4 * d, rng, 0.2), wh = randomMatrix(d, 4 * d, rng, 0.2);
  const Rd b = randomRow(4 * d, rng, 0.2), h_prev = randomRow(d, rng), c_prev = randomRow(d, rng);
  Rd h(d), c(d);
  Rf hf(d), cf(d);
  LstmCache<double> lc;
  LstmCache<float> lcf;
  lc.resize(d);
  lcf.resize(d);
  lstmCellForward(e.row(0), h_prev, c_prev, wx, wh, b, h, c, lc);
  lstmCellForward(ef.row(0), h_prev.cast<float>(), c_prev.cast<float>(), wx.cast<float>(), wh.cast<float>(),
                  b.cast<float>(), hf, cf, lcf);
  EXPECT_LT(maxAbsDiff(hf.cast<double>(), h), tol) << "lstm h";
  EXPECT_LT(maxAbsDiff(cf.cast<double>(), c), tol) << "lstm c";

  const Md wr = randomMatrix(d, d, rng, 0.2), wq = randomMatrix(d, d, rng, 0.2);
  const Vd v = randomVector(d, rng, 0.2);
  Vd s(m), pr(m);
  Vf sf(m), prf(m);
  AdditiveAttentionCache<double> ac;
  AdditiveAttentionCache<float> acf;
  ac.resize(m, d);
  acf.resize(m, d);
  additiveAttentionRowsForward(h1, rows, c, wr, wq, v, s, ac);
  additiveAttentionRowsForward(h1f, rows, cf, wr.cast<float>(), wq.cast<float>(), v.cast<float>(), sf, acf);
  EXPECT_LT(maxAbsDiff(sf.cast<double>(), s), tol) << "additive attention";
  const std::vector<int> allowed{0, 2};
  maskedSoftmaxForward<double>(s, allowed, pr);
  maskedSoftmaxForward<float>(sf, allowed, prf);
  EXPECT_LT(maxAbsDiff(prf.cast<double>(), pr), tol) << "masked softmax";
}

// With every buffer sized, one forward + backward pass of every layer allocates nothing, with n
// nodes: more than Eigen's products take before their packing buffers leave the stack for malloc.
template <typename T>
void expectNoAllocation(Index n) {
#ifdef DODGE_LAYERS_TEST_COUNTS_MALLOC
  using M = Matrix<T>;
  using R = RowVector<T>;
  using V = Vector<T>;
  Rng rng(93);
  const Index d = 64, d_ff = 128, in = 8;
  const std::vector<int> rows{0, 5, 77, static_cast<int>(n) - 2, static_cast<int>(n) - 1};
  const auto m = static_cast<Index>(rows.size());
  const M x = uniform<M>(n, in, rng), we = uniform<M>(in, d, rng, 0.3);
  const R be = uniform<R>(1, d, rng, 0.1);
  const auto p = castParams<T>(randomParams(d, d_ff, rng));
  auto grad = zeroParams<T>(d, d_ff);
  M e(n, d), h1(n, d), h2(m, d), de = M::Zero(n, d), dh1 = M::Zero(n, d), dwe = M::Zero(in, d), none;
  R dbe = R::Zero(d);
  EncoderBlockCache<T> block, last;
  block.resize(n, n, d, d_ff);
  last.resize(m, n, d, d_ff);

  const M wx = uniform<M>(d, 4 * d, rng, 0.2), wh = uniform<M>(d, 4 * d, rng, 0.2);
  const R b = uniform<R>(1, 4 * d, rng, 0.2), h_prev = uniform<R>(1, d, rng), c_prev = uniform<R>(1, d, rng);
  R h(d), c(d), dh = uniform<R>(1, d, rng), dx = R::Zero(d), dhp = R::Zero(d), dcp = R::Zero(d), db = R::Zero(4 * d);
  M dwx = M::Zero(d, 4 * d), dwh = M::Zero(d, 4 * d);
  LstmCache<T> lstm;
  lstm.resize(d);

  // The decoder: scores of `rows` read from the full encoder output, and of every row of the last
  // block's output.
  const M wr = uniform<M>(d, d, rng, 0.2), wq = uniform<M>(d, d, rng, 0.2);
  const V v = uniform<V>(d, 1, rng, 0.2);
  V s(m), s_last(m), pr(m), ds = V::Zero(m);
  M dh2 = M::Zero(m, d), dwr = M::Zero(d, d), dwq = M::Zero(d, d);
  R dq = R::Zero(d);
  V dv = V::Zero(d);
  AdditiveAttentionCache<T> additive, additive_last;
  additive.resize(m, d);
  additive_last.resize(m, d);
  const std::vector<int> allowed{0, 1, 3};

  auto pass = [&] {
    linearForward<T>(x, we, be, e);
    encoderBlockForward(e, p, h1, block);
    encoderBlockRowsForward(h1, rows, p, h2, last);
    lstmCellForward(e.row(0), h_prev, c_prev, wx, wh, b, h, c, lstm);
    additiveAttentionRowsForward(h1, rows, c, wr, wq, v, s, additive);
    additiveAttentionForward(h2, c, wr, wq, v, s_last, additive_last);
    maskedSoftmaxForward<T>(s_last, allowed, pr);
    logProbBackward<T>(pr, allowed, 1, T(0.5), ds);
    additiveAttentionBackward(ds, h2, c, wr, wq, v, additive_last, dh2, dq, dwr, dwq, dv);
    additiveAttentionRowsBackward(ds, h1, rows, c, wr, wq, v, additive, dh1, dq, dwr, dwq, dv);
    lstmCellBackward(dh, dq, e.row(0), h_prev, c_prev, wx, wh, lstm, dx, dhp, dcp, dwx, dwh, db);
    encoderBlockRowsBackward(dh2, h1, rows, p, last, dh1, grad);
    encoderBlockBackward(dh1, e, p, block, de, grad);
    linearBackward<T>(de, x, we, none, dwe, dbe);
  };
  g_mallocs = 0;
  g_count_mallocs = true;
  pass();
  g_count_mallocs = false;
  EXPECT_EQ(g_mallocs.load(), 0) << "allocations in one forward + backward pass";
  EXPECT_TRUE(grad.wq.allFinite() && dwe.allFinite() && dcp.allFinite());
#else
  (void)n;
  GTEST_SKIP() << "malloc is not counted in this build (not glibc, or a sanitizer owns malloc)";
#endif
}

// The default map: 20 x 30 cells and a node per robot.
TEST(Conventions, ForwardAndBackwardDoNotAllocateFloat) { expectNoAllocation<float>(604); }
// Eigen's threshold comes at half the rows in double (8-byte scalars): 300 nodes pass it.
TEST(Conventions, ForwardAndBackwardDoNotAllocateDouble) { expectNoAllocation<double>(300); }

}  // namespace
}  // namespace dodge::policy
