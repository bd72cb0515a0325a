// A random agent on Taxi-v3 over gRPC: make, reset with a seed, step until the episode ends,
// render as text, close. Start a server first (scripts/run), then:
//   build/examples/random_agent [--target=127.0.0.1:50051] [--env=Taxi-v3] [--seed=42]
#include <iostream>
#include <string>

#include "client_cpp/remote_env.h"
#include "gflags/gflags.h"

DEFINE_string(target, "127.0.0.1:50051", "the gymrpc-server to use");
DEFINE_string(env, "Taxi-v3", "the environment to play (one that renders ansi)");
DEFINE_uint64(seed, 42, "seeds the reset and the random actions");

int main(int argc, char** argv) {
  gflags::ParseCommandLineFlags(&argc, &argv, true);
  const std::string& target = FLAGS_target;
  const std::string& env_id = FLAGS_env;
  const uint64_t seed = FLAGS_seed;

  auto env = gymrpc::client::RemoteEnv::Make(target, env_id, {}, {.render_mode = "ansi"});
  if (!env.ok()) {
    std::cerr << "cannot make " << env_id << " on " << target << ": " << env.status() << "\n";
    return 1;
  }
  std::cout << env_id << ": observations " << (*env)->observation_space().ToString() << ", actions "
            << (*env)->action_space().ToString() << "\n";

  auto reset = (*env)->Reset(seed);
  if (!reset.ok()) {
    std::cerr << "reset failed: " << reset.status() << "\n";
    return 1;
  }
  std::cout << "reset(seed=" << seed << ") -> " << reset->observation.DebugString() << "\n"
            << std::get<std::string>(*(*env)->Render());

  gymrpc::Rng rng(seed);
  double episode_return = 0.0;
  int steps = 0;
  for (bool done = false; !done; ++steps) {
    auto step = (*env)->Step((*env)->action_space().Sample(rng));
    if (!step.ok()) {
      std::cerr << "step failed: " << step.status() << "\n";
      return 1;
    }
    episode_return += step->reward;
    done = step->terminated || step->truncated;
    if (done) {
      std::cout << std::get<std::string>(*(*env)->Render()) << "episode ended after " << steps + 1
                << " steps (" << (step->terminated ? "terminated" : "truncated") << "), return "
                << episode_return << "\n";
    }
  }
  if (absl::Status closed = (*env)->Close(); !closed.ok()) {
    std::cerr << "close failed: " << closed << "\n";
    return 1;
  }
  return 0;
}
