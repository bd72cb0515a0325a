// The figures of the bare gRPC echo (bench/grpc_echo_server.h): what gRPC itself costs for a
// step's messages, measured in the same run as gymrpc's step figures, so that a reader sees
// (a) gRPC's floor as a ratio to the raw TCP round trip and (b) how far gymrpc's server is above
// that floor. Each figure takes the sizes of `env_id`'s step messages as the step figures'
// baselines do (RemoteStepProbe). None has a target: the echo is a floor, not a goal.
#ifndef GYMRPC_BENCH_ECHO_FIGURES_H_
#define GYMRPC_BENCH_ECHO_FIGURES_H_

#include <string>

#include "absl/status/statusor.h"
#include "bench/figure.h"
#include "bench/wire_figures.h"

namespace gymrpc::bench {

// "grpc_echo_unary/<env_id>": Unary echo calls, sized as a unary Step's StepRequest and
// StepResponse, against a raw round trip of the same sizes (unary_step's baseline).
absl::StatusOr<Figure> GrpcEchoUnaryFigure(const WireBench& bench, const std::string& env_id);

// "grpc_echo_stream/<env_id>": echoes on one Stream call, sized as a streaming step's
// SessionRequest and SessionResponse, against a raw round trip of the same sizes
// (streaming_step's baseline).
absl::StatusOr<Figure> GrpcEchoStreamFigure(const WireBench& bench, const std::string& env_id);

// "streaming_step_vs_grpc_echo/<env_id>": streaming Step through RemoteEnv against the echo
// stream of the same sizes: what gymrpc adds on top of gRPC, as a ratio (1 is the floor).
absl::StatusOr<Figure> StreamingStepVsGrpcEchoFigure(const WireBench& bench,
                                                     const std::string& env_id);

}  // namespace gymrpc::bench

#endif  // GYMRPC_BENCH_ECHO_FIGURES_H_
