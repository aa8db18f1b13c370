// Eigen aliases used across core/. Patterns are columns: a batch of P patterns
// with n values each is an n x P matrix, so a batch forward pass is one
// matrix product.
#ifndef ROBOEMU_CORE_BASE_EIGEN_H_
#define ROBOEMU_CORE_BASE_EIGEN_H_

#include <Eigen/Core>

namespace roboemu {

template <typename Scalar>
using MatrixX = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;
template <typename Scalar>
using VectorX = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;

using Eigen::MatrixXd;
using Eigen::VectorXd;

}  // namespace roboemu

#endif  // ROBOEMU_CORE_BASE_EIGEN_H_
