// A random agent on Taxi-v3 over gRPC: make, reset with a seed, step until the episode ends,
// render as text, close. Start a server first (scripts/run), then:
//   build/examples/random_agent [--target=127.0.0.1:50051] [--env=Taxi-v3] [--seed=42]
#include <iostream>
#include <string>

#include "absl/strings/match.h"
#include "client_cpp/remote_env.h"

namespace {

// The value of --name=value in argv, or `fallback`.
std::string Flag(int argc, char** argv, const std::string& name, const std::string& fallback) {
  const std::string prefix = "--" + name + "=";
  for (int i = 1; i < argc; ++i) {
    if (absl::StartsWith(argv[i], prefix)) return argv[i] + prefix.size();
  }
  return fallback;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string target = Flag(argc, argv, "target", "127.0.0.1:50051");
  const std::string env_id = Flag(argc, argv, "env", "Taxi-v3");
  const uint64_t seed = std::stoull(Flag(argc, argv, "seed", "42"));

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
