# formica_ga: genomes from declared parameters, the study's GA, CMA-ES (pagmo2),
# the optimiser interface, batch evaluation and the resumable evolution driver.
add_library(formica_ga cmaes_optimizer.cc evaluator.cc evolution.cc failures.cc optimizer.cc study_ga.cc)
target_link_libraries(formica_ga PUBLIC formica_core PRIVATE Pagmo::pagmo Boost::serialization)

# formica_mpi: the batch evaluator across processes (OpenMPI); only the
# command line links it, so nothing else depends on MPI.
add_library(formica_mpi mpi_evaluator.cc)
target_link_libraries(formica_mpi PUBLIC formica_ga PRIVATE MPI::MPI_CXX Threads::Threads)
