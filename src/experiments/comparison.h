// Comparisons: every learner of a scene's compare section × seeds on the same task
// sequences and held-out set; the table (median, min and max over seeds of R at the
// checkpoints, the learning runs spent, tasks to R = 10 and 20), the held-out and online
// bands and their plots, and R against learning runs. A comparison runs as a sweep over
// learners × seeds (sweep.h: RunComparison), whose collect writes these files.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "src/experiments/run_result.h"
#include "src/experiments/scene.h"

namespace taskff {

/// The folder name of a comparison's run under cells/: "<label>_seed=<seed>" (SafeName).
std::string CompareRunName(const std::string& label, std::uint64_t seed);

/// The median of v, and MedianAndRange: out[0..2] = median, min, max. NaN for an empty v.
double Median(std::vector<double> v);
void MedianAndRange(std::vector<double> v, double* out);

/// The learners' offline work (compare.learners with offline work, e.g. best_fit) done
/// once, on `jobs` threads, into the cache, before the runs that share it start.
void PrecomputeOffline(const Scene& scene, int jobs, const std::string& cache_dir);

/// The comparison files of finished runs, as `taskff compare` writes them:
/// comparison.md/.csv, comparison_heldout.csv and comparison_curves.csv with their
/// plots. dirs[l][s]: the folder of compare.learners[l] on seed s (every learner the
/// same seeds). Returns the table as JSON.
Json WriteComparisonOfRuns(const Scene& scene, const std::string& out_dir,
                           const std::vector<std::vector<std::string>>& dirs);

}  // namespace taskff
