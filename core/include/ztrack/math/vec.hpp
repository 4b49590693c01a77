// Fixed-size Eigen types used across the core (never dynamic-size).
#pragma once

#include <Eigen/Core>

namespace ztrack {

template <class S> using Vec2 = Eigen::Matrix<S, 2, 1>;
template <class S> using Vec4 = Eigen::Matrix<S, 4, 1>;
template <class S> using Mat2 = Eigen::Matrix<S, 2, 2>;
template <class S, int N> using VecN = Eigen::Matrix<S, N, 1>;
template <class S, int R, int C> using Mat = Eigen::Matrix<S, R, C>;

}  // namespace ztrack
