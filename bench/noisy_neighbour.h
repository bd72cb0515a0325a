// NoisyNeighbour: a client that costs the server as much as one client may on the default
// flags, for the fairness figure: on a channel of its own, round after round, it makes a
// GridWorld-v0 of 100x100 cells with four-way slip (a 10 KB request), has the server build and
// send its transition model (160,000 transitions, about 4 MB) and closes it, as the client
// that cut another's CartPole steps from 21,000 to 751 in 10 s did. It runs only while asked,
// so that the same run measures steps with and without it.
#ifndef GYMRPC_BENCH_NOISY_NEIGHBOUR_H_
#define GYMRPC_BENCH_NOISY_NEIGHBOUR_H_

#include <grpcpp/grpcpp.h>

#include <condition_variable>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include "absl/status/status.h"
#include "gymrpc/v1/env_service.grpc.pb.h"

namespace gymrpc::bench {

class NoisyNeighbour {
 public:
  // Connects to `target`; paused until Run.
  explicit NoisyNeighbour(const std::string& target);
  // Stops after the round in progress.
  ~NoisyNeighbour();
  NoisyNeighbour(const NoisyNeighbour&) = delete;
  NoisyNeighbour& operator=(const NoisyNeighbour&) = delete;

  // Starts rounds (back to back) and returns once one is under way; the first error of a round
  // if one failed since the last call.
  absl::Status Run();
  // Stops after the round in progress and returns once it has ended; the same errors as Run.
  absl::Status Pause();

  int rounds() const;

 private:
  void Loop();
  // Make, GetTransitionModel, Close.
  absl::Status OneRound();

  std::unique_ptr<v1::EnvService::Stub> stub_;
  mutable std::mutex mu_;
  std::condition_variable changed_;
  bool running_ = false;
  bool in_round_ = false;
  bool stopping_ = false;
  int rounds_ = 0;
  absl::Status error_;
  std::thread thread_;
};

}  // namespace gymrpc::bench

#endif  // GYMRPC_BENCH_NOISY_NEIGHBOUR_H_
