#pragma once

// The 80 COCO detection classes in the index order YOLO models use (person = 0), so
// configurations can name dynamic classes ("person", "car", ...) instead of numbers.

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace dropd::perception {

inline constexpr int kNumCocoClasses = 80;

// Name of class `id` in [0, 80); throws ConfigError otherwise.
std::string_view CocoClassName(int id);
// Id of a class name ("person" -> 0); case-sensitive, as in the COCO annotations; nullopt if
// unknown.
std::optional<int> CocoClassId(std::string_view name);
const std::vector<std::string_view>& CocoClassNames();

}  // namespace dropd::perception
