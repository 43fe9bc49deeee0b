// The rounds of observations that are not Algorithm 1's rounds 0..K-1: the
// pretraining stream and writing's real digits. An observation's `round`
// says which scene its image shows (image_sources.cpp renders it,
// training_inputs.cpp makes them). Internal to the trainer.
#ifndef HNDP_TRAINER_DRIVER_OBSERVATION_ROUNDS_H_
#define HNDP_TRAINER_DRIVER_OBSERVATION_ROUNDS_H_

namespace hndp::trainer::driver {

// Round of the scenes of the pretraining stream: the object anywhere over the
// training area; writing: the digit in other people's handwriting.
constexpr int kPretrainRound = 1000;
// Writing's real handwriting in that stream (TrainConfig::pretrain_digits):
// an MNIST digit of the training part picked by the seed, the seed-th
// held-out MNIST digit (pretraining's score only), a user's image file.
constexpr int kRealDigitRound = kPretrainRound + 1;
constexpr int kHeldOutDigitRound = kPretrainRound + 2;
constexpr int kUserDigitRound = kPretrainRound + 3;

}  // namespace hndp::trainer::driver

#endif  // HNDP_TRAINER_DRIVER_OBSERVATION_ROUNDS_H_
