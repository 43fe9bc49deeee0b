// Internal: loading the input of a state-input model (schema v2, docs/MODEL.md).
#pragma once

#include "hndp/status.h"
#include "model/model_impl.h"

namespace hndp {
namespace fb {
struct ImageSpec;
struct StateInput;
}  // namespace fb

// Checks `in` against the already loaded robot (the joint offsets need its dof)
// and fills m->state; `image` must be the empty table a state model carries.
Status CheckStateInput(const fb::StateInput& in, const fb::ImageSpec& image, Model::Impl* m);

}  // namespace hndp
