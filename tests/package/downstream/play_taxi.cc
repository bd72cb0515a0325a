// A downstream program: plays one seeded Taxi-v3 episode on the server named by its argument,
// through the installed client library, and prints its length and return.
#include <iostream>

#include "client_cpp/channel.h"
#include "client_cpp/remote_env.h"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: play_taxi HOST:PORT\n";
    return 2;
  }
  auto env = gymrpc::client::RemoteEnv::Make(gymrpc::client::MakeChannel(argv[1]), "Taxi-v3");
  if (!env.ok()) {
    std::cerr << env.status() << "\n";
    return 1;
  }
  if (absl::Status reset = (*env)->Reset(42).status(); !reset.ok()) {
    std::cerr << reset << "\n";
    return 1;
  }
  double episode_return = 0;
  int steps = 0;
  for (bool done = false; !done; ++steps) {
    auto step = (*env)->Step(int64_t{steps % 6});
    if (!step.ok()) {
      std::cerr << step.status() << "\n";
      return 1;
    }
    episode_return += step->reward;
    done = step->terminated || step->truncated;
  }
  std::cout << "episode of " << steps << " steps, return " << episode_return << "\n";
  return (*env)->Close().ok() ? 0 : 1;
}
