#pragma once
// A parallel region that costs nothing on one thread.
//
// libgomp makes a team for every `#pragma omp parallel`, one thread or not, and each of that
// team's barriers (the end of the region, of a `for` or a `single`, an explicit `barrier`) ends in
// a futex wake, a system call, whether or not a thread waits. A die step held eleven of them on
// one thread (the pair stage's region, one per wall and the particles' pass): measured at 5 % of
// a 3,000-particle bed's run in system time alone. Called outside any region, the body's orphaned
// `omp for`, `single` and `barrier` bind to the calling thread alone, and libgomp returns from them
// at once (it has no team to wait for): the same work in the same order, without the calls.
//
// The engine's regions are never nested: World's stages are called from the main thread only.
#include <cstddef>
#include <omp.h>

namespace tamp::engine {

// Runs body(t, threads) on each thread t of `threads`: in an OpenMP parallel region where threads
// is above one, on the calling thread otherwise. The body's worksharing constructs are orphaned
// (they are in the body's function, not lexically in the region), so they serve both ways.
// Reductions are the caller's: each thread folds its own totals into the caller's in a named
// `critical` at the body's end (an uncontended lock on one thread; max, integer sums and the
// stage timers only, which no order changes).
template <class Body> void parallel_region(int threads, const Body& body) {
  if (threads <= 1) {
    body(std::size_t{0}, std::size_t{1});
    return;
  }
#pragma omp parallel num_threads(threads)
  body(static_cast<std::size_t>(omp_get_thread_num()),
       static_cast<std::size_t>(omp_get_num_threads()));
}

} // namespace tamp::engine
