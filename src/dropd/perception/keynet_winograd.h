#pragma once

// Key.Net's 8-output 5x5 convolutions with the Winograd algorithm F(4, 5) along rows (AVX-512).
// The direct kernel (keynet_conv.cc) already runs at the FMA peak, so only fewer multiplications
// make it faster: per kernel row, 4 neighbouring outputs come from 8 products of transformed
// inputs and transformed weights instead of 20. Each input row is transformed once (8 values per
// 4 columns) and reused by the 5 output rows that read it; weights are transformed once at load.
// Error: ~1e-6 of the result's scale in float32 (interpolation points 0, +-1, +-2, +-1/2 and
// infinity, all exact in binary), the same order as reordering the direct sums; KeyNetModelTest
// compares it with the direct kernel and the PyTorch reference. ~1.9x fewer operations than the
// direct kernel, measured 1.3-1.5x faster (the input transform's de-interleaving permutes and the
// product loop at ~80 % of the FMA peak take the rest; docs/benchmarks.md, "2026-12-18, stop 14").

#include <vector>

#include "dropd/perception/keynet_weights.h"

namespace dropd::perception {

class KeyNetWinograd {
 public:
  static constexpr int kTile = 4;         // outputs per tile
  static constexpr int kPoints = 8;       // transformed values per tile (kTile + 5 - 1)
  static constexpr int kOutChannels = 8;  // the layers it handles (16 accumulators)
  // Columns per group of 16 tiles (one AVX-512 register per point); register blocks hold two
  // groups where the row has them, one at its end.
  static constexpr int kGroupColumns = 64;

  // Whether this CPU runs it (AVX-512F); the layer needs kOutChannels outputs.
  static bool Available();
  // Columns [0, Columns(n)) of an n-column (vector-rounded) row are computed here, the rest by
  // the direct kernel.
  static int Columns(int vector_cols) { return vector_cols / kGroupColumns * kGroupColumns; }

  explicit KeyNetWinograd(const KeyNetConvLayer& layer);

  // Output rows [row_begin, row_end), columns [0, columns) (a multiple of kGroupColumns).
  // in[c]: padded row 0, column 0 of input channel c (zero borders, in_stride floats per row);
  // out: output channel 0, first interior pixel of padded row 0 (as KeyNetConv's RowJob).
  struct Planes {
    const float* const* in;
    int in_stride;
    float* out;
    std::size_t out_plane;
    int out_stride;
  };
  void Run(const Planes& planes, int row_begin, int row_end, int columns, bool relu) const;

  int in_channels() const { return in_channels_; }

 private:
  int in_channels_ = 0;
  std::vector<float> weights_;  // transformed: [c][ky][point][o]
  std::vector<float> bias_;
};

}  // namespace dropd::perception
