#include "dropd/perception/keynet_weights.h"

#include <cmath>
#include <sstream>

#include "dropd/core/errors.h"

namespace dropd::perception {
namespace {

constexpr const char* kLearnablePrefix = "feature_extractor.lb_block.conv";
constexpr const char* kLastConvPrefix = "last_conv.0.";

std::string ShapeString(const std::vector<std::int64_t>& shape) {
  std::ostringstream out;
  out << "[";
  for (std::size_t i = 0; i < shape.size(); ++i) out << (i ? "," : "") << shape[i];
  out << "]";
  return out.str();
}

const TorchTensor& Require(const TorchStateDict& state, const std::string& name,
                           const std::vector<std::int64_t>& shape, const std::string& source) {
  const auto it = state.find(name);
  if (it == state.end()) throw ModelError(source, "tensor '" + name + "' is missing");
  if (it->second.shape != shape) {
    throw ModelError(source, "tensor '" + name + "' has shape " + ShapeString(it->second.shape) +
                                 ", expected " + ShapeString(shape));
  }
  for (const float v : it->second.values) {
    if (!std::isfinite(v))
      throw ModelError(source, "tensor '" + name + "' holds non-finite values");
  }
  return it->second;
}

KeyNetConvLayer ReadConv(const TorchStateDict& state, const std::string& prefix, int in, int out,
                         const std::string& source) {
  const int k = KeyNetConvLayer::kKernelSize;
  KeyNetConvLayer layer;
  layer.in_channels = in;
  layer.out_channels = out;
  layer.weights = Require(state, prefix + "weight", {out, in, k, k}, source).values;
  layer.bias = Require(state, prefix + "bias", {out}, source).values;
  return layer;
}

// Eval-mode BatchNorm after a convolution is an affine map per output channel,
// y = gamma * (x - mean) / sqrt(var + eps) + beta, so it folds into the convolution exactly
// (up to float rounding).
void FoldBatchNorm(const TorchStateDict& state, const std::string& prefix,
                   const std::string& source, KeyNetConvLayer* layer) {
  const std::vector<std::int64_t> shape = {layer->out_channels};
  const auto& gamma = Require(state, prefix + "weight", shape, source).values;
  const auto& beta = Require(state, prefix + "bias", shape, source).values;
  const auto& mean = Require(state, prefix + "running_mean", shape, source).values;
  const auto& var = Require(state, prefix + "running_var", shape, source).values;
  const std::size_t per_output =
      layer->weights.size() / static_cast<std::size_t>(layer->out_channels);
  for (int o = 0; o < layer->out_channels; ++o) {
    if (var[o] < 0.0f) throw ModelError(source, prefix + "running_var is negative");
    const double scale =
        gamma[o] / std::sqrt(static_cast<double>(var[o]) + KeyNetWeights::kBatchNormEpsilon);
    for (std::size_t i = 0; i < per_output; ++i) {
      float& w = layer->weights[static_cast<std::size_t>(o) * per_output + i];
      w = static_cast<float>(w * scale);
    }
    layer->bias[o] = static_cast<float>((layer->bias[o] - mean[o]) * scale + beta[o]);
  }
}

}  // namespace

KeyNetWeights KeyNetWeights::Load(const std::filesystem::path& checkpoint) {
  return FromStateDict(TorchPickleReader::ReadStateDict(checkpoint), checkpoint.string());
}

KeyNetWeights KeyNetWeights::FromStateDict(const TorchStateDict& state, const std::string& source) {
  KeyNetWeights weights;
  int in = kNumHandcraftedChannels;
  for (std::size_t i = 0; i < weights.learnable.size(); ++i) {
    const std::string prefix = kLearnablePrefix + std::to_string(i);
    weights.learnable[i] = ReadConv(state, prefix + ".0.", in, kNumFilters, source);
    FoldBatchNorm(state, prefix + ".1.", source, &weights.learnable[i]);
    in = kNumFilters;
  }
  weights.last = ReadConv(state, kLastConvPrefix, kNumFilters * kNumInternalLevels, 1, source);
  return weights;
}

}  // namespace dropd::perception
