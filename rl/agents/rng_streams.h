// The agents' random streams. gymrpc-train and the tests seed an agent and its environments with
// the same number, and both draw from PCG64 (common/rng.h), so an agent generator seeded with
// that number itself would draw exactly what the environment draws: on a slippery grid,
// softmax exploration's draw was the slip's, and Q-learning learned a world that did not slip.
// Every generator of an agent is therefore seeded with StreamSeed(seed, its stream), whose
// values are far from the small seeds environments get (seed, seed + i, 3,000,000 + i).
#ifndef GYMRPC_RL_AGENTS_RNG_STREAMS_H_
#define GYMRPC_RL_AGENTS_RNG_STREAMS_H_

#include <cstdint>

namespace gymrpc::agents {

enum class RngStream : uint64_t {
  kExplore = 0xd1b54a32d192ed03,            // exploring actions and their noise
  kGreedyTies = 0x9e3779b97f4a7c15,         // ties between equally good greedy actions
  kReplaySample = 0x8cb92ba72f3d8dd7,       // minibatches drawn from the replay buffer
  kNetworkInit = 0xaef17502108ef2d9,        // the initial weights of the (actor or Q) network
  kCriticInit = 0x632be59bd9b4e019,         // the initial weights of the (first) critic
  kSecondCriticInit = 0x85ebca77c2b2ae63,   // the initial weights of TD3's and SAC's twin critic
  kTargetPolicyNoise = 0xc2b2ae3d27d4eb4f,  // TD3's target policy smoothing
  kPolicyNoise = 0x165667b19e3779f9,        // SAC's reparameterised draws in its updates
};

inline uint64_t StreamSeed(uint64_t seed, RngStream stream) {
  return seed ^ static_cast<uint64_t>(stream);
}

}  // namespace gymrpc::agents

#endif  // GYMRPC_RL_AGENTS_RNG_STREAMS_H_
