#include "hndp/version.h"

namespace hndp {
const char* Version() { return HNDP_VERSION_STRING; }
}  // namespace hndp
