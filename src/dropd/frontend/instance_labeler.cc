#include "dropd/frontend/instance_labeler.h"

#include <opencv2/imgproc.hpp>

#include <limits>

#include "dropd/core/errors.h"

namespace dropd::frontend {
namespace {

// 8-bit labels, like the masks: 0 = none, 255 = "none" for the erosion (above every label), so
// 254 dynamic instances fit, more than a segmenter reports in one frame.
constexpr int kNoLabelHigh = std::numeric_limits<std::uint8_t>::max();
constexpr int kMaxLabels = kNoLabelHigh - 1;

bool Inside(const cv::Mat& image, int x, int y) {
  return x >= 0 && y >= 0 && x < image.cols && y < image.rows;
}

}  // namespace

int InstanceLabels::DilatedAt(const cv::Point2f& pixel) const {
  const int x = cvRound(pixel.x), y = cvRound(pixel.y);
  if (dilated.empty() || !Inside(dilated, x, y)) return -1;
  return static_cast<int>(dilated.at<std::uint8_t>(y, x)) - 1;
}

bool InstanceLabels::OnBody(const cv::Point2f& pixel, int instance) const {
  const int x = cvRound(pixel.x), y = cvRound(pixel.y);
  if (body.empty() || !Inside(body, x, y)) return false;
  return static_cast<int>(body.at<std::uint8_t>(y, x)) == instance + 1;
}

bool InstanceLabels::Shared(const cv::Point2f& pixel) const {
  const int x = cvRound(pixel.x), y = cvRound(pixel.y);
  if (dilated.empty() || dilated_low.empty() || !Inside(dilated, x, y)) return false;
  return dilated.at<std::uint8_t>(y, x) != dilated_low.at<std::uint8_t>(y, x);
}

InstanceLabeler::InstanceLabeler(const perception::DynamicMaskFilter& filter) : filter_(filter) {
  const int r = filter_.options().dilation_radius_px;
  if (r > 0) kernel_ = cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(2 * r + 1, 2 * r + 1));
}

InstanceLabels InstanceLabeler::Build(const std::vector<perception::Instance>& instances,
                                      cv::Size image_size) const {
  InstanceLabels labels;
  labels.body = cv::Mat::zeros(image_size, CV_8UC1);
  for (const perception::Instance& instance : instances) {
    if (!filter_.IsDynamic(instance.class_id) || instance.mask.empty()) continue;
    if (instance.score < filter_.options().min_score) continue;
    if (instance.mask.size() != image_size || instance.mask.type() != CV_8UC1) {
      throw InputError("", "instance masks must be CV_8UC1 at the image size");
    }
    if (static_cast<int>(labels.classes.size()) >= kMaxLabels) break;
    labels.classes.push_back(instance.class_id);
    labels.body.setTo(cv::Scalar(static_cast<double>(labels.classes.size())), instance.mask);
  }
  if (kernel_.empty() || labels.empty()) {
    labels.dilated = labels.body.clone();
    labels.dilated_low = labels.body.clone();
    return labels;
  }
  // Morphology only where labels can be: the instances' bounding box grown by the radius (people
  // cover a part of the image; the elliptic kernel is the labeller's main cost).
  const int r = kernel_.cols / 2 + 1;
  cv::Rect roi = cv::boundingRect(labels.body);
  roi = cv::Rect(roi.x - r, roi.y - r, roi.width + 2 * r, roi.height + 2 * r) &
        cv::Rect(cv::Point(0, 0), image_size);
  const cv::Mat body = labels.body(roi).clone();  // standalone: the border is the constant below
  labels.dilated = cv::Mat::zeros(image_size, CV_8UC1);
  labels.dilated_low = cv::Mat::zeros(image_size, CV_8UC1);
  // Grey-value dilation: a margin pixel takes the largest label within the radius; erosion with
  // "none" as the largest value gives the smallest.
  cv::Mat high, low;
  cv::dilate(body, high, kernel_, cv::Point(-1, -1), 1, cv::BORDER_CONSTANT, cv::Scalar(0));
  cv::Mat none_high = body.clone();
  none_high.setTo(cv::Scalar(kNoLabelHigh), body == 0);
  cv::erode(none_high, low, kernel_, cv::Point(-1, -1), 1, cv::BORDER_CONSTANT,
            cv::Scalar(kNoLabelHigh));
  low.setTo(cv::Scalar(0), low == kNoLabelHigh);
  high.copyTo(labels.dilated(roi));
  low.copyTo(labels.dilated_low(roi));
  return labels;
}

}  // namespace dropd::frontend
