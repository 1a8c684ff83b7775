// Small tensor vocabulary on Eigen 3x3 matrices: deviator, von Mises measure, sym/skew parts.
#pragma once

#include <Eigen/Dense>
#include <cmath>

namespace mgd {

using Mat3 = Eigen::Matrix3d;
using Vec3 = Eigen::Vector3d;

inline Mat3 identity3() { return Mat3::Identity(); }

/// Deviatoric part A' = A - tr(A)/3 I.
inline Mat3 dev(const Mat3& A) { return A - (A.trace() / 3.0) * Mat3::Identity(); }

/// Symmetric part.
inline Mat3 sym(const Mat3& A) { return 0.5 * (A + A.transpose()); }

/// Skew part.
inline Mat3 skew(const Mat3& A) { return 0.5 * (A - A.transpose()); }

/// Double contraction A:B.
inline double ddot(const Mat3& A, const Mat3& B) { return (A.array() * B.array()).sum(); }

/// von Mises equivalent of a deviator s: sqrt(3/2 s:s)  (SPEC §3.5).
inline double vonMises(const Mat3& s) { return std::sqrt(1.5 * ddot(s, s)); }

/// Row-major component index 0..8 for F11..F33.
inline int componentIndex(int i, int j) { return 3 * i + j; }

}  // namespace mgd
