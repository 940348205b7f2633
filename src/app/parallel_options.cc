#include "app/commands.h"

namespace formica::app {

void AddParallelOptions(CLI::App& app, int& threads, bool& mpi) {
  CLI::Option* t = app.add_option("--threads", threads, "worker threads (0 = all cores)")->check(CLI::Range(0, 4096));
  app.add_flag("--mpi", mpi, "evaluate across the ranks of an MPI job: mpirun -np N formica ... --mpi")->excludes(t);
}

}  // namespace formica::app
