#include "rl/agents/tuned_hyperparameters.h"

#include <utility>
#include <vector>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"

namespace gymrpc::agents {
namespace {

struct Tuned {
  const char* agent;
  const char* env_id;
  std::map<std::string, std::string> hyperparameters;
};

const std::vector<Tuned>& Table() {
  static const auto* table = new std::vector<Tuned>{
      // The settings of the article *Model-free RL: an overview*, but epsilon never below 0.1: at
      // 0, a rarely visited
      // state's underestimated best action is never tried again.
      {"q_learning",
       "Taxi-v3",
       {{"learning_rate", "0.5"},
        {"discount", "0.95"},
        {"epsilon_schedule", "linear"},
        {"epsilon_decay_episodes", "5000"},
        {"epsilon_min", "0.1"}}},
      // SARSA's on-policy targets are noisier: a smaller step (0.5 never reaches 7.5).
      {"sarsa", "Taxi-v3", {{"learning_rate", "0.2"}, {"discount", "0.99"}}},
      // Stable-Baselines3 zoo's CartPole-v1 settings, with a 64-64 network.
      {"dqn",
       "CartPole-v1",
       {{"hidden", "64,64"},
        {"learning_rate", "2.3e-3"},
        {"batch_size", "64"},
        {"learning_starts", "1000"},
        {"target_update_interval", "10"},
        {"train_frequency", "256"},
        {"gradient_steps", "128"},
        {"epsilon_decay_steps", "8000"},
        {"epsilon_min", "0.04"}}},
      // Pendulum pays a reward every step, so a horizon of about 50 steps (discount 0.98)
      // suffices; Gaussian noise of 0.1 of half the torque range explores around the actor.
      {"ddpg",
       "Pendulum-v1",
       {{"hidden", "64,64"},
        {"discount", "0.98"},
        {"learning_starts", "1000"},
        {"batch_size", "128"},
        {"noise_sigma", "0.1"}}},
      // DDPG's Pendulum settings with a batch of 64 (half the cost of an update, so that five
      // seeds train in about two minutes); TD3's delayed actor learns from half as many
      // updates, and explores and tracks with more: noise 0.2, targets at tau 0.01.
      {"td3",
       "Pendulum-v1",
       {{"hidden", "64,64"},
        {"discount", "0.98"},
        {"learning_starts", "1000"},
        {"batch_size", "64"},
        {"noise_sigma", "0.2"},
        {"tau", "0.01"}}},
      // The zoo's Pendulum-v1 rate of 1e-3 for actor and critics (with SB3's default 3e-4, seed
      // 0's best evaluation came at 20,000 steps instead of 12,000), DDPG's horizon and
      // networks, a batch of 64, and TD3's tau of 0.01. A target entropy of -3 instead of
      // -dim(A) = -1: over seeds 0-4 the kept policies then reach -148.9 at worst on the
      // learning test's 100 episodes (mean -146.3), against -149.3 (mean -148.6).
      {"sac",
       "Pendulum-v1",
       {{"hidden", "64,64"},
        {"discount", "0.98"},
        {"learning_starts", "1000"},
        {"batch_size", "64"},
        {"actor_learning_rate", "1e-3"},
        {"critic_learning_rate", "1e-3"},
        {"tau", "0.01"},
        {"target_entropy", "-3"}}},
      {"ddpg",
       "PendulumCart-v0",
       {{"hidden", "64,64"},
        {"discount", "0.98"},
        {"learning_starts", "1000"},
        {"batch_size", "128"},
        {"noise_sigma", "0.1"}}},
      // The elevator observes metres of shaft and constant torque limits beside velocities
      // near 1: observations rescaled by their bounds.
      {"dqn",
       "ElevatorDiscrete-v0",
       {{"observation_scaling", "bounds"},
        {"hidden", "64,64"},
        {"discount", "0.98"},
        {"epsilon_decay_steps", "10000"},
        {"epsilon_min", "0.02"}}},
      {"ddpg",
       "Elevator-v0",
       {{"observation_scaling", "bounds"},
        {"hidden", "64,64"},
        {"discount", "0.98"},
        {"batch_size", "128"},
        {"noise_sigma", "0.1"}}},
      // DDPG's elevator settings, with an update every second step: half the cost per step of
      // the long runs of docs/case_study.md (alone and residual), which use these values.
      {"td3",
       "Elevator-v0",
       {{"observation_scaling", "bounds"},
        {"hidden", "64,64"},
        {"discount", "0.98"},
        {"batch_size", "128"},
        {"noise_sigma", "0.1"},
        {"train_frequency", "2"}}},
  };
  return *table;
}

}  // namespace

absl::StatusOr<std::map<std::string, std::string>> TunedHyperparameters(absl::string_view agent,
                                                                        absl::string_view env_id) {
  std::vector<std::string> pairs;
  for (const Tuned& tuned : Table()) {
    if (agent == tuned.agent && env_id == tuned.env_id) return tuned.hyperparameters;
    pairs.push_back(absl::StrCat(tuned.agent, " on ", tuned.env_id));
  }
  return absl::NotFoundError(absl::StrCat("no tuned hyperparameters for ", agent, " on ", env_id,
                                          "; there are some for ", absl::StrJoin(pairs, ", ")));
}

}  // namespace gymrpc::agents
