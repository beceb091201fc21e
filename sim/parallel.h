#pragma once
// Running work on several threads, for every stage that does (mesh orientation, the feasibility
// colouring, the planner's samples, the shake). Workers run on oneTBB: an arena of the asked
// size shares TBB's one thread pool with the other stages and respects the program-wide limit
// of --threads (app::WithThreads). In the ThreadSanitizer build (GRASPSIM_TSAN) the same calls
// run on std::threads instead: libtbb is not instrumented, so TSan cannot see its task hand-offs
// and would report each as a race; on std::threads it sees the thread start and join and checks
// exactly what the work itself shares.

#include <functional>

namespace graspsim::sim {

/// The number of worker threads a stage asked for `threads` uses: `threads` when > 0, else all
/// that the program-wide limit allows (the cores, or --threads).
int WorkerCount(int threads);

/// Runs work(0), ..., work(n-1), n = WorkerCount(threads), on up to n threads (on oneTBB as many
/// as the program-wide limit leaves free, so make each worker a loop taking indices from a shared
/// counter: fewer threads then only mean less parallelism). While they run, the calling thread
/// runs `meanwhile` (when set; e.g. a progress loop that returns once the workers are done), then
/// waits for them (on oneTBB it may run workers not yet started meanwhile). The first exception a worker throws
/// is rethrown here once all have returned.
void RunWorkers(int threads, const std::function<void(int worker)>& work,
                const std::function<void()>& meanwhile = {});

/// Calls body(begin, end) over [0, n) in fixed blocks of `block` indices on `threads` workers
/// (0 = all). The blocks do not depend on the schedule, so neither does a result that depends
/// only on each block. Exceptions as RunWorkers.
void ParallelBlocks(int n, int block, int threads, const std::function<void(int, int)>& body);

}  // namespace graspsim::sim
