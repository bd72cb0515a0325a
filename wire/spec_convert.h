// What ListEnvs and Make answer about an environment: its spec (common/env_spec.h) as
// v1::EnvSpec, with the keyword arguments and reset options it accepts. Only this direction:
// clients read the message itself.
#ifndef GYMRPC_WIRE_SPEC_CONVERT_H_
#define GYMRPC_WIRE_SPEC_CONVERT_H_

#include <optional>

#include "common/env_spec.h"
#include "common/space.h"
#include "gymrpc/v1/env_service.pb.h"

namespace gymrpc::wire {

v1::KwargType KwargTypeToProto(KwargType type);
void KwargSpecToProto(const KwargSpec& kwarg, v1::KwargSpec* proto);

// The spec of an environment as made: the registry's entry with what making it decided, which
// the entry alone does not say: the spaces its kwargs give (those of one copy, for a vector
// environment), whether it has a transition model, and its time limit (the entry's, or the
// one Make asked for).
void EnvSpecToProto(const EnvSpec& spec, const Space& observation_space, const Space& action_space,
                    bool has_transition_model, std::optional<int> max_episode_steps,
                    v1::EnvSpec* proto);

}  // namespace gymrpc::wire

#endif  // GYMRPC_WIRE_SPEC_CONVERT_H_
