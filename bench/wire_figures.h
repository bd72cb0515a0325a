// The figures of wire_latency_bench, one function each: what a call costs over the wire, next
// to a baseline measured in the same run (a raw TCP round trip of the same sizes, or another way
// of making the call). A new figure is one more function of this shape, added to the list in
// wire_latency_bench.cc.
#ifndef GYMRPC_BENCH_WIRE_FIGURES_H_
#define GYMRPC_BENCH_WIRE_FIGURES_H_

#include <string>

#include "absl/status/statusor.h"
#include "bench/figure.h"
#include "bench/interleave.h"
#include "bench/tcp_ping_pong.h"

namespace gymrpc::bench {

// What every wire figure measures against. Outlives the figures' calls.
struct WireBench {
  // The gymrpc-server under test, "127.0.0.1:PORT".
  std::string server_target;
  // Connected to a PingPongServer on loopback: the baseline.
  PingPongClient* ping_pong = nullptr;
  // The same server's --listen=unix:PATH, "unix:PATH", and a ping-pong on a Unix socket.
  std::string unix_server_target;
  PingPongClient* unix_ping_pong = nullptr;
  // The bare gRPC echo server (bench/grpc_echo_server.h), "127.0.0.1:PORT": gRPC's floor.
  std::string echo_target;
  InterleaveOptions options;
};

// Unary Step through RemoteEnv (conversions and deadline included, as an agent sees it) on a
// fresh `env_id` with seeded random actions, reset untimed when an episode ends; against a raw
// round trip carrying the serialized StepRequest's size out and the StepResponse's back.
// Target: p50 at most 2x the raw round trip.
absl::StatusOr<Figure> UnaryStepFigure(const WireBench& bench, const std::string& env_id);

// The same Step with MakeOptions::streaming (one Session stream, no call setup per step),
// against a raw round trip of the SessionRequest's and SessionResponse's sizes. Target: p50 at
// most 1.3x the raw round trip.
absl::StatusOr<Figure> StreamingStepFigure(const WireBench& bench, const std::string& env_id);

// StreamingStepFigure over the server's Unix socket ("unix_streaming_step/<env_id>"), against
// the same raw TCP round trip. Target: p50 at most 1.3x.
absl::StatusOr<Figure> UnixStreamingStepFigure(const WireBench& bench, const std::string& env_id);

// The same step against a raw round trip on a Unix socket: what gRPC costs above that floor. No
// target.
absl::StatusOr<Figure> UnixStreamingStepVsUnixRoundTripFigure(const WireBench& bench,
                                                              const std::string& env_id);

// Streaming Step over the Unix socket against streaming Step over TCP: what the socket saves.
// No target.
absl::StatusOr<Figure> UnixVsTcpStreamingStepFigure(const WireBench& bench,
                                                    const std::string& env_id);

// Streaming Step against unary Step, each on its own `env_id`: what the stream saves. No target.
absl::StatusOr<Figure> StreamingVsUnaryStepFigure(const WireBench& bench,
                                                  const std::string& env_id);

// One unary RemoteVectorEnv::Step of `num_envs` copies of `env_id` (seeded random actions,
// autoreset next-step, so no client resets), named "vector_step/<env_id>_x<num_envs>", against
// the vector step's budget: 2x a raw round trip of the VectorStepRequest's and VectorStepResponse's
// sizes plus 1.4x the in-process time of the N steps on one thread over the cores the server
// uses for them (min(N, hardware threads), its default --vector_threads). Both parts are timed
// in the same baseline call, each percentile combined as the budget says. Target: ratio 1.
absl::StatusOr<Figure> VectorStepFigure(const WireBench& bench, const std::string& env_id,
                                        int num_envs, const InterleaveOptions& options);

}  // namespace gymrpc::bench

#endif  // GYMRPC_BENCH_WIRE_FIGURES_H_
