// Vector and matrix types used by the geometry, contact and simulation libraries: thin
// aliases on Eigen so that the physics code reads like the equations (DESIGN.md §2).
#pragma once
#include <Eigen/Core>
#include <Eigen/Geometry>

namespace graintrace::geom {

using Vec3 = Eigen::Vector3d;      ///< a point or a vector in world (Cartesian) coordinates
using Mat3 = Eigen::Matrix3d;      ///< a 3x3 tensor (cell matrix, stress, velocity gradient)
using Vec3i = Eigen::Vector3i;     ///< an integer lattice shift (periodic image)
using Quat = Eigen::Quaterniond;   ///< a unit quaternion, body to world

}  // namespace graintrace::geom
