// C API over Model/Policy: handles, codes, no exceptions across the boundary.
#include "hndp/hndp_runtime.h"

#include <cstdio>
#include <cstring>
#include <memory>
#include <new>

#include "hndp/model.h"
#include "hndp/policy.h"

struct hndp_model {
  std::shared_ptr<const hndp::Model> model;
};

struct hndp_policy {
  std::unique_ptr<hndp::Policy> policy;
  hndp::Status last;
};

namespace {

hndp_status Code(const hndp::Status& s) { return static_cast<hndp_status>(s.code()); }

void CopyError(const hndp::Status& s, char* error, size_t size) {
  if (error == nullptr || size == 0) return;
  std::snprintf(error, size, "%s", s.message());
}

hndp_status Finish(const hndp::Status& s, std::shared_ptr<hndp::Model> m, hndp_model** out,
                   char* error, size_t error_size) {
  CopyError(s, error, error_size);
  if (!s.ok()) return Code(s);
  hndp_model* h = new (std::nothrow) hndp_model;
  if (h == nullptr) {
    CopyError(hndp::Status::Error(hndp::StatusCode::kInternal, "out of memory"), error, error_size);
    return HNDP_INTERNAL;
  }
  h->model = std::move(m);
  *out = h;
  return HNDP_OK;
}

hndp_status LoadPath(const char* path, const hndp::LoadOptions& o, hndp_model** out, char* error,
                     size_t error_size) {
  if (out == nullptr) return HNDP_INVALID_ARGUMENT;
  *out = nullptr;
  if (path == nullptr) {
    CopyError(hndp::Status::Error(hndp::StatusCode::kInvalidArgument, "path is NULL"), error,
              error_size);
    return HNDP_INVALID_ARGUMENT;
  }
  try {
    auto m = std::make_shared<hndp::Model>();
    const hndp::Status s = hndp::Model::Load(path, m.get(), o);
    return Finish(s, std::move(m), out, error, error_size);
  } catch (...) {
    CopyError(hndp::Status::Error(hndp::StatusCode::kInternal, "out of memory"), error, error_size);
    return HNDP_INTERNAL;
  }
}

}  // namespace

extern "C" {

const char* hndp_status_name(hndp_status status) {
  return hndp::StatusCodeName(static_cast<hndp::StatusCode>(status));
}

hndp_status hndp_model_load(const char* path, hndp_model** model, char* error, size_t error_size) {
  return LoadPath(path, hndp::LoadOptions{}, model, error, error_size);
}

hndp_status hndp_model_load_capped(const char* path, size_t max_arena_bytes, hndp_model** model,
                                   char* error, size_t error_size) {
  hndp::LoadOptions o;
  if (max_arena_bytes != 0) o.max_arena_bytes = max_arena_bytes;
  return LoadPath(path, o, model, error, error_size);
}

hndp_status hndp_model_load_bytes(const void* data, size_t size, hndp_model** model, char* error,
                                  size_t error_size) {
  if (model == nullptr) return HNDP_INVALID_ARGUMENT;
  *model = nullptr;
  try {
    auto m = std::make_shared<hndp::Model>();
    const hndp::Status s = hndp::Model::LoadBytes(data, size, m.get());
    return Finish(s, std::move(m), model, error, error_size);
  } catch (...) {
    CopyError(hndp::Status::Error(hndp::StatusCode::kInternal, "out of memory"), error, error_size);
    return HNDP_INTERNAL;
  }
}

void hndp_model_free(hndp_model* model) { delete model; }

int hndp_model_dof(const hndp_model* m) { return m ? m->model->dof() : 0; }
int hndp_model_points(const hndp_model* m) { return m ? m->model->head().points : 0; }
double hndp_model_control_period(const hndp_model* m) {
  return m ? m->model->head().control_period : 0;
}
void hndp_model_input_size(const hndp_model* m, int* width, int* height, int* channels) {
  const hndp::ImageSpec empty{};
  const hndp::ImageSpec& im = m ? m->model->image() : empty;
  if (width) *width = im.width;
  if (height) *height = im.height;
  if (channels) *channels = im.channels;
}
int hndp_model_state_size(const hndp_model* m) { return m ? m->model->state_input().size : 0; }
size_t hndp_model_arena_bytes(const hndp_model* m) { return m ? m->model->arena_bytes() : 0; }
uint64_t hndp_model_content_hash(const hndp_model* m) { return m ? m->model->content_hash() : 0; }

hndp_status hndp_policy_create(const hndp_model* model, hndp_policy** policy, char* error,
                               size_t error_size) {
  if (policy == nullptr) return HNDP_INVALID_ARGUMENT;
  *policy = nullptr;
  if (model == nullptr) {
    CopyError(hndp::Status::Error(hndp::StatusCode::kNotLoaded, "model is NULL"), error,
              error_size);
    return HNDP_NOT_LOADED;
  }
  try {
    auto h = std::make_unique<hndp_policy>();
    const hndp::Status s = hndp::Policy::Create(model->model, &h->policy);
    CopyError(s, error, error_size);
    if (!s.ok()) return Code(s);
    *policy = h.release();
    return HNDP_OK;
  } catch (...) {
    CopyError(hndp::Status::Error(hndp::StatusCode::kInternal, "out of memory"), error, error_size);
    return HNDP_INTERNAL;
  }
}

void hndp_policy_free(hndp_policy* policy) { delete policy; }

hndp_status hndp_policy_infer(hndp_policy* p, const hndp_image* image, const double* q,
                              const double* dq, hndp_trajectory* out) {
  if (p == nullptr) return HNDP_INVALID_ARGUMENT;
  if (image == nullptr || out == nullptr) {
    p->last =
        hndp::Status::Error(hndp::StatusCode::kInvalidArgument, "image or trajectory is NULL");
    return HNDP_INVALID_ARGUMENT;
  }
  const hndp::ImageView view{image->data, image->width, image->height, image->channels,
                             image->row_bytes};
  const hndp::JointState state{q, dq, p->policy->model().dof()};
  hndp::TrajectoryView t;
  p->last = p->policy->Infer(view, state, &t);  // noexcept
  *out = hndp_trajectory{t.points, t.dof, t.period, t.position, t.velocity, t.acceleration};
  return Code(p->last);
}

hndp_status hndp_policy_infer_state(hndp_policy* p, const double* state, int size,
                                    hndp_trajectory* out) {
  if (p == nullptr) return HNDP_INVALID_ARGUMENT;
  if (out == nullptr) {
    p->last = hndp::Status::Error(hndp::StatusCode::kInvalidArgument, "plan is NULL");
    return HNDP_INVALID_ARGUMENT;
  }
  hndp::TrajectoryView t;
  p->last = p->policy->InferState(hndp::StateView{state, size}, &t);  // noexcept
  *out = hndp_trajectory{t.points, t.dof, t.period, t.position, t.velocity, t.acceleration};
  return Code(p->last);
}

const char* hndp_policy_last_error(const hndp_policy* p) { return p ? p->last.message() : ""; }

int hndp_policy_violations(const hndp_policy* p, hndp_violation* out, int capacity) {
  if (p == nullptr) return 0;
  const hndp::SafetyReport& r = p->policy->safety_report();
  for (int i = 0; out != nullptr && i < r.reported && i < capacity; ++i) {
    const hndp::Violation& v = r.violations[i];
    out[i] = hndp_violation{static_cast<int>(v.kind), v.joint, v.point, v.value, v.limit};
  }
  return r.violation_count;
}

}  // extern "C"
