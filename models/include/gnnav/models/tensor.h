#pragma once
// The one tensor type of the model: a dense row-major matrix (Eigen), in float for training and
// the robot, in double for gradient checks. Vectors are 1-row or 1-column matrices. A node
// feature matrix is [N, F]; per-head features are [N, H*F] with head h in columns
// [h*F, (h+1)*F), so "concatenating heads" is the layout itself and costs nothing.
#include <Eigen/Core>

namespace gnnav::models {

template <class T>
using Matrix = Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
template <class T>
using MatrixMap = Eigen::Map<Matrix<T>>;
template <class T>
using ConstMatrixMap = Eigen::Map<const Matrix<T>>;

}  // namespace gnnav::models
