#pragma once
/// A pin of posing by the character (fit_pose.h): a character vertex and where it should go.
#include <Eigen/Core>

namespace cagelab {

/// A character vertex (its row in the binding) and where it should go.
struct PosePin {
  long vertex = 0;
  Eigen::RowVector3d target = Eigen::RowVector3d::Zero();
};

}  // namespace cagelab
