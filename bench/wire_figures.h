// The figures of wire_latency_bench, one function each: what a call costs over the wire, next
// to a raw TCP round trip of the same sizes measured in the same run. A new figure (streaming
// step, vector step with N copies, ...) is one more function of this shape, added to the list in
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
  InterleaveOptions options;
};

// Unary Step through RemoteEnv (conversions and deadline included, as an agent sees it) on a
// fresh `env_id` with seeded random actions, reset untimed when an episode ends; against a raw
// round trip carrying the serialized StepRequest's size out and the StepResponse's back.
// Target: p50 at most 2x the raw round trip.
absl::StatusOr<Figure> UnaryStepFigure(const WireBench& bench, const std::string& env_id);

}  // namespace gymrpc::bench

#endif  // GYMRPC_BENCH_WIRE_FIGURES_H_
