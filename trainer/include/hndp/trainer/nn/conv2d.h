// 2-D convolution, channels last. Input [H][W][C], weights OHWI
// [out_c][kernel][kernel][in_c], bias [out_c], output [OH][OW][out_c], zero
// padding `pad` on all four sides, OH = (H + 2*pad - kernel) / stride + 1.
// Implemented as blocked im2col + GEMM, so the trainer needs no scratch larger
// than one block of output rows; an unpadded forward on a packing GEMM kernel
// skips the im2col copy (the kernel packs the patches from the image, gemm.h
// GemmRunRowsA), with the same bits.
#ifndef HNDP_TRAINER_NN_CONV2D_H_
#define HNDP_TRAINER_NN_CONV2D_H_

#include <vector>

namespace hndp::trainer::nn {

struct GemmPackedBLayout;  // gemm.h

struct Conv2dShape {
  int in_h = 0, in_w = 0, in_c = 0;
  int out_c = 0;
  int kernel = 1;
  int stride = 1;
  int pad = 0;

  int out_h() const { return (in_h + 2 * pad - kernel) / stride + 1; }
  int out_w() const { return (in_w + 2 * pad - kernel) / stride + 1; }
  int patch() const { return kernel * kernel * in_c; }  // one im2col row
  int weight_count() const { return out_c * patch(); }
  int param_count() const { return weight_count() + out_c; }  // weights then bias
  int in_size() const { return in_h * in_w * in_c; }
  int out_size() const { return out_h() * out_w() * out_c; }
  // 2 FLOP per multiply-add, forward only.
  double forward_flops() const { return 2.0 * out_h() * out_w() * out_c * patch(); }
};

// Parameters are one array: weights (OHWI) followed by the bias.
template <typename S>
class Conv2d {
 public:
  explicit Conv2d(const Conv2dShape& shape);  // throws std::invalid_argument
  const Conv2dShape& shape() const { return shape_; }

  // out = conv(in) + bias. `scratch` is resized as needed (no allocation once warm).
  void Forward(const S* params, const S* in, S* out, std::vector<S>& scratch) const;

  // Given dL/dout: adds dL/dparams into `dparams` and, if `din` is not null,
  // writes dL/din (overwrites).
  void Backward(const S* params, const S* in, const S* dout, S* din, S* dparams,
                std::vector<S>& scratch) const;

 private:
  void Im2Col(const S* in, int row0, int rows, S* col) const;
  void Col2ImAdd(const S* col, int row0, int rows, S* din) const;
  // Adds one block's weight gradient; col: scratch for its im2col block,
  // written in `packed` when it has panels.
  void AddWeightGradient(const GemmPackedBLayout& packed, const S* in, int row0, int rows,
                         const S* g, S* col, S* dweights) const;

  Conv2dShape shape_;
  int block_rows_;  // output positions per im2col block
};

}  // namespace hndp::trainer::nn

#endif  // HNDP_TRAINER_NN_CONV2D_H_
