#pragma once
// `eelab sweep … --db postgresql://… [--slurm N]`: a sweep spread over workers. The sweep and its
// points (as runs for the shared queue, db/job_queue.hpp) go into the shared store at once, so
// the dashboard shows its progress; with --slurm N an N-task Slurm job array of `eelab worker`
// processes runs them (sbatch). Each point is counted in its sweep in the transaction that ends
// it. With --wait it returns when every point has ended.

#include <string>
#include <vector>

#include "sweep/grid.hpp"

namespace eelab::cli {

struct ClusterSweepOptions {
  std::string db;                        // postgresql://…
  int slurm_tasks = 0;                   // 0: no job array (workers started some other way)
  std::vector<std::string> sbatch_args;  // passed to sbatch before the script
  int worker_idle_s = 10;                // --exit-when-idle of each task
  bool wait = false;
};

// Prints the sweep id as the first line of stdout (then, with --wait, a summary). Exit status:
// 0 (with --wait: every point completed), 1 (a store or sbatch failure, or a point not completed).
int run_cluster_sweep(const sweep::SweepSpec& spec, const std::vector<sweep::Point>& points,
                      const ClusterSweepOptions& o);

}  // namespace eelab::cli
