#pragma once
/// @file
/// The MPI implementation of analysis::Cluster (target vsgrasp::analysis_mpi, the only one that
/// links MPI): `mpirun -n K vsgrasp coverage …` splits a sweep over K ranks (see RunCoverage).

#include <memory>

#include "analysis/coverage.h"

namespace vsg::analysis {

/// Whether this process was started by mpirun / an MPI launcher (Open MPI's OMPI_COMM_WORLD_SIZE
/// or PMIx's PMIX_RANK in the environment).
[[nodiscard]] bool LaunchedByMpiLauncher();

/// Whether this build links MPI.
[[nodiscard]] bool MpiAvailable();

/// MPI_COMM_WORLD as a Cluster. The constructor initialises MPI (MPI_THREAD_FUNNELED: only the
/// thread that made the cluster calls MPI; trial worker threads never do) and the destructor
/// finalises it. One per process.
/// @throws std::runtime_error if MPI cannot be initialised, a second MpiCluster is made, or
/// the build has no MPI (MpiAvailable() is false; the message says so).
class MpiCluster final : public Cluster {
 public:
  MpiCluster();
  ~MpiCluster() override;
  MpiCluster(const MpiCluster&) = delete;
  MpiCluster& operator=(const MpiCluster&) = delete;

  [[nodiscard]] int rank() const override { return rank_; }
  [[nodiscard]] int size() const override { return size_; }
  void Barrier() override;
  [[nodiscard]] std::int64_t Broadcast(std::int64_t value) override;
  [[nodiscard]] bool AnyTrue(bool value) override;

 private:
  int rank_ = 0;
  int size_ = 1;
};

/// An MpiCluster when launched by an MPI launcher, else a LocalCluster.
[[nodiscard]] std::unique_ptr<Cluster> MakeCluster();

}  // namespace vsg::analysis
