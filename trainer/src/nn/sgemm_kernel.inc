// Packed single-precision GEMM (GotoBLAS-style blocking) compiled once per
// instruction set by sgemm_avx2.cpp / sgemm_avx512.cpp, which define
// HNDP_SGEMM_NS, HNDP_SGEMM_VBYTES, HNDP_SGEMM_MR, HNDP_SGEMM_NR before
// including this file. It uses only compiler builtins (no library headers),
// so nothing inline is shared with, and possibly taken over by, code built
// for a plainer instruction set.
//
// C[m x n] += alpha * op(A) * op(B), row-major; beta is handled by the caller.

namespace hndp::trainer::nn::HNDP_SGEMM_NS {

namespace {

constexpr int kMr = HNDP_SGEMM_MR;
constexpr int kNr = HNDP_SGEMM_NR;
constexpr int kLanes = HNDP_SGEMM_VBYTES / 4;
constexpr int kVecs = kNr / kLanes;  // vectors per microkernel row
constexpr int kMc = 96, kKc = 256, kNc = 1024;
static_assert(kMc % kMr == 0 && kNc % kNr == 0, "blocking");

typedef float Vec __attribute__((vector_size(HNDP_SGEMM_VBYTES)));
typedef float VecU __attribute__((vector_size(HNDP_SGEMM_VBYTES), aligned(4)));

inline int Min(int a, int b) { return a < b ? a : b; }

// A(i, p) of op(A), scaled by alpha, packed in kMr-row panels: panel[p*kMr + r].
// Full panels take branch-free loops (the packing is a large share of a
// convolution's GEMM time); the ragged last panel is zero-padded.
void PackA(bool trans, const float* a, int lda, int i0, int mc, int p0, int kc, float alpha,
           float* out) {
  for (int ir = 0; ir < mc; ir += kMr) {
    const int rows = Min(kMr, mc - ir);
    float* panel = out + ir * kc;
    if (rows == kMr && trans) {  // op(A)(i, p) = a[p][i]: kMr contiguous floats per p
      for (int p = 0; p < kc; ++p) {
        const float* src = a + long(p0 + p) * lda + i0 + ir;
        for (int r = 0; r < kMr; ++r) panel[p * kMr + r] = alpha * src[r];
      }
      continue;
    }
    if (rows == kMr) {  // each row contiguous in p: read along it, write every kMr-th
      for (int r = 0; r < kMr; ++r) {
        const float* src = a + long(i0 + ir + r) * lda + p0;
        for (int p = 0; p < kc; ++p) panel[p * kMr + r] = alpha * src[p];
      }
      continue;
    }
    for (int p = 0; p < kc; ++p) {
      float* dst = panel + p * kMr;
      for (int r = 0; r < kMr; ++r) {
        float v = 0;
        if (r < rows) {
          const long i = i0 + ir + r, pp = p0 + p;
          v = trans ? a[pp * lda + i] : a[i * lda + pp];
        }
        dst[r] = alpha * v;
      }
    }
  }
}

// B(p, j) of op(B) packed in kNr-column panels: panel[p*kNr + c].
void PackB(bool trans, const float* b, int ldb, int p0, int kc, int j0, int nc, float* out) {
  for (int jr = 0; jr < nc; jr += kNr) {
    const int cols = Min(kNr, nc - jr);
    float* panel = out + jr * kc;
    if (cols == kNr && !trans) {
      for (int p = 0; p < kc; ++p) {
        const float* src = b + long(p0 + p) * ldb + j0 + jr;
        for (int c = 0; c < kNr; ++c) panel[p * kNr + c] = src[c];
      }
      continue;
    }
    if (cols == kNr) {  // op(B)(p, j) = b[j][p]: read each column's row along p
      for (int c = 0; c < kNr; ++c) {
        const float* src = b + long(j0 + jr + c) * ldb + p0;
        for (int p = 0; p < kc; ++p) panel[p * kNr + c] = src[p];
      }
      continue;
    }
    for (int p = 0; p < kc; ++p) {
      float* dst = panel + p * kNr;
      const long pp = p0 + p;
      for (int c = 0; c < kNr; ++c) {
        float v = 0;
        if (c < cols) {
          const long j = j0 + jr + c;
          v = trans ? b[j * ldb + pp] : b[pp * ldb + j];
        }
        dst[c] = v;
      }
    }
  }
}

// acc[kMr][kVecs] = sum_p apanel[p][r] * bpanel[p][:]; then C += acc (valid part only).
void Micro(int kc, const float* ap, const float* bp, float* c, int ldc, int rows, int cols) {
  Vec acc[kMr][kVecs];
  for (int r = 0; r < kMr; ++r)
    for (int v = 0; v < kVecs; ++v) acc[r][v] = Vec{};
  for (int p = 0; p < kc; ++p) {
    Vec bv[kVecs];
    for (int v = 0; v < kVecs; ++v)
      bv[v] = *reinterpret_cast<const Vec*>(bp + p * kNr + v * kLanes);
    const float* a = ap + p * kMr;
    for (int r = 0; r < kMr; ++r) {
      const Vec av = Vec{} + a[r];
      for (int v = 0; v < kVecs; ++v) acc[r][v] += av * bv[v];
    }
  }
  if (rows == kMr && cols == kNr) {
    for (int r = 0; r < kMr; ++r)
      for (int v = 0; v < kVecs; ++v) {
        VecU* dst = reinterpret_cast<VecU*>(c + long(r) * ldc + v * kLanes);
        *dst = *dst + acc[r][v];
      }
    return;
  }
  for (int r = 0; r < rows; ++r) {
    float tile[kNr];
    for (int v = 0; v < kVecs; ++v) *reinterpret_cast<VecU*>(tile + v * kLanes) = acc[r][v];
    for (int j = 0; j < cols; ++j) c[long(r) * ldc + j] += tile[j];
  }
}

}  // namespace

int PackASize() { return kMc * kKc; }
int PackBSize() { return kKc * kNc; }

void Sgemm(bool trans_a, bool trans_b, int m, int n, int k, float alpha, const float* a, int lda,
           const float* b, int ldb, float* c, int ldc, float* pack_a, float* pack_b) {
  for (int jc = 0; jc < n; jc += kNc) {
    const int nc = Min(kNc, n - jc);
    for (int pc = 0; pc < k; pc += kKc) {
      const int kc = Min(kKc, k - pc);
      PackB(trans_b, b, ldb, pc, kc, jc, nc, pack_b);
      for (int ic = 0; ic < m; ic += kMc) {
        const int mc = Min(kMc, m - ic);
        PackA(trans_a, a, lda, ic, mc, pc, kc, alpha, pack_a);
        for (int jr = 0; jr < nc; jr += kNr)
          for (int ir = 0; ir < mc; ir += kMr)
            Micro(kc, pack_a + ir * kc, pack_b + jr * kc, c + long(ic + ir) * ldc + jc + jr, ldc,
                  Min(kMr, mc - ir), Min(kNr, nc - jr));
      }
    }
  }
}

}  // namespace hndp::trainer::nn::HNDP_SGEMM_NS
