#include "dropd/perception/keynet_winograd.h"

#include <array>
#include <cmath>
#include <cstddef>

#include "dropd/core/assert.h"

#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#define DROPD_WINOGRAD_X86 1
#endif

namespace dropd::perception {
namespace {

constexpr int kK = KeyNetConvLayer::kKernelSize;
constexpr int kP = KeyNetWinograd::kPoints;
constexpr int kT = KeyNetWinograd::kTile;
constexpr int kO = KeyNetWinograd::kOutChannels;
constexpr int kLanes = 16;     // floats per AVX-512 register = tiles per vector
constexpr int kMaxGroups = 2;  // 16-tile groups per register block: 16 accumulators of 32

// The finite interpolation points; the eighth is infinity. Powers of two (and 0, +-1) keep every
// transform coefficient exact in float.
constexpr std::array<double, kP - 1> kPointValues = {0.0, 1.0, -1.0, 2.0, -2.0, 0.5, -0.5};

// Input transform B^T (v = B^T d for the 8 inputs d of a tile), solved for these points so that
// A^T ((G g) * (B^T d)) is the 5-tap correlation of d with g.
constexpr float kInputTransform[kP][kP] = {
    {-1.0f, 0.0f, 5.25f, 0.0f, -5.25f, 0.0f, 1.0f, 0.0f},
    {0.0f, 1.0f, 1.0f, -4.25f, -4.25f, 1.0f, 1.0f, 0.0f},
    {0.0f, -1.0f, 1.0f, 4.25f, -4.25f, -1.0f, 1.0f, 0.0f},
    {0.0f, 0.5f, 0.25f, -2.5f, -1.25f, 2.0f, 1.0f, 0.0f},
    {0.0f, -0.5f, 0.25f, 2.5f, -1.25f, -2.0f, 1.0f, 0.0f},
    {0.0f, 2.0f, 4.0f, -2.5f, -5.0f, 0.5f, 1.0f, 0.0f},
    {0.0f, -2.0f, 4.0f, 2.5f, -5.0f, -0.5f, 1.0f, 0.0f},
    {0.0f, -1.0f, 0.0f, 5.25f, 0.0f, -5.25f, 0.0f, 1.0f},
};

// Output transform A^T: output j of a tile = sum over points p of point_p^j * m_p (the point at
// infinity contributes to the last output only).
constexpr float kOutputTransform[kT][kP] = {
    {1.0f, 1.0f, 1.0f, 1.0f, 1.0f, 1.0f, 1.0f, 0.0f},
    {0.0f, 1.0f, -1.0f, 2.0f, -2.0f, 0.5f, -0.5f, 0.0f},
    {0.0f, 1.0f, 1.0f, 4.0f, 4.0f, 0.25f, 0.25f, 0.0f},
    {0.0f, 1.0f, -1.0f, 8.0f, -8.0f, 0.125f, -0.125f, 1.0f},
};

// Weight transform G (Lagrange basis at the points): u_p = sum_k point_p^k g_k / prod(p - q).
double WeightCoefficient(int p, int k) {
  if (p == kP - 1) return k == kK - 1 ? 1.0 : 0.0;
  const double a = kPointValues[static_cast<std::size_t>(p)];
  double denominator = 1.0;
  for (int q = 0; q < kP - 1; ++q) {
    if (q != p) denominator *= a - kPointValues[static_cast<std::size_t>(q)];
  }
  return std::pow(a, k) / denominator;
}

#ifdef DROPD_WINOGRAD_X86

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"  // GCC 12's own _mm512_set1_ps

// e[r] lane t = src[4 t + r] for t = 0..15, r = 0..3 (64 floats de-interleaved by 4).
__attribute__((target("avx512f"))) inline void Deinterleave(const float* src, __m512 e[kT]) {
  const __m512 a = _mm512_loadu_ps(src);
  const __m512 b = _mm512_loadu_ps(src + kLanes);
  const __m512 c = _mm512_loadu_ps(src + 2 * kLanes);
  const __m512 d = _mm512_loadu_ps(src + 3 * kLanes);
  for (int r = 0; r < kT; ++r) {
    const __m512i index = _mm512_setr_epi32(r, r + 4, r + 8, r + 12, r + 16, r + 20, r + 24, r + 28,
                                            0, 0, 0, 0, 0, 0, 0, 0);
    const __m512 lo = _mm512_permutex2var_ps(a, index, b);
    const __m512 hi = _mm512_permutex2var_ps(c, index, d);
    e[r] = _mm512_shuffle_f32x4(lo, hi, _MM_SHUFFLE(1, 0, 1, 0));
  }
}

// Transforms padded input row `row` (column 0 = the first window's left edge) into
// v[p * tiles + t] for the `tiles` tiles of the row. (Sharing the even/odd halves of the +a / -a
// point pairs saves 40 % of the arithmetic here but measured no faster: the de-interleaving
// permutes and the stores bound it.)
__attribute__((target("avx512f"))) void TransformRow(const float* row, int tiles, float* v) {
  for (int t = 0; t < tiles; t += kLanes) {
    __m512 d[kP];
    Deinterleave(row + kT * t, d);
    Deinterleave(row + kT * t + kT, d + kT);
#pragma GCC unroll 8
    for (int p = 0; p < kP; ++p) {
      __m512 sum = _mm512_setzero_ps();
#pragma GCC unroll 8
      for (int i = 0; i < kP; ++i) {
        const float coefficient = kInputTransform[p][i];
        if (coefficient == 1.0f) {
          sum = _mm512_add_ps(sum, d[i]);
        } else if (coefficient != 0.0f) {
          sum = _mm512_fmadd_ps(_mm512_set1_ps(coefficient), d[i], sum);
        }
      }
      _mm512_storeu_ps(v + static_cast<std::size_t>(p) * tiles + t, sum);
    }
  }
}

// Stores the 4 outputs per tile of 16 tiles (y[j] lane t = output 4 t + j) as 64 pixels.
__attribute__((target("avx512f"))) inline void StoreTiles(const __m512 y[kT], float* out) {
  const __m512i pairs_lo =
      _mm512_setr_epi32(0, 16, 1, 17, 2, 18, 3, 19, 4, 20, 5, 21, 6, 22, 7, 23);
  const __m512i pairs_hi =
      _mm512_setr_epi32(8, 24, 9, 25, 10, 26, 11, 27, 12, 28, 13, 29, 14, 30, 15, 31);
  const __m512 a[2] = {_mm512_permutex2var_ps(y[0], pairs_lo, y[1]),
                       _mm512_permutex2var_ps(y[0], pairs_hi, y[1])};
  const __m512 b[2] = {_mm512_permutex2var_ps(y[2], pairs_lo, y[3]),
                       _mm512_permutex2var_ps(y[2], pairs_hi, y[3])};
  for (int q = 0; q < kT; ++q) {
    const int base = (q % 2) * 8;  // first float of this vector's 4 tiles in a / b
    const __m512i index = _mm512_setr_epi32(
        base, base + 1, 16 + base, 17 + base, base + 2, base + 3, 18 + base, 19 + base, base + 4,
        base + 5, 20 + base, 21 + base, base + 6, base + 7, 22 + base, 23 + base);
    _mm512_storeu_ps(out + q * kLanes, _mm512_permutex2var_ps(a[q / 2], index, b[q / 2]));
  }
}

struct BlockJob {
  const float* const* rows;    // transformed rows y .. y + 4, each [c][p][tiles]
  std::size_t channel_floats;  // kP * tiles
  int tiles;
  int in_channels;
  const float* weights;  // [c][ky][p][o]
  const float* bias;
  float* out;  // channel 0, this row, column 0 of the block
  std::size_t out_plane;
  bool relu;
};

// NB groups of 16 tiles (64 NB columns) of one output row, all 8 output channels.
template <int NB>
__attribute__((target("avx512f"))) void Block(const BlockJob& job, int t0) {
  alignas(64) float m[kP][kO][NB][kLanes];  // the products summed, per point
  for (int p = 0; p < kP; ++p) {
    __m512 acc[kO][NB];
    for (int o = 0; o < kO; ++o) {
      for (int b = 0; b < NB; ++b) acc[o][b] = _mm512_setzero_ps();
    }
    for (int c = 0; c < job.in_channels; ++c) {
      for (int ky = 0; ky < kK; ++ky) {
        const float* v =
            job.rows[ky] + c * job.channel_floats + static_cast<std::size_t>(p) * job.tiles + t0;
        const float* w = job.weights + ((c * kK + ky) * kP + p) * kO;
        __m512 x[NB];
        for (int b = 0; b < NB; ++b) x[b] = _mm512_loadu_ps(v + kLanes * b);
        for (int o = 0; o < kO; ++o) {
          const __m512 wo = _mm512_set1_ps(w[o]);
          for (int b = 0; b < NB; ++b) acc[o][b] = _mm512_fmadd_ps(wo, x[b], acc[o][b]);
        }
      }
    }
    for (int o = 0; o < kO; ++o) {
      for (int b = 0; b < NB; ++b) _mm512_store_ps(m[p][o][b], acc[o][b]);
    }
  }
  const __m512 zero = _mm512_setzero_ps();
  for (int o = 0; o < kO; ++o) {
    for (int b = 0; b < NB; ++b) {
      __m512 y[kT];
#pragma GCC unroll 4
      for (int j = 0; j < kT; ++j) {
        __m512 sum = _mm512_set1_ps(job.bias[o]);
#pragma GCC unroll 8
        for (int p = 0; p < kP; ++p) {
          const float a = kOutputTransform[j][p];
          if (a == 1.0f) {
            sum = _mm512_add_ps(sum, _mm512_load_ps(m[p][o][b]));
          } else if (a != 0.0f) {
            sum = _mm512_fmadd_ps(_mm512_set1_ps(a), _mm512_load_ps(m[p][o][b]), sum);
          }
        }
        y[j] = job.relu ? _mm512_max_ps(sum, zero) : sum;
      }
      StoreTiles(y, job.out + o * job.out_plane + static_cast<std::size_t>(kT * (t0 + kLanes * b)));
    }
  }
}

#pragma GCC diagnostic pop

#endif  // DROPD_WINOGRAD_X86

}  // namespace

bool KeyNetWinograd::Available() {
#ifdef DROPD_WINOGRAD_X86
  __builtin_cpu_init();
  return __builtin_cpu_supports("avx512f");
#else
  return false;
#endif
}

KeyNetWinograd::KeyNetWinograd(const KeyNetConvLayer& layer)
    : in_channels_(layer.in_channels), bias_(layer.bias) {
  DROPD_ASSERT(layer.out_channels == kOutChannels, "Winograd path needs 8 output channels");
  weights_.assign(static_cast<std::size_t>(in_channels_) * kK * kP * kO, 0.0f);
  for (int c = 0; c < in_channels_; ++c) {
    for (int ky = 0; ky < kK; ++ky) {
      for (int p = 0; p < kP; ++p) {
        for (int o = 0; o < kO; ++o) {
          double u = 0.0;  // in double: the transformed weights are rounded once
          for (int kx = 0; kx < kK; ++kx)
            u += WeightCoefficient(p, kx) * layer.Weight(o, c, ky, kx);
          weights_[static_cast<std::size_t>(((c * kK + ky) * kP + p) * kO + o)] =
              static_cast<float>(u);
        }
      }
    }
  }
}

void KeyNetWinograd::Run(const Planes& planes, int row_begin, int row_end, int columns,
                         bool relu) const {
#ifdef DROPD_WINOGRAD_X86
  DROPD_ASSERT(columns % kGroupColumns == 0, "Winograd columns must be whole tile groups");
  if (columns <= 0 || row_end <= row_begin) return;
  const int tiles = columns / kT;
  const std::size_t channel_floats = static_cast<std::size_t>(kP) * tiles;
  const std::size_t row_floats = channel_floats * in_channels_;
  // A ring of the 5 transformed input rows an output row reads; per thread, grown once (fresh
  // pages cost more than the transform here).
  thread_local std::vector<float> ring;
  if (ring.size() < row_floats * kK) ring.resize(row_floats * kK);
  const auto transform = [&](int padded_row) {
    float* slot = ring.data() + (padded_row % kK) * row_floats;
    for (int c = 0; c < in_channels_; ++c) {
      TransformRow(planes.in[c] + static_cast<std::size_t>(padded_row) * planes.in_stride, tiles,
                   slot + c * channel_floats);
    }
  };
  for (int p = row_begin; p < row_begin + kK - 1; ++p) transform(p);
  for (int y = row_begin; y < row_end; ++y) {
    transform(y + kK - 1);  // replaces row y - 1, which no output row needs any more
    std::array<const float*, kK> rows;
    for (int ky = 0; ky < kK; ++ky) rows[ky] = ring.data() + ((y + ky) % kK) * row_floats;
    const BlockJob job{rows.data(),
                       channel_floats,
                       tiles,
                       in_channels_,
                       weights_.data(),
                       bias_.data(),
                       planes.out + static_cast<std::size_t>(y) * planes.out_stride,
                       planes.out_plane,
                       relu};
    int t0 = 0;
    for (; t0 + kMaxGroups * kLanes <= tiles; t0 += kMaxGroups * kLanes) Block<kMaxGroups>(job, t0);
    if (t0 < tiles) Block<1>(job, t0);
  }
#else
  (void)planes, (void)row_begin, (void)row_end, (void)columns, (void)relu;
  DROPD_ASSERT(false, "Winograd path needs x86-64 with AVX-512");
#endif
}

}  // namespace dropd::perception
