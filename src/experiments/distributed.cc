#include "experiments/distributed.h"

#include <cstdlib>

#ifdef FWUAV_WITH_MPI
#include <mpi.h>
#endif

namespace fwuav {
namespace {

#ifdef FWUAV_WITH_MPI
// Set by OpenMPI's mpirun, MPICH/Hydra and Slurm's srun respectively.
bool LaunchedByMpi() {
  for (const char* var : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_RANK", "SLURM_PROCID"}) {
    if (std::getenv(var) != nullptr) return true;
  }
  return false;
}

class MpiCommunicator : public Communicator {
 public:
  MpiCommunicator() {
    int initialized = 0;
    MPI_Initialized(&initialized);
    if (!initialized) {
      MPI_Init(nullptr, nullptr);
      owner_ = true;
    }
    MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
    MPI_Comm_size(MPI_COMM_WORLD, &size_);
    MPI_Comm local;
    MPI_Comm_split_type(MPI_COMM_WORLD, MPI_COMM_TYPE_SHARED, rank_, MPI_INFO_NULL, &local);
    MPI_Comm_size(local, &local_size_);
    MPI_Comm_free(&local);
  }
  ~MpiCommunicator() override {
    if (owner_) MPI_Finalize();
  }
  MpiCommunicator(const MpiCommunicator&) = delete;
  MpiCommunicator& operator=(const MpiCommunicator&) = delete;

  int rank() const override { return rank_; }
  int size() const override { return size_; }
  int local_size() const override { return local_size_; }
  int AllMax(int value) override {
    int out = value;
    MPI_Allreduce(&value, &out, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
    return out;
  }

 private:
  bool owner_ = false;
  int rank_ = 0, size_ = 1, local_size_ = 1;
};
#endif

}  // namespace

std::unique_ptr<Communicator> MakeCommunicator() {
#ifdef FWUAV_WITH_MPI
  if (LaunchedByMpi()) return std::make_unique<MpiCommunicator>();
#endif
  return std::make_unique<SerialCommunicator>();
}

bool MpiAvailable() {
#ifdef FWUAV_WITH_MPI
  return true;
#else
  return false;
#endif
}

}  // namespace fwuav
