#include "dropd/perception/keynet_conv.h"

#include <opencv2/core/utility.hpp>

#include <algorithm>
#include <cstring>

#include "dropd/core/assert.h"

#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#define DROPD_KEYNET_X86 1
#endif

namespace dropd::perception {
namespace {

constexpr int kK = KeyNetConvLayer::kKernelSize;
constexpr int kTaps = kK * kK;

// One output row of the convolution: in[c] + in_offset is padded input row y, padded column 0 of
// channel c; `out` points at channel 0, padded output row y + 2, column 2 (the first interior
// pixel).
struct RowJob {
  const float* const* in;
  std::size_t in_offset;
  int in_stride;
  int in_channels;
  const float* weights;  // packed [in][ky][kx][out]
  const float* bias;
  float* out;
  std::size_t out_plane;
  int out_stride;
  int out_channels;
  int vector_cols;  // columns computed: cols rounded up to 16 (the padding absorbs the extra)
  bool relu;
  int x_begin = 0;  // first column (columns before it were computed elsewhere; SIMD paths only)
};

void ScalarRow(const RowJob& job) {
  std::vector<float> acc(static_cast<std::size_t>(job.vector_cols));
  for (int o = 0; o < job.out_channels; ++o) {
    std::fill(acc.begin(), acc.end(), job.bias[o]);
    for (int c = 0; c < job.in_channels; ++c) {
      for (int ky = 0; ky < kK; ++ky) {
        const float* row = job.in[c] + job.in_offset + static_cast<std::size_t>(ky) * job.in_stride;
        for (int kx = 0; kx < kK; ++kx) {
          const float w = job.weights[((c * kK + ky) * kK + kx) * job.out_channels + o];
          const float* src = row + kx;
          for (int x = 0; x < job.vector_cols; ++x) acc[x] += w * src[x];
        }
      }
    }
    float* dst = job.out + o * job.out_plane;
    for (int x = 0; x < job.vector_cols; ++x) dst[x] = job.relu ? std::max(acc[x], 0.0f) : acc[x];
  }
}

#ifdef DROPD_KEYNET_X86

// GCC 12 reports its own _mm512_set1_ps (built on _mm512_undefined_ps) as maybe-uninitialized.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"

// NR output rows x NO output channels x NB vectors of pixels live in registers for the whole
// reduction; each loaded input vector feeds every output row whose 5x5 window covers it.
template <int NO, int NB, int NR>
__attribute__((target("avx512f"))) inline void Block512(const RowJob& job, int x) {
  __m512 acc[NR][NO][NB];
  for (int r = 0; r < NR; ++r) {
    for (int o = 0; o < NO; ++o) {
      for (int b = 0; b < NB; ++b) acc[r][o][b] = _mm512_set1_ps(job.bias[o]);
    }
  }
  for (int c = 0; c < job.in_channels; ++c) {
    const float* plane = job.in[c] + job.in_offset + x;
    const float* wc = job.weights + c * kTaps * NO;
    for (int iy = 0; iy < kK + NR - 1; ++iy) {
      const float* row = plane + static_cast<std::size_t>(iy) * job.in_stride;
      for (int kx = 0; kx < kK; ++kx) {
        __m512 v[NB];
        for (int b = 0; b < NB; ++b) v[b] = _mm512_loadu_ps(row + kx + 16 * b);
        for (int r = 0; r < NR; ++r) {
          const int ky = iy - r;
          if (ky < 0 || ky >= kK) continue;
          const float* wk = wc + (ky * kK + kx) * NO;
          for (int o = 0; o < NO; ++o) {
            const __m512 w = _mm512_set1_ps(wk[o]);
            for (int b = 0; b < NB; ++b) acc[r][o][b] = _mm512_fmadd_ps(w, v[b], acc[r][o][b]);
          }
        }
      }
    }
  }
  const __m512 zero = _mm512_setzero_ps();
  for (int r = 0; r < NR; ++r) {
    for (int o = 0; o < NO; ++o) {
      for (int b = 0; b < NB; ++b) {
        const __m512 v = job.relu ? _mm512_max_ps(acc[r][o][b], zero) : acc[r][o][b];
        _mm512_storeu_ps(
            job.out + o * job.out_plane + static_cast<std::size_t>(r) * job.out_stride + x + 16 * b,
            v);
      }
    }
  }
}

template <int NO, int NB, int NR>
__attribute__((target("avx512f"))) void Row512(const RowJob& job) {
  int x = job.x_begin;
  for (; x + 16 * NB <= job.vector_cols; x += 16 * NB) Block512<NO, NB, NR>(job, x);
  for (; x < job.vector_cols; x += 16) Block512<NO, 1, NR>(job, x);
}

template <int NO, int NB, int NR>
__attribute__((target("avx2,fma"))) inline void Block256(const RowJob& job, int x) {
  __m256 acc[NR][NO][NB];
  for (int r = 0; r < NR; ++r) {
    for (int o = 0; o < NO; ++o) {
      for (int b = 0; b < NB; ++b) acc[r][o][b] = _mm256_set1_ps(job.bias[o]);
    }
  }
  for (int c = 0; c < job.in_channels; ++c) {
    const float* plane = job.in[c] + job.in_offset + x;
    const float* wc = job.weights + c * kTaps * NO;
    for (int iy = 0; iy < kK + NR - 1; ++iy) {
      const float* row = plane + static_cast<std::size_t>(iy) * job.in_stride;
      for (int kx = 0; kx < kK; ++kx) {
        __m256 v[NB];
        for (int b = 0; b < NB; ++b) v[b] = _mm256_loadu_ps(row + kx + 8 * b);
        for (int r = 0; r < NR; ++r) {
          const int ky = iy - r;
          if (ky < 0 || ky >= kK) continue;
          const float* wk = wc + (ky * kK + kx) * NO;
          for (int o = 0; o < NO; ++o) {
            const __m256 w = _mm256_set1_ps(wk[o]);
            for (int b = 0; b < NB; ++b) acc[r][o][b] = _mm256_fmadd_ps(w, v[b], acc[r][o][b]);
          }
        }
      }
    }
  }
  const __m256 zero = _mm256_setzero_ps();
  for (int r = 0; r < NR; ++r) {
    for (int o = 0; o < NO; ++o) {
      for (int b = 0; b < NB; ++b) {
        const __m256 v = job.relu ? _mm256_max_ps(acc[r][o][b], zero) : acc[r][o][b];
        _mm256_storeu_ps(
            job.out + o * job.out_plane + static_cast<std::size_t>(r) * job.out_stride + x + 8 * b,
            v);
      }
    }
  }
}

template <int NO, int NB, int NR>
__attribute__((target("avx2,fma"))) void Row256(const RowJob& job) {
  int x = job.x_begin;
  for (; x + 8 * NB <= job.vector_cols; x += 8 * NB) Block256<NO, NB, NR>(job, x);
  for (; x < job.vector_cols; x += 8) Block256<NO, 1, NR>(job, x);
}

#pragma GCC diagnostic pop

#endif  // DROPD_KEYNET_X86

// Register blocking per instruction set, chosen by timing variants on 640x480 (NB = 1..3): 8
// outputs x 2 vectors with 32 zmm registers, 8 x 1 with 16 ymm registers. Single-output layers are
// load bound, so they compute 4 rows at once and reuse every loaded vector for up to 4 rows.
constexpr int kSingleOutputRows = 4;

int RowsPerBlock(ConvIsa isa, int out_channels) {
  return isa != ConvIsa::kScalar && out_channels == 1 ? kSingleOutputRows : 1;
}

// Runs `rows` (1 or RowsPerBlock) consecutive output rows starting at the job's row.
void ConvolveRows(ConvIsa isa, const RowJob& job, int rows) {
#ifdef DROPD_KEYNET_X86
  if (isa == ConvIsa::kAvx512 && job.out_channels == 8) return Row512<8, 2, 1>(job);
  if (isa == ConvIsa::kAvx512 && job.out_channels == 1) {
    return rows == kSingleOutputRows ? Row512<1, 2, kSingleOutputRows>(job) : Row512<1, 2, 1>(job);
  }
  if (isa == ConvIsa::kAvx2 && job.out_channels == 8) return Row256<8, 1, 1>(job);
  if (isa == ConvIsa::kAvx2 && job.out_channels == 1) {
    return rows == kSingleOutputRows ? Row256<1, 2, kSingleOutputRows>(job) : Row256<1, 2, 1>(job);
  }
#else
  (void)isa;
#endif
  for (int r = 0; r < rows; ++r) {
    RowJob one = job;
    one.in_offset += static_cast<std::size_t>(r) * job.in_stride;
    one.out += static_cast<std::size_t>(r) * job.out_stride;
    ScalarRow(one);
  }
}

}  // namespace

ConvIsa KeyNetConv::BestAvailable() {
#ifdef DROPD_KEYNET_X86
  __builtin_cpu_init();
  if (__builtin_cpu_supports("avx512f")) return ConvIsa::kAvx512;
  if (__builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma")) return ConvIsa::kAvx2;
#endif
  return ConvIsa::kScalar;
}

const char* KeyNetConv::IsaName(ConvIsa isa) {
  switch (isa) {
    case ConvIsa::kAvx512:
      return "avx512";
    case ConvIsa::kAvx2:
      return "avx2";
    case ConvIsa::kScalar:
      return "scalar";
    case ConvIsa::kAuto:
      break;
  }
  return "auto";
}

KeyNetConv::KeyNetConv(const KeyNetConvLayer& layer, bool relu, ConvIsa isa, bool winograd)
    : in_channels_(layer.in_channels),
      out_channels_(layer.out_channels),
      relu_(relu),
      bias_(layer.bias) {
  DROPD_ASSERT(
      layer.weights.size() == static_cast<std::size_t>(in_channels_) * out_channels_ * kTaps,
      "convolution weights do not match the layer shape");
  const ConvIsa best = BestAvailable();
  const auto rank = [](ConvIsa i) {
    return i == ConvIsa::kAvx512 ? 2 : i == ConvIsa::kAvx2 ? 1 : 0;
  };
  isa_ = (isa == ConvIsa::kAuto || rank(isa) > rank(best)) ? best : isa;
  if (winograd && isa_ == ConvIsa::kAvx512 && out_channels_ == KeyNetWinograd::kOutChannels &&
      KeyNetWinograd::Available()) {
    winograd_ = std::make_shared<const KeyNetWinograd>(layer);
  }
  packed_.resize(layer.weights.size());
  for (int o = 0; o < out_channels_; ++o) {
    for (int c = 0; c < in_channels_; ++c) {
      for (int ky = 0; ky < kK; ++ky) {
        for (int kx = 0; kx < kK; ++kx) {
          packed_[((c * kK + ky) * kK + kx) * out_channels_ + o] = layer.Weight(o, c, ky, kx);
        }
      }
    }
  }
}

KeyNetConv::InputPlanes KeyNetConv::Planes(const KeyNetTensor& tensor) {
  InputPlanes planes;
  for (int c = 0; c < tensor.channels(); ++c) {
    planes.channels.push_back(tensor.data() + static_cast<std::size_t>(c) * tensor.plane_floats());
  }
  planes.stride = tensor.stride();
  planes.size = tensor.size();
  return planes;
}

void KeyNetConv::Run(const KeyNetTensor& in, KeyNetTensor* out, int num_threads) const {
  Run(Planes(in), out, num_threads);
}

void KeyNetConv::Run(const InputPlanes& in, KeyNetTensor* out, int num_threads) const {
  DROPD_ASSERT(static_cast<int>(in.channels.size()) == in_channels_,
               "convolution input has the wrong channel count");
  out->Reset(out_channels_, in.size.height, in.size.width);
  DROPD_ASSERT(out->stride() == in.stride, "input planes must have a tensor's padded layout");
  const int rows = in.size.height;
  if (num_threads <= 1 || rows < 2 * num_threads) {
    RunRows(in, out, 0, rows);
    return;
  }
  cv::parallel_for_(
      cv::Range(0, rows), [&](const cv::Range& range) { RunRows(in, out, range.start, range.end); },
      num_threads);
}

void KeyNetConv::RunRows(const InputPlanes& in, KeyNetTensor* out, int row_begin,
                         int row_end) const {
  const int cols = in.size.width;
  const int vector_cols = (cols + KeyNetTensor::kVectorFloats - 1) / KeyNetTensor::kVectorFloats *
                          KeyNetTensor::kVectorFloats;
  const int pad = KeyNetTensor::kPad;
  const int block = RowsPerBlock(isa_, out_channels_);
  const int winograd_cols = winograd_ ? KeyNetWinograd::Columns(vector_cols) : 0;
  if (winograd_cols > 0) {
    const KeyNetWinograd::Planes planes{
        in.channels.data(), in.stride,
        out->data() + static_cast<std::size_t>(pad) * out->stride() + pad, out->plane_floats(),
        out->stride()};
    winograd_->Run(planes, row_begin, row_end, winograd_cols, relu_);
  }
  for (int y = row_begin; y < row_end;) {
    const int rows = y + block <= row_end ? block : 1;
    const RowJob job{in.channels.data(),
                     static_cast<std::size_t>(y) * in.stride,
                     in.stride,
                     in_channels_,
                     packed_.data(),
                     bias_.data(),
                     out->data() + static_cast<std::size_t>(y + pad) * out->stride() + pad,
                     out->plane_floats(),
                     out->stride(),
                     out_channels_,
                     vector_cols,
                     relu_,
                     winograd_cols};
    ConvolveRows(isa_, job, rows);
    // The vector tail wrote past the last column; the next layer needs zeros there.
    const std::size_t tail = static_cast<std::size_t>(out->stride() - pad - cols) * sizeof(float);
    for (int r = 0; r < rows; ++r) {
      for (int o = 0; o < out_channels_; ++o) {
        std::memset(
            job.out + o * job.out_plane + static_cast<std::size_t>(r) * job.out_stride + cols, 0,
            tail);
      }
    }
    y += rows;
  }
}

}  // namespace dropd::perception
