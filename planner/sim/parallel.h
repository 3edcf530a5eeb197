#pragma once
// An OpenMP loop whose bodies may throw: the first exception's message is rethrown after the loop
// (an exception must not escape an OpenMP region).
#include <cstdint>
#include <exception>
#include <stdexcept>
#include <string>

#include <omp.h>

namespace rcap {

/// Runs body(i, thread) for every i in [begin, end) on `threads` threads, dynamically scheduled one
/// index at a time. `thread` is the OpenMP thread number (index into per-thread workspaces).
template <typename F>
void ParallelFor(std::int64_t begin, std::int64_t end, int threads, F&& body) {
  bool failed = false;
  std::string error;
#pragma omp parallel for num_threads(threads) schedule(dynamic, 1)
  for (std::int64_t i = begin; i < end; ++i) {
    try {
      body(i, omp_get_thread_num());
    } catch (const std::exception& e) {
#pragma omp critical(rcap_parallel_for_error)
      if (!failed) {
        failed = true;
        error = e.what();
      }
    }
  }
  if (failed) throw std::runtime_error(error);
}

}  // namespace rcap
