// Agent: what the training loop drives. An agent picks actions, learns from each step it is
// shown, and saves and loads what it learned. It knows environments only through their spaces
// (client_cpp/env.h), so the same agent trains against a server or a local test double.
#ifndef GYMRPC_RL_AGENTS_AGENT_H_
#define GYMRPC_RL_AGENTS_AGENT_H_

#include <map>
#include <string>

#include "absl/status/status.h"
#include "common/tensor.h"

namespace gymrpc::agents {

// One environment step, as the agent sees it.
struct Experience {
  Tensor observation;
  Tensor action;
  double reward = 0.0;
  Tensor next_observation;
  // The MDP ended: no value beyond next_observation.
  bool terminated = false;
  // A time limit cut the episode: next_observation still has a value to bootstrap from.
  bool truncated = false;
};

class Agent {
 public:
  virtual ~Agent() = default;

  // The action for `observation`: exploring while training, greedy when `explore` is false
  // (evaluation).
  virtual Tensor Act(const Tensor& observation, bool explore) = 0;
  // Learns from the step that followed the last Act(..., explore=true). Called once per
  // training step, in order.
  virtual void Observe(const Experience& experience) = 0;
  // Called after the last Observe of each training episode (for schedules counted in
  // episodes).
  virtual void EndEpisode() {}

  // Whether Observe needs nothing but its Experience, so that the steps of several episodes
  // may be shown interleaved (the vector training loop). An on-policy agent that learns from
  // the action it chose next (SARSA) says no.
  virtual bool LearnsFromInterleavedSteps() const { return true; }

  // Named figures for logs and the progress line ("epsilon", "learning_rate", "loss", ...).
  virtual std::map<std::string, double> Metrics() const { return {}; }

  // What the agent learned, to a file and back. Load fails, naming the problem, on a file of
  // another agent kind or of other spaces.
  virtual absl::Status Save(const std::string& path) const = 0;
  virtual absl::Status Load(const std::string& path) = 0;
};

}  // namespace gymrpc::agents

#endif  // GYMRPC_RL_AGENTS_AGENT_H_
