#include "src/io/parallel.h"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <exception>
#include <mutex>
#include <stdexcept>
#include <thread>
#include <vector>

namespace taskff {

void ParallelFor(int count, int threads, const std::string& label,
                 const std::function<void(int worker, int i)>& work) {
  std::atomic<int> next{0};
  std::atomic<int> done{0};
  const bool tty = isatty(fileno(stderr)) != 0;
  std::mutex mutex;
  std::string failure;
  auto worker = [&](int w) {
    for (int i = next++; i < count; i = next++) {
      try {
        work(w, i);
      } catch (const std::exception& e) {
        std::lock_guard<std::mutex> lock(mutex);
        if (failure.empty()) failure = std::to_string(i + 1) + ": " + e.what();
      }
      const int finished = ++done;
      if (label.empty()) continue;
      std::lock_guard<std::mutex> lock(mutex);
      if (tty)
        std::fprintf(stderr, "\r%s: %d/%d", label.c_str(), finished, count);
      else if (finished % std::max(1, count / 5) == 0 || finished == count)
        std::fprintf(stderr, "%s: %d/%d\n", label.c_str(), finished, count);
    }
  };
  std::vector<std::thread> pool;
  for (int t = 0; t < std::max(1, threads); ++t) pool.emplace_back(worker, t);
  for (std::thread& t : pool) t.join();
  if (tty && !label.empty()) std::fprintf(stderr, "\n");
  if (!failure.empty()) throw std::runtime_error(label + " failed at task " + failure);
}

}  // namespace taskff
