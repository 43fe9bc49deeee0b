// What one core of this CPU can do, so that a benchmark ratio can be read
// against it (docs/KERNELS.md "Performance"): the CPU model, the cache sizes
// it reports, and the measured single-precision FMA throughput of one core
// for each vector width this CPU runs (AVX-512 and AVX2 on x86-64: some
// CPUs split 512-bit operations in two, so both are measured).
//
// The loop is 12 independent FMA chains (enough to cover a 4-cycle latency
// on 2 pipes; with the two constants it fits the 16 registers of AVX2), timed in thread CPU time
// (the time the core was ours, so other processes on a shared machine do not lower it), best of
// --trials short trials (a peak: noise only ever slows a trial down). Prints one JSON line.
//
//   cpu_peak [--trials N] [--ms M]
#include <time.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <string>

#if defined(__x86_64__)
#include <immintrin.h>
#endif

namespace {

constexpr int kChains = 12;

double ThreadSeconds() {
  timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return double(ts.tv_sec) + 1e-9 * double(ts.tv_nsec);
}

std::string CpuModel() {
  std::ifstream f("/proc/cpuinfo");
  std::string line;
  while (std::getline(f, line)) {
    // x86: "model name"; aarch64 kernels often give only "CPU part".
    if (line.rfind("model name", 0) == 0 || line.rfind("Model", 0) == 0) {
      const size_t colon = line.find(':');
      if (colon != std::string::npos) {
        size_t b = colon + 1;
        while (b < line.size() && line[b] == ' ') ++b;
        return line.substr(b);
      }
    }
  }
  return "unknown";
}

// The loop body: `iters` rounds of kChains FMAs of `Lanes` floats. Returns a
// value that depends on every chain so nothing is optimised away.
#if defined(__x86_64__)
__attribute__((target("avx512f"))) float Avx512Loop(long iters) {
  __m512 acc[kChains];
  for (int i = 0; i < kChains; ++i) acc[i] = _mm512_set1_ps(float(i) * 1e-3f);
  const __m512 a = _mm512_set1_ps(0.999f), b = _mm512_set1_ps(1e-3f);
  for (long n = 0; n < iters; ++n)
#pragma GCC unroll 12  // the chains must live in registers
    for (int i = 0; i < kChains; ++i) acc[i] = _mm512_fmadd_ps(acc[i], a, b);
  __m512 s = acc[0];
  for (int i = 1; i < kChains; ++i) s = _mm512_add_ps(s, acc[i]);
  float out[16];
  _mm512_storeu_ps(out, s);
  return out[0] + out[15];
}

__attribute__((target("avx2,fma"))) float Avx2Loop(long iters) {
  __m256 acc[kChains];
  for (int i = 0; i < kChains; ++i) acc[i] = _mm256_set1_ps(float(i) * 1e-3f);
  const __m256 a = _mm256_set1_ps(0.999f), b = _mm256_set1_ps(1e-3f);
  for (long n = 0; n < iters; ++n)
#pragma GCC unroll 12  // the chains must live in registers
    for (int i = 0; i < kChains; ++i) acc[i] = _mm256_fmadd_ps(acc[i], a, b);
  __m256 s = acc[0];
  for (int i = 1; i < kChains; ++i) s = _mm256_add_ps(s, acc[i]);
  float out[8];
  _mm256_storeu_ps(out, s);
  return out[0] + out[7];
}
#endif

// Portable: 4-lane vectors (SSE2 on x86-64, NEON on aarch64), fused only
// where the target has FMA (the build's -ffp-contract decides).
typedef float V4 __attribute__((vector_size(16)));
float PortableLoop(long iters) {
  V4 acc[kChains];
  for (int i = 0; i < kChains; ++i) acc[i] = V4{} + float(i) * 1e-3f;
  const V4 a = V4{} + 0.999f, b = V4{} + 1e-3f;
  for (long n = 0; n < iters; ++n)
#pragma GCC unroll 12  // the chains must live in registers
    for (int i = 0; i < kChains; ++i) acc[i] = acc[i] * a + b;
  V4 s = acc[0];
  for (int i = 1; i < kChains; ++i) s += acc[i];
  return s[0] + s[3];
}

volatile float g_sink;

// GFLOP/s (2 per lane per FMA) of the best trial of about `ms` ms each.
double Peak(float (*loop)(long), int lanes, int trials, double ms) {
  long iters = 1 << 16;
  for (;;) {  // calibrate: one trial ~ ms
    const double t0 = ThreadSeconds();
    g_sink = loop(iters);
    const double t = ThreadSeconds() - t0;
    if (t > ms * 1e-3 || iters > (1L << 40)) break;
    iters *= 2;
  }
  double best = 0;
  for (int i = 0; i < trials; ++i) {
    const double t0 = ThreadSeconds();
    g_sink = loop(iters);
    const double t = ThreadSeconds() - t0;
    const double gflops = 2.0 * lanes * kChains * double(iters) / t * 1e-9;
    if (gflops > best) best = gflops;
  }
  return best;
}

long CacheBytes(int name) {
  const long v = sysconf(name);
  return v > 0 ? v : 0;
}

}  // namespace

int main(int argc, char** argv) {
  int trials = 7;
  double ms = 40;
  for (int i = 1; i + 1 < argc; i += 2) {
    if (std::strcmp(argv[i], "--trials") == 0) {
      trials = std::atoi(argv[i + 1]);
    } else if (std::strcmp(argv[i], "--ms") == 0) {
      ms = std::atof(argv[i + 1]);
    } else {
      std::fprintf(stderr, "cpu_peak: unknown option '%s' (--trials N, --ms M)\n", argv[i]);
      return 2;
    }
  }
  if (trials < 1 || trials > 1000 || !(ms > 0 && ms <= 10000)) {
    std::fprintf(stderr, "cpu_peak: --trials must be 1..1000 and --ms in (0, 10000]\n");
    return 2;
  }
  std::string model = CpuModel();
  for (char& c : model)
    if (c == '"' || c == '\\') c = ' ';
  std::printf("{\"cpu\": \"%s\", \"cores\": %ld", model.c_str(), sysconf(_SC_NPROCESSORS_ONLN));
#if defined(_SC_LEVEL1_DCACHE_SIZE)
  std::printf(", \"l1d_bytes\": %ld, \"l2_bytes\": %ld, \"l3_bytes\": %ld",
              CacheBytes(_SC_LEVEL1_DCACHE_SIZE), CacheBytes(_SC_LEVEL2_CACHE_SIZE),
              CacheBytes(_SC_LEVEL3_CACHE_SIZE));
#endif
#if defined(__x86_64__)
  __builtin_cpu_init();
  if (__builtin_cpu_supports("avx512f"))
    std::printf(", \"avx512_gflops\": %.1f", Peak(Avx512Loop, 16, trials, ms));
  if (__builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma"))
    std::printf(", \"avx2_gflops\": %.1f", Peak(Avx2Loop, 8, trials, ms));
#endif
  std::printf(", \"portable_gflops\": %.1f}\n", Peak(PortableLoop, 4, trials, ms));
  return 0;
}
