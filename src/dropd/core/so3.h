#pragma once

// SO(3) helpers on Eigen types: hat operator, exponential and logarithm maps and their Jacobians.
// Tangent vectors are rotation vectors (axis * angle, radians). Small-angle branches use Taylor
// expansions so that every function is smooth at zero, which the optimisers depend on.

#include "dropd/core/types.h"

namespace dropd::so3 {

// Skew-symmetric matrix with Hat(a) * b == a.cross(b).
Mat3d Hat(const Vec3d& v);

Quatd ExpQuat(const Vec3d& rotation_vector);
Mat3d Exp(const Vec3d& rotation_vector);
Vec3d Log(const Quatd& q);
Vec3d Log(const Mat3d& rotation);

// Left Jacobian J_l(phi): Exp(phi + d) ~= Exp(J_l d) Exp(phi). Also the V matrix of SE(3) Exp.
Mat3d LeftJacobian(const Vec3d& phi);
Mat3d LeftJacobianInverse(const Vec3d& phi);
// Right Jacobian J_r(phi) = J_l(-phi): Exp(phi + d) ~= Exp(phi) Exp(J_r d).
Mat3d RightJacobian(const Vec3d& phi);
Mat3d RightJacobianInverse(const Vec3d& phi);

}  // namespace dropd::so3
