// A pool of threads for independent work items (the identification's model runs, the node
// optima, best_fit's Jacobians): each item i in [0, count) done once, by one of `threads`
// workers, with a progress line. Part of the io layer (it knows nothing of what it runs).
#pragma once

#include <functional>
#include <string>

namespace taskff {

/// Runs work(worker, i) for every i in [0, count), each once, on max(1, threads) threads;
/// worker in [0, threads) names the thread (for its own scratch). A progress line
/// "label: i/count" goes to stderr (none if label is empty): rewritten in place on a
/// terminal, else a line at every fifth. If work throws, the other items still run; then
/// std::runtime_error names the label and the first failed item (1-based) with its message.
void ParallelFor(int count, int threads, const std::string& label,
                 const std::function<void(int worker, int i)>& work);

}  // namespace taskff
