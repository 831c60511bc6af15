#include "analysis/mpi_cluster.h"

#ifdef VSG_ANALYSIS_WITH_MPI
#include <mpi.h>
#endif

#include <atomic>
#include <cstdlib>
#include <stdexcept>
#include <string>

namespace vsg::analysis {
namespace internal {
namespace {

std::atomic<bool> g_mpi_cluster_made{false};

#ifdef VSG_ANALYSIS_WITH_MPI
void Check(int rc, const char* what) {
  if (rc != MPI_SUCCESS) {
    char text[MPI_MAX_ERROR_STRING];
    int len = 0;
    MPI_Error_string(rc, text, &len);
    throw std::runtime_error(std::string("MPI: ") + what + " failed: " + std::string(text, len));
  }
}
#endif

}  // namespace
}  // namespace internal

bool LaunchedByMpiLauncher() {
  return std::getenv("OMPI_COMM_WORLD_SIZE") != nullptr || std::getenv("PMIX_RANK") != nullptr ||
         std::getenv("PMI_RANK") != nullptr;
}

#ifdef VSG_ANALYSIS_WITH_MPI
bool MpiAvailable() { return true; }

MpiCluster::MpiCluster() {
  if (internal::g_mpi_cluster_made.exchange(true)) {
    throw std::runtime_error("MPI: only one MpiCluster per process");
  }
  int initialised = 0;
  MPI_Initialized(&initialised);
  if (initialised == 0) {
    int provided = 0;
    internal::Check(MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided),
                    "MPI_Init_thread");
  }
  internal::Check(MPI_Comm_rank(MPI_COMM_WORLD, &rank_), "MPI_Comm_rank");
  internal::Check(MPI_Comm_size(MPI_COMM_WORLD, &size_), "MPI_Comm_size");
}

MpiCluster::~MpiCluster() {
  int finalised = 0;
  MPI_Finalized(&finalised);
  if (finalised == 0) MPI_Finalize();
}

void MpiCluster::Barrier() { internal::Check(MPI_Barrier(MPI_COMM_WORLD), "MPI_Barrier"); }

std::int64_t MpiCluster::Broadcast(std::int64_t value) {
  long long v = value;
  internal::Check(MPI_Bcast(&v, 1, MPI_LONG_LONG, 0, MPI_COMM_WORLD), "MPI_Bcast");
  return v;
}

bool MpiCluster::AnyTrue(bool value) {
  int in = value ? 1 : 0;
  int out = 0;
  internal::Check(MPI_Allreduce(&in, &out, 1, MPI_INT, MPI_LOR, MPI_COMM_WORLD), "MPI_Allreduce");
  return out != 0;
}

#else
bool MpiAvailable() { return false; }

MpiCluster::MpiCluster() {
  (void)internal::g_mpi_cluster_made;
  throw std::runtime_error(
      "MPI: this vsgrasp was built without MPI (CMake found no MPI); install Open MPI "
      "(libopenmpi-dev) and rebuild to run under mpirun");
}
MpiCluster::~MpiCluster() = default;
void MpiCluster::Barrier() {}
std::int64_t MpiCluster::Broadcast(std::int64_t value) { return value; }
bool MpiCluster::AnyTrue(bool value) { return value; }
#endif

std::unique_ptr<Cluster> MakeCluster() {
  if (LaunchedByMpiLauncher()) return std::make_unique<MpiCluster>();
  return std::make_unique<LocalCluster>();
}

}  // namespace vsg::analysis
