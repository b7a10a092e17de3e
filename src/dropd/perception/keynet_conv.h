#pragma once

// The 5x5 convolution (stride 1, zero padding 2), over half of Key.Net's cost (55% of a detection
// in perf). It works directly on padded planar tensors, holds a block of output pixels for all
// output channels in vector registers and streams each input row once per block (about 90% of the
// FMA peak per core with AVX-512 here, against ~15% for OpenCV DNN's convolution on these 8-channel
// layers: the three layers at 640x480 took 17 ms vs 103 ms on one core in a one-off comparison, see
// docs/benchmarks.md). The instruction set is picked at run time (AVX-512, AVX2+FMA, or a
// portable scalar loop), so the binary needs no -march flag.

#include <memory>
#include <vector>

#include "dropd/perception/keynet_tensor.h"
#include "dropd/perception/keynet_weights.h"
#include "dropd/perception/keynet_winograd.h"

namespace dropd::perception {

enum class ConvIsa { kAuto, kScalar, kAvx2, kAvx512 };

class KeyNetConv {
 public:
  // relu: apply max(0, .) to the outputs. isa: kAuto picks the best the CPU supports; a specific
  // value that the CPU lacks falls back to the best available (tests compare paths this way).
  // winograd: 8-output layers on AVX-512 use KeyNetWinograd for whole 128-column blocks (the
  // direct kernel does the rest of each row); false: the direct kernel everywhere.
  KeyNetConv(const KeyNetConvLayer& layer, bool relu, ConvIsa isa = ConvIsa::kAuto,
             bool winograd = true);

  // Input channels given by pointer, so a convolution can read channels of several tensors (the
  // final layer reads level-0 features in place): channels[c] is padded row 0, column 0 of channel
  // c, laid out like a KeyNetTensor of `size` (zero borders, `stride` floats per row).
  struct InputPlanes {
    std::vector<const float*> channels;
    int stride = 0;
    cv::Size size;
  };
  static InputPlanes Planes(const KeyNetTensor& tensor);

  // out is reset to layer.out_channels x rows x cols of the input. Rows are split into
  // `num_threads` stripes run through cv::parallel_for_ (1 = on the calling thread).
  void Run(const KeyNetTensor& in, KeyNetTensor* out, int num_threads = 1) const;
  void Run(const InputPlanes& in, KeyNetTensor* out, int num_threads = 1) const;

  ConvIsa isa() const { return isa_; }
  bool uses_winograd() const { return winograd_ != nullptr; }
  static ConvIsa BestAvailable();
  static const char* IsaName(ConvIsa isa);

 private:
  void RunRows(const InputPlanes& in, KeyNetTensor* out, int row_begin, int row_end) const;

  int in_channels_ = 0;
  int out_channels_ = 0;
  bool relu_ = false;
  ConvIsa isa_ = ConvIsa::kScalar;
  std::vector<float> packed_;  // [in][ky][kx][out]: one broadcast per tap and output channel
  std::vector<float> bias_;
  std::shared_ptr<const KeyNetWinograd> winograd_;  // null: direct kernel only (copies share it)
};

}  // namespace dropd::perception
