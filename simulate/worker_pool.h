#pragma once
// The process's worker threads, started on first need and kept: parallel_for (parallel_for.h) runs
// its bodies on them instead of starting threads for every call (the verification makes hundreds of
// calls) and instead of on the caller, whose per-thread buffers would sit on the caller's heap beside
// the shared read-only data and share its cache lines.
#include <functional>

namespace isu {

// Runs task() on `copies` workers at once (each copy on its own thread) and returns when every copy
// has returned. task must not throw. Called from a worker itself it runs the copies in turn on that
// thread (a nested call cannot wait for workers that are all busy with its caller).
void run_on_workers(int copies, const std::function<void()>& task);

}  // namespace isu
