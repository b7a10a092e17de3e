#pragma once

// Short names for the fixed-size Eigen types used throughout DropD. Geometry is double precision;
// images and network tensors stay in OpenCV types.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

namespace dropd {

using Vec2d = Eigen::Vector2d;
using Vec3d = Eigen::Vector3d;
using Vec4d = Eigen::Vector4d;
using Vec6d = Eigen::Matrix<double, 6, 1>;
using Vec7d = Eigen::Matrix<double, 7, 1>;
using Mat3d = Eigen::Matrix3d;
using Mat4d = Eigen::Matrix4d;
using Mat6d = Eigen::Matrix<double, 6, 6>;
using Mat7d = Eigen::Matrix<double, 7, 7>;
using Mat23d = Eigen::Matrix<double, 2, 3>;
using Mat26d = Eigen::Matrix<double, 2, 6>;
using Mat36d = Eigen::Matrix<double, 3, 6>;
using Quatd = Eigen::Quaterniond;

template <typename T>
using AlignedVector = std::vector<T, Eigen::aligned_allocator<T>>;

// Seconds since the epoch of the dataset (TUM uses Unix time with microsecond digits).
using Timestamp = double;

}  // namespace dropd
