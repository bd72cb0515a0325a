#include "wire/spec_convert.h"

#include <string>

#include "wire/convert.h"

namespace gymrpc::wire {

v1::KwargType KwargTypeToProto(KwargType type) {
  switch (type) {
    case KwargType::kBool:
      return v1::KWARG_TYPE_BOOL;
    case KwargType::kInt:
      return v1::KWARG_TYPE_INT;
    case KwargType::kDouble:
      return v1::KWARG_TYPE_DOUBLE;
    case KwargType::kString:
      return v1::KWARG_TYPE_STRING;
    case KwargType::kDoubleList:
      return v1::KWARG_TYPE_DOUBLE_LIST;
    case KwargType::kStringList:
      return v1::KWARG_TYPE_STRING_LIST;
  }
  return v1::KWARG_TYPE_UNSPECIFIED;
}

void KwargSpecToProto(const KwargSpec& kwarg, v1::KwargSpec* proto) {
  proto->Clear();
  proto->set_name(kwarg.name);
  proto->set_type(KwargTypeToProto(kwarg.type));
  ValueToProto(kwarg.default_value, proto->mutable_default_value());
  proto->set_description(kwarg.description);
  for (const std::string& choice : kwarg.choices) proto->add_choices(choice);
  if (kwarg.min) proto->set_min(*kwarg.min);
  if (kwarg.max) proto->set_max(*kwarg.max);
  if (kwarg.max_items) proto->set_max_items(*kwarg.max_items);
  if (kwarg.max_string_bytes) proto->set_max_string_bytes(*kwarg.max_string_bytes);
}

void EnvSpecToProto(const EnvSpec& spec, const Space& observation_space, const Space& action_space,
                    bool has_transition_model, std::optional<int> max_episode_steps,
                    v1::EnvSpec* proto) {
  proto->Clear();
  proto->set_id(spec.id);
  proto->set_description(spec.description);
  SpaceToProto(observation_space, proto->mutable_observation_space());
  SpaceToProto(action_space, proto->mutable_action_space());
  if (max_episode_steps) proto->set_max_episode_steps(*max_episode_steps);
  if (spec.reward_threshold) proto->set_reward_threshold(*spec.reward_threshold);
  for (const std::string& mode : spec.render_modes) proto->add_render_modes(mode);
  if (spec.render_fps) proto->set_render_fps(*spec.render_fps);
  for (const KwargSpec& kwarg : spec.kwargs) KwargSpecToProto(kwarg, proto->add_kwargs());
  proto->set_has_transition_model(has_transition_model);
  for (const KwargSpec& option : spec.reset_options) {
    KwargSpecToProto(option, proto->add_reset_options());
  }
}

}  // namespace gymrpc::wire
