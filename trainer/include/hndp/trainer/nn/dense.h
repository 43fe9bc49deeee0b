// Fully connected layer y = W x + b, W row-major [out][in], parameters are
// W followed by b (the runtime's layout).
#ifndef HNDP_TRAINER_NN_DENSE_H_
#define HNDP_TRAINER_NN_DENSE_H_

namespace hndp::trainer::nn {

template <typename S>
class Dense {
 public:
  Dense(int in, int out);  // throws std::invalid_argument
  int in() const { return in_; }
  int out() const { return out_; }
  int param_count() const { return out_ * in_ + out_; }

  void Forward(const S* params, const S* x, S* y) const;
  // Adds dL/dparams; writes dL/dx (overwrites) when dx is not null.
  void Backward(const S* params, const S* x, const S* dy, S* dx, S* dparams) const;

 private:
  int in_, out_;
};

}  // namespace hndp::trainer::nn

#endif  // HNDP_TRAINER_NN_DENSE_H_
