#include "hndp/version.h"

// The trainer links the runtime; this translation unit keeps the library
// non-empty before any module is added.
namespace hndp::trainer {
const char* TrainerVersion() { return HNDP_VERSION_STRING; }
}  // namespace hndp::trainer
