#pragma once

// Locates the pretrained models and datasets that are never bundled with DropD. The environment
// variables DROPD_MODELS and DROPD_DATA point at their roots (CI sets them to ../shared/...).

#include <filesystem>
#include <optional>
#include <string>

namespace dropd {

// Root from DROPD_MODELS / DROPD_DATA, if the variable is set and the folder exists.
std::optional<std::filesystem::path> ModelsRoot();
std::optional<std::filesystem::path> DataRoot();

// `relative` resolved against the models / data root; nullopt if the root or the file is missing.
std::optional<std::filesystem::path> FindModel(const std::string& relative);
std::optional<std::filesystem::path> FindData(const std::string& relative);

// Relative paths of the models DropD knows, under the models root.
inline constexpr const char* kFastDepthModel = "fastdepth/fastdepth.onnx";
inline constexpr const char* kKeyNetModel = "keynet/keynet_pytorch.pth";
inline constexpr const char* kYoloSegModel = "yolov8n-seg/yolov8n-seg.onnx";
inline constexpr const char* kSelfieModel = "selfie_segmentation/selfie_segmentation.onnx";
inline constexpr const char* kTumFr1XyzClip = "rgbd_dataset_freiburg1_xyz";

}  // namespace dropd
