// Numbers every layer uses, defined once (header only, no dependencies).
#pragma once

namespace hndp {

inline constexpr double kPi = 3.14159265358979323846;

}  // namespace hndp
