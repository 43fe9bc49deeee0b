// Model::Load for state-input models: the observation normaliser and the joint
// offsets the NDP head starts from. Every refusal names the field.
#include "model/state_input.h"

#include <cmath>
#include <cstring>

#include "hndp_model_generated.h"

namespace hndp {
namespace {

// Copies a [double] vector with memcpy: the Verifier checks the length field's
// alignment, not the elements', so a hostile file may put doubles off 8 bytes.
void CopyDoubles(const flatbuffers::Vector<double>& v, std::vector<double>* out) {
  out->resize(v.size());
  if (v.size() != 0) std::memcpy(out->data(), v.Data(), v.size() * sizeof(double));
}

}  // namespace

Status CheckStateInput(const fb::StateInput& in, const fb::ImageSpec& image, Model::Impl* m) {
  if (image.width() != 0 || image.height() != 0 || image.channels() != 0 ||
      image.max_input_width() != 0 || image.max_input_height() != 0 || image.mean() != nullptr ||
      image.std() != nullptr)
    return Status::Error(StatusCode::kBadImageSpec,
                         "image: must be empty in a state-input model (state_input is set)");
  const uint32_t n = in.size();
  if (n < 1 || n > uint32_t(kMaxStateSize))
    return Status::Error(StatusCode::kBadStateInput, "state_input.size is %u (need 1..%d)", n,
                         kMaxStateSize);
  const struct {
    const char* name;
    const flatbuffers::Vector<double>* v;
  } arrays[] = {{"state_input.mean", in.mean()}, {"state_input.variance", in.variance()}};
  for (const auto& a : arrays) {
    if (a.v == nullptr)
      return Status::Error(StatusCode::kBadStateInput, "%s: missing (need %u values)", a.name, n);
    if (a.v->size() != n)
      return Status::Error(StatusCode::kBadStateInput, "%s has %u values, state_input.size is %u",
                           a.name, a.v->size(), n);
  }
  const double eps = in.epsilon(), clip = in.clip();
  if (!(std::isfinite(eps) && eps >= 0))
    return Status::Error(StatusCode::kBadStateInput,
                         "state_input.epsilon is %g (need finite, >= 0)", eps);
  if (!(std::isfinite(clip) && clip > 0))
    return Status::Error(StatusCode::kBadStateInput, "state_input.clip is %g (need finite, > 0)",
                         clip);
  CopyDoubles(*in.mean(), &m->state_mean);
  CopyDoubles(*in.variance(), &m->state_variance);
  m->state_inv_std.resize(n);
  for (uint32_t i = 0; i < n; ++i) {
    const double mean = m->state_mean[i], var = m->state_variance[i];
    if (!std::isfinite(mean))
      return Status::Error(StatusCode::kBadStateInput, "state_input.mean[%u] is %s", i,
                           std::isnan(mean) ? "NaN" : "Inf");
    if (!(std::isfinite(var) && var > 0))
      return Status::Error(StatusCode::kBadStateInput,
                           "state_input.variance[%u] is %g (need finite, > 0)", i, var);
    m->state_inv_std[i] = 1.0 / std::sqrt(var + eps);
  }
  // Offsets: each a block of dof values inside the observation (64-bit sums:
  // a hostile offset near 2^32 must not wrap).
  const int dof = m->robot.dof;
  const struct {
    const char* name;
    uint32_t offset;
  } offsets[] = {{"state_input.joint_position_offset", in.joint_position_offset()},
                 {"state_input.joint_velocity_offset", in.joint_velocity_offset()}};
  for (const auto& o : offsets) {
    if (uint64_t(o.offset) + uint64_t(dof) > n)
      return Status::Error(StatusCode::kBadStateInput,
                           "%s %u + %d joints is past state_input.size %u", o.name, o.offset, dof,
                           n);
  }
  const uint32_t p = in.joint_position_offset(), v = in.joint_velocity_offset();
  if ((p < v ? v - p : p - v) < uint32_t(dof))
    return Status::Error(StatusCode::kBadStateInput,
                         "state_input.joint_position_offset %u and joint_velocity_offset %u "
                         "overlap (%d joints each)",
                         p, v, dof);
  StateInputInfo& s = m->state;
  s.size = int(n);
  s.mean = m->state_mean.data();
  s.variance = m->state_variance.data();
  s.epsilon = eps;
  s.clip = clip;
  s.joint_position_offset = int(in.joint_position_offset());
  s.joint_velocity_offset = int(in.joint_velocity_offset());
  m->input_kind = InputKind::kState;
  return Status::Ok();
}

}  // namespace hndp
