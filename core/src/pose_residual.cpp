// The out-of-line destructor keeps PoseResidualModel's vtable in libwisp_core.
#include "wisp/pose_residual.hpp"

namespace wisp {

PoseResidualModel::~PoseResidualModel() = default;

}  // namespace wisp
