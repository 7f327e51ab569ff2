# Monte Carlo, the batch engine: randomisation, experiment designs, the worker pool, the
# episode table and batch summary, shards, MPI ranks (the statistics are bench/stats/, the
# studies flown on the engine bench/studies/).
deltabench_module(montecarlo
  SOURCES
    batch.cc
    design.cc
    batch_summary.cc
    episode_table.cc
    mpi_batch.cc
    randomize.cc
    shard.cc
    worker_pool.cc
  PUBLIC_DEPS deltabench::episode deltabench::stats)

# optional MPI component: `mpirun -np N deltabench batch ...` (mpi_batch.cc)
find_package(MPI COMPONENTS CXX QUIET)
if(MPI_CXX_FOUND)
  target_link_libraries(deltabench_montecarlo PRIVATE MPI::MPI_CXX)
  target_compile_definitions(deltabench_montecarlo PRIVATE DELTABENCH_HAVE_MPI=1)
  message(STATUS "deltabench: MPI component on (MPI ${MPI_CXX_VERSION})")
else()
  message(STATUS "deltabench: MPI component off (no MPI found; install libopenmpi-dev)")
endif()

deltabench_test(montecarlo_randomize_test SOURCES test/randomize_test.cc
  DEPS deltabench::montecarlo LABELS unit)
