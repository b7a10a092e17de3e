#pragma once

// The learnable weights of Key.Net (Barroso-Laguna et al., ICCV 2019) as the C++ model uses them:
// three 5x5 convolutions (10->8->8->8) whose eval-mode BatchNorm is folded into weights and bias,
// and the final 5x5 convolution (24->1). They are read from the PyTorch release's checkpoint
// (keynet_pytorch.pth, state_dict names feature_extractor.lb_block.conv{0,1,2}.{0,1}.* and
// last_conv.0.*), and every shape is checked so that another checkpoint fails loudly.

#include <array>
#include <filesystem>
#include <string>
#include <vector>

#include "dropd/perception/torch_pickle_reader.h"

namespace dropd::perception {

// A 5x5 convolution, stride 1, zero padding 2 (as nn.Conv2d(kernel_size=5, padding=2)).
struct KeyNetConvLayer {
  static constexpr int kKernelSize = 5;
  int in_channels = 0;
  int out_channels = 0;
  std::vector<float> weights;  // [out][in][ky][kx], PyTorch's OIHW order
  std::vector<float> bias;     // [out]

  float Weight(int out, int in, int ky, int kx) const {
    return weights[((static_cast<std::size_t>(out) * in_channels + in) * kKernelSize + ky) *
                       kKernelSize +
                   kx];
  }
};

struct KeyNetWeights {
  // PyTorch's BatchNorm2d default epsilon, which the released weights were trained with.
  static constexpr double kBatchNormEpsilon = 1e-5;
  static constexpr int kNumHandcraftedChannels = 10;
  static constexpr int kNumFilters = 8;
  static constexpr int kNumInternalLevels = 3;

  std::array<KeyNetConvLayer, 3> learnable;  // conv + folded BatchNorm; ReLU follows each
  KeyNetConvLayer last;                      // 24 -> 1; ReLU follows

  // Throws ModelError when the file cannot be read or a tensor is missing or misshapen.
  static KeyNetWeights Load(const std::filesystem::path& checkpoint);
  static KeyNetWeights FromStateDict(const TorchStateDict& state, const std::string& source);
};

}  // namespace dropd::perception
