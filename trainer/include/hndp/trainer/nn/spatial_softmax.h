// Spatial softmax (Levine, Finn et al. 2016) with a learned temperature t.
// Input [H][W][C]; per channel c, s_c(h,w) = softmax over all (h,w) of a/t and
// the expected image coordinates ex_c = sum s*X(w), ey_c = sum s*Y(h) with
// X(w) = -1 + 2w/(W-1), Y(h) = -1 + 2h/(H-1) (0 when the size is 1).
// Output [ex_0..ex_{C-1}, ey_0..ey_{C-1}]. The one parameter is t itself.
#ifndef HNDP_TRAINER_NN_SPATIAL_SOFTMAX_H_
#define HNDP_TRAINER_NN_SPATIAL_SOFTMAX_H_

#include <vector>

namespace hndp::trainer::nn {

template <typename S>
class SpatialSoftmax {
 public:
  SpatialSoftmax(int h, int w, int c);  // throws std::invalid_argument
  int in_size() const { return h_ * w_ * c_; }
  int out_size() const { return 2 * c_; }
  static constexpr int param_count() { return 1; }

  // `softmax` receives the per-channel distributions (H*W*C, HWC); Backward needs them.
  void Forward(const S* temperature, const S* in, S* out, std::vector<S>& softmax) const;
  // Writes dL/din (overwrites) and adds dL/dt into *dtemperature.
  void Backward(const S* temperature, const S* in, const std::vector<S>& softmax, const S* out,
                const S* dout, S* din, S* dtemperature) const;

 private:
  int h_, w_, c_;
};

}  // namespace hndp::trainer::nn

#endif  // HNDP_TRAINER_NN_SPATIAL_SOFTMAX_H_
