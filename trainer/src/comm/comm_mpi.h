// The MPI world (comm_mpi.cpp), started and stopped by JobScope (comm.h).
// Internal to the trainer; only comm_mpi.cpp includes <mpi.h>.
#ifndef HNDP_TRAINER_COMM_COMM_MPI_H_
#define HNDP_TRAINER_COMM_COMM_MPI_H_

#include "hndp/trainer/comm.h"

namespace hndp::trainer {

// MPI_Init_thread (serialized: worker threads never call MPI) and the world
// communicator. Throws std::runtime_error if MPI cannot start.
Comm* StartMpiWorld();
void StopMpiWorld();

}  // namespace hndp::trainer

#endif  // HNDP_TRAINER_COMM_COMM_MPI_H_
