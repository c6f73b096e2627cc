#ifndef FWUAV_EXPERIMENTS_DISTRIBUTED_H_
#define FWUAV_EXPERIMENTS_DISTRIBUTED_H_

// The few collective operations a distributed sweep needs, behind a small interface: a serial
// implementation (one rank) and, when built with FWUAV_WITH_MPI, MPI_COMM_WORLD. Nothing else
// in fwuav knows about MPI.

#include <memory>

namespace fwuav {

class Communicator {
 public:
  virtual ~Communicator() = default;
  // This process's rank in [0, size()).
  virtual int rank() const = 0;
  virtual int size() const = 0;
  // Processes launched on this node (to share its cores); 1 when unknown.
  virtual int local_size() const { return 1; }
  // Collective: every rank must call it, in the same order. Returns the largest `value` over
  // all ranks once every rank has called it (so it is also a barrier).
  virtual int AllMax(int value) = 0;
};

class SerialCommunicator : public Communicator {
 public:
  int rank() const override { return 0; }
  int size() const override { return 1; }
  int AllMax(int value) override { return value; }
};

// MPI_COMM_WORLD if this build has MPI and the process was started by an MPI launcher (mpirun,
// srun: its environment variables are present), else a SerialCommunicator. MPI is initialised
// here and finalised when the returned object is destroyed.
std::unique_ptr<Communicator> MakeCommunicator();

// Whether this build was compiled with FWUAV_WITH_MPI.
bool MpiAvailable();

}  // namespace fwuav

#endif  // FWUAV_EXPERIMENTS_DISTRIBUTED_H_
