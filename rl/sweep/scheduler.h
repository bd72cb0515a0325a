// RunInParallel: a sweep's scheduler. Jobs are handed out in order to `parallel` worker threads,
// each taking the next job as soon as it is free, and job j goes to server j % num_servers
// (round-robin, so each server holds about parallel / num_servers runs at a time).
#ifndef GYMRPC_RL_SWEEP_SCHEDULER_H_
#define GYMRPC_RL_SWEEP_SCHEDULER_H_

#include <chrono>
#include <cstdint>
#include <functional>

namespace gymrpc::sweep {

// Runs run(0, 0 % num_servers), ..., run(jobs - 1, ...) and returns when all have returned.
// The calling thread calls `tick` every `tick_every` meanwhile (for a progress line).
void RunInParallel(int64_t jobs, int parallel, int num_servers,
                   const std::function<void(int64_t job, int server)>& run,
                   const std::function<void()>& tick,
                   std::chrono::milliseconds tick_every = std::chrono::milliseconds(500));

}  // namespace gymrpc::sweep

#endif  // GYMRPC_RL_SWEEP_SCHEDULER_H_
