// Picks the kernels for this CPU. Called at load, never on the infer path.
#include "kernels/kernels.h"

namespace hndp::kernels {
namespace detail {
const KernelSet& PortableKernels() noexcept;
#if HNDP_KERNELS_X86
const KernelSet& Avx2Kernels() noexcept;
const KernelSet& Avx512Kernels() noexcept;
#endif
}  // namespace detail

const char* IsaName(Isa isa) noexcept {
  switch (isa) {
    case Isa::kPortable:
      return "portable";
    case Isa::kAvx2:
      return "avx2";
    case Isa::kAvx512:
      return "avx512";
  }
  return "?";
}

namespace {
bool Supported(Isa isa) noexcept {
  switch (isa) {
    case Isa::kPortable:
      return true;
#if HNDP_KERNELS_X86
    // libgcc's cpu model also checks that the OS saves the wide registers (XCR0).
    case Isa::kAvx2:
      return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
    case Isa::kAvx512:
      return __builtin_cpu_supports("avx512f") && Supported(Isa::kAvx2);
#else
    default:
      return false;
#endif
  }
  return false;
}
}  // namespace

Isa DetectIsa() noexcept {
  if (Supported(Isa::kAvx512)) return Isa::kAvx512;
  if (Supported(Isa::kAvx2)) return Isa::kAvx2;
  return Isa::kPortable;
}

const KernelSet& SelectKernels(Isa isa) noexcept {
#if HNDP_KERNELS_X86
  if (isa == Isa::kAvx512 && Supported(Isa::kAvx512)) return detail::Avx512Kernels();
  if (isa >= Isa::kAvx2 && Supported(Isa::kAvx2)) return detail::Avx2Kernels();
#else
  (void)isa;
#endif
  return detail::PortableKernels();
}

}  // namespace hndp::kernels
