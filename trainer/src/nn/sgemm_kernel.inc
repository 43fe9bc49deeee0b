// Packed single-precision GEMM (GotoBLAS-style blocking) compiled once per
// instruction set by sgemm_avx2.cpp / sgemm_avx512.cpp, which define
// HNDP_SGEMM_NS, HNDP_SGEMM_VBYTES, HNDP_SGEMM_MR, HNDP_SGEMM_NR before
// including this file. It uses only compiler builtins (no library headers),
// so nothing inline is shared with, and possibly taken over by, code built
// for a plainer instruction set.
//
// C[m x n] = (overwrite ? 0 : C) + alpha * op(A) * op(B), row-major; any
// other beta is applied by the caller.

namespace hndp::trainer::nn::HNDP_SGEMM_NS {

namespace {

constexpr int kMr = HNDP_SGEMM_MR;
constexpr int kNr = HNDP_SGEMM_NR;
constexpr int kLanes = HNDP_SGEMM_VBYTES / 4;
constexpr int kVecs = kNr / kLanes;  // vectors per microkernel row
constexpr int kMc = 96, kKc = 256, kNc = 1024;
static_assert(kMc % kMr == 0 && kNc % kNr == 0, "blocking");
static_assert(kMr <= 8, "an A panel's rows fit one 8x8 transpose");
static_assert((kNr & (kNr - 1)) == 0, "gemm.h: GemmPackedBLayout::nr is a power of two");

typedef float Vec __attribute__((vector_size(HNDP_SGEMM_VBYTES)));
typedef float VecU __attribute__((vector_size(HNDP_SGEMM_VBYTES), aligned(4)));

inline int Min(int a, int b) { return a < b ? a : b; }

// Packing transposes (a panel is read along rows and written along columns):
// 8x8 blocks through registers instead of one strided store per float.
typedef float V8 __attribute__((vector_size(32)));
typedef float V8U __attribute__((vector_size(32), aligned(4)));

inline V8 Load8(const float* p) { return *reinterpret_cast<const V8U*>(p); }

// c[j][i] = r[i][j].
inline void Transpose8x8(const V8 r[8], V8 c[8]) {
  V8 t[8], u[8];
  for (int i = 0; i < 8; i += 2) {  // interleave row pairs within 128-bit halves
    t[i] = __builtin_shufflevector(r[i], r[i + 1], 0, 8, 1, 9, 4, 12, 5, 13);
    t[i + 1] = __builtin_shufflevector(r[i], r[i + 1], 2, 10, 3, 11, 6, 14, 7, 15);
  }
  for (int i = 0; i < 8; i += 4)  // then pairs of pairs: 4 rows per 128-bit half
    for (int h = 0; h < 2; ++h) {
      u[i + 2 * h] = __builtin_shufflevector(t[i + h], t[i + 2 + h], 0, 1, 8, 9, 4, 5, 12, 13);
      u[i + 2 * h + 1] =
          __builtin_shufflevector(t[i + h], t[i + 2 + h], 2, 3, 10, 11, 6, 7, 14, 15);
    }
  for (int j = 0; j < 4; ++j) {  // then the halves of rows 0-3 and 4-7
    c[j] = __builtin_shufflevector(u[j], u[j + 4], 0, 1, 2, 3, 8, 9, 10, 11);
    c[j + 4] = __builtin_shufflevector(u[j], u[j + 4], 4, 5, 6, 7, 12, 13, 14, 15);
  }
}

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
    if (rows == kMr) {  // each row contiguous in p: 8 p at a time through a transpose
      const float* src = a + long(i0 + ir) * lda + p0;
      int p = 0;
      for (; p + 8 <= kc; p += 8) {
        V8 r[8], c[8];
        for (int i = 0; i < 8; ++i) r[i] = i < kMr ? alpha * Load8(src + long(i) * lda + p) : V8{};
        Transpose8x8(r, c);
        for (int j = 0; j < 8; ++j) __builtin_memcpy(panel + (p + j) * kMr, &c[j], 4 * kMr);
      }
      for (; p < kc; ++p)
        for (int r = 0; r < kMr; ++r) panel[p * kMr + r] = alpha * src[long(r) * lda + p];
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

// PackA's panels of A(i, p) = rows[i][p / run * run_stride + p % run]
// (gemm.h GemmRunRowsA), read straight from the runs: within a run every row
// is contiguous, so the same 8x8 transposes apply; the same bits as PackA of
// A written out.
void PackARuns(const float* const* rows, int run, long run_stride, int i0, int mc, int p0, int kc,
               float alpha, float* out) {
  for (int ir = 0; ir < mc; ir += kMr) {
    const int nrows = Min(kMr, mc - ir);
    const float* const* rp = rows + i0 + ir;
    float* panel = out + ir * kc;
    for (int p = 0; p < kc;) {
      const int q = (p0 + p) / run, t = p0 + p - q * run;
      const int len = Min(kc - p, run - t);  // columns p .. p + len - 1: one run
      const long off = q * run_stride + t;
      int s = 0;
      if (nrows == kMr)
        for (; s + 8 <= len; s += 8) {
          V8 r[8], c[8];
          for (int i = 0; i < 8; ++i) r[i] = i < kMr ? alpha * Load8(rp[i] + off + s) : V8{};
          Transpose8x8(r, c);
          for (int j = 0; j < 8; ++j) __builtin_memcpy(panel + (p + s + j) * kMr, &c[j], 4 * kMr);
        }
      for (; s < len; ++s)
        for (int r = 0; r < kMr; ++r)
          panel[(p + s) * kMr + r] = alpha * (r < nrows ? rp[r][off + s] : 0.0f);
      p += len;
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
    if (cols == kNr) {  // op(B)(p, j) = b[j][p]: rows of b along p, 8x8 at a time
      static_assert(kNr % 8 == 0, "8x8 transposes tile a B panel");
      const float* src = b + long(j0 + jr) * ldb + p0;
      int p = 0;
      for (; p + 8 <= kc; p += 8)
        for (int c0 = 0; c0 < kNr; c0 += 8) {
          V8 r[8], c[8];
          for (int i = 0; i < 8; ++i) r[i] = Load8(src + long(c0 + i) * ldb + p);
          Transpose8x8(r, c);
          for (int j = 0; j < 8; ++j) __builtin_memcpy(panel + (p + j) * kNr + c0, &c[j], 32);
        }
      for (; p < kc; ++p)
        for (int c = 0; c < kNr; ++c) panel[p * kNr + c] = src[long(c) * ldb + p];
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

// acc[kMr][kVecs] = sum_p apanel[p][r] * bpanel[p][:]; then C += acc, or C = acc
// when `store` (the first k block of a beta = 0 product: acc starts at +0, so
// it is never -0 and equals 0 + acc bit for bit); valid part only.
void Micro(int kc, const float* ap, const float* bp, float* c, int ldc, int rows, int cols,
           bool store) {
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
        *dst = store ? acc[r][v] : *dst + acc[r][v];
      }
    return;
  }
  for (int r = 0; r < rows; ++r) {
    float tile[kNr];
    for (int v = 0; v < kVecs; ++v) *reinterpret_cast<VecU*>(tile + v * kLanes) = acc[r][v];
    float* row = c + long(r) * ldc;
    for (int j = 0; j < cols; ++j) row[j] = store ? tile[j] : row[j] + tile[j];
  }
}

}  // namespace

int PackASize() { return kMc * kKc; }
int PackBSize() { return kKc * kNc; }
void PackedBBlocks(int* kc, int* nc, int* nr) { *kc = kKc, *nc = kNc, *nr = kNr; }

// With `packed_b` (op(B) already in the layout PackB gives each (jc, pc)
// block, blocks one after the other: gemm.h's GemmPackedB) b is not read;
// with `a_rows` (gemm.h's GemmRunRowsA: a_rows, a_run, a_run_stride) a is not.
void Sgemm(bool trans_a, bool trans_b, int m, int n, int k, float alpha, const float* a, int lda,
           const float* const* a_rows, int a_run, long a_run_stride, const float* b, int ldb,
           const float* packed_b, bool overwrite, float* c, int ldc, float* pack_a,
           float* pack_b) {
  for (int jc = 0; jc < n; jc += kNc) {
    const int nc = Min(kNc, n - jc);
    const int ncp = (nc + kNr - 1) / kNr * kNr;
    for (int pc = 0; pc < k; pc += kKc) {
      const int kc = Min(kKc, k - pc);
      const float* bp = pack_b;
      if (packed_b)
        bp = packed_b + long(jc) * k + long(pc) * ncp;
      else
        PackB(trans_b, b, ldb, pc, kc, jc, nc, pack_b);
      for (int ic = 0; ic < m; ic += kMc) {
        const int mc = Min(kMc, m - ic);
        if (a_rows)
          PackARuns(a_rows, a_run, a_run_stride, ic, mc, pc, kc, alpha, pack_a);
        else
          PackA(trans_a, a, lda, ic, mc, pc, kc, alpha, pack_a);
        for (int jr = 0; jr < nc; jr += kNr)
          for (int ir = 0; ir < mc; ir += kMr)
            Micro(kc, pack_a + ir * kc, bp + jr * kc, c + long(ic + ir) * ldc + jc + jr, ldc,
                  Min(kMr, mc - ir), Min(kNr, nc - jr), overwrite && pc == 0);
      }
    }
  }
}

}  // namespace hndp::trainer::nn::HNDP_SGEMM_NS
