#pragma once

// A stack of float feature planes (C x H x W) stored with a zero border of two pixels on every
// side, the reach of Key.Net's 5x5 kernels. With the zero padding in memory, the convolution's
// inner loops never branch on image borders, and rows are padded to a multiple of 16 floats so
// that vector loads of a whole row block stay inside the buffer. Planes are exposed as cv::Mat
// views of the interior, so OpenCV functions can read and write them in place.

#include <opencv2/core.hpp>

namespace dropd::perception {

class KeyNetTensor {
 public:
  static constexpr int kPad = 2;            // zero border, = kernel radius
  static constexpr int kVectorFloats = 16;  // widest SIMD register (AVX-512) in floats

  KeyNetTensor() = default;
  KeyNetTensor(int channels, int rows, int cols) { Reset(channels, rows, cols); }

  // Shapes the tensor and zeroes its padding; the interior is left as it was (every producer
  // overwrites all of it). Memory is reused when it is large enough, so a detector that keeps its
  // tensors across frames allocates nothing per frame.
  void Reset(int channels, int rows, int cols) {
    channels_ = channels;
    rows_ = rows;
    cols_ = cols;
    const int vector_cols = (cols + kVectorFloats - 1) / kVectorFloats * kVectorFloats;
    stride_ = (vector_cols + 2 * kPad + kVectorFloats - 1) / kVectorFloats * kVectorFloats;
    const std::size_t needed = static_cast<std::size_t>(channels) * plane_floats();
    if (storage_.total() < needed) {
      storage_.create(1, static_cast<int>(needed), CV_32FC1);
      storage_.setTo(0.0f);  // fresh memory starts defined
    }
    buffer_ = cv::Mat(channels * padded_rows(), stride_, CV_32FC1, storage_.ptr<float>());
    for (int c = 0; c < channels; ++c) {
      const int top = c * padded_rows();
      buffer_.rowRange(top, top + kPad).setTo(0.0f);
      buffer_.rowRange(top + kPad + rows, top + padded_rows()).setTo(0.0f);
      cv::Mat interior = buffer_.rowRange(top + kPad, top + kPad + rows);
      interior.colRange(0, kPad).setTo(0.0f);
      interior.colRange(kPad + cols, stride_).setTo(0.0f);
    }
  }

  int channels() const { return channels_; }
  int rows() const { return rows_; }
  int cols() const { return cols_; }
  cv::Size size() const { return {cols_, rows_}; }
  int stride() const { return stride_; }  // floats between padded rows
  int padded_rows() const { return rows_ + 2 * kPad; }
  std::size_t plane_floats() const { return static_cast<std::size_t>(padded_rows()) * stride_; }

  // Start of channel 0, padded row 0 (two rows above the image), padded column 0.
  float* data() { return buffer_.ptr<float>(); }
  const float* data() const { return buffer_.ptr<float>(); }

  // Column 0 of the interior of padded row p (0 .. padded_rows() - 1; image row p - kPad) of
  // channel c. Lets a caller fill the padding rows of a band with real neighbour rows.
  float* PaddedRow(int c, int p) {
    return data() + (static_cast<std::size_t>(c) * padded_rows() + p) * stride_ + kPad;
  }

  // The H x W interior of channel c, a view into the buffer.
  cv::Mat Plane(int c) { return buffer_(InteriorRect(c)); }
  cv::Mat Plane(int c) const { return buffer_(InteriorRect(c)); }

 private:
  cv::Rect InteriorRect(int c) const { return {kPad, c * padded_rows() + kPad, cols_, rows_}; }

  int channels_ = 0;
  int rows_ = 0;
  int cols_ = 0;
  int stride_ = 0;
  cv::Mat storage_;  // 1 x capacity floats, 64-byte aligned by OpenCV
  cv::Mat buffer_;   // (channels * padded_rows) x stride view of storage_
};

// A 2D float scratch image whose memory only grows: Get() returns a view of the requested size
// into storage that is reused, so alternating between pyramid level sizes allocates nothing.
class ScratchImage {
 public:
  cv::Mat Get(cv::Size size) {
    const std::size_t needed = static_cast<std::size_t>(size.area());
    if (storage_.total() < needed) storage_.create(1, static_cast<int>(needed), CV_32FC1);
    return cv::Mat(size, CV_32FC1, storage_.ptr<float>());
  }

 private:
  cv::Mat storage_;
};

}  // namespace dropd::perception
