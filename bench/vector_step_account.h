// Where a remote vector step's time goes: each part of it timed on its own, interleaved with the
// whole unary RemoteVectorEnv::Step of the same copies (the baseline), so that each figure's
// ratio is the part's share of the whole. What the parts leave is gRPC's per call (its HTTP/2
// framing, the completion queues, the hand-overs between the client's, the io and the pool's
// threads). The parts, named "vector_step_part/<env_id>_x<N>/<part>":
//   server_steps             the N copies stepped in-process on a pool of the server's default
//                            size (min(N, hardware threads)), as the server steps them
//   server_steps_one_thread  the same on one thread: the difference is what the pool costs or
//                            saves (its wake-ups against the work they share out)
//   server_answer            the result to a VectorStepResponse with packed infos, serialized
//   client_conversions       the request built and serialized, the answer parsed and converted
//                            to a VectorStepResult, as RemoteVectorEnv does
//   raw_round_trip           a raw TCP round trip of the two messages' sizes
// No targets: these say what is left to win, not whether a budget was met.
#ifndef GYMRPC_BENCH_VECTOR_STEP_ACCOUNT_H_
#define GYMRPC_BENCH_VECTOR_STEP_ACCOUNT_H_

#include <string>
#include <vector>

#include "bench/print_figures.h"
#include "bench/wire_figures.h"

namespace gymrpc::bench {

// The parts' figures for `num_envs` copies of `env_id`, one FigureFunction each.
std::vector<FigureFunction> VectorStepAccountFigures(const WireBench& bench,
                                                     const std::string& env_id, int num_envs,
                                                     const InterleaveOptions& options);

}  // namespace gymrpc::bench

#endif  // GYMRPC_BENCH_VECTOR_STEP_ACCOUNT_H_
