#include "envs/registry.h"

#include <algorithm>

#include "absl/strings/match.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "common/message_text.h"
#include "common/status_macros.h"
#include "envs/order_enforcing.h"
#include "envs/time_limit.h"

namespace gymrpc::envs {
namespace {

// The name part of "Name-vN", or nullopt when `id` is not of that form.
std::optional<absl::string_view> NameOf(absl::string_view id) {
  const size_t dash = id.rfind("-v");
  int version = 0;
  if (dash == absl::string_view::npos || dash == 0 ||
      !absl::SimpleAtoi(id.substr(dash + 2), &version) || version < 0) {
    return std::nullopt;
  }
  return id.substr(0, dash);
}

// Gives every list and string of `specs` that declares no limit the default one (env_spec.h).
void FillInSizeLimits(std::vector<KwargSpec>& specs) {
  for (KwargSpec& spec : specs) {
    const bool is_list = spec.type == KwargType::kDoubleList || spec.type == KwargType::kStringList;
    if (is_list && !spec.max_items) spec.max_items = kDefaultMaxItems;
    const bool has_strings = spec.type == KwargType::kStringList ||
                             (spec.type == KwargType::kString && spec.choices.empty());
    if (has_strings && !spec.max_string_bytes) spec.max_string_bytes = kDefaultMaxStringBytes;
  }
}

}  // namespace

absl::Status Registry::Register(EnvSpec spec, EnvFactory factory) {
  if (spec.render_modes.size() > 1) {
    return absl::InvalidArgumentError(
        absl::StrCat("environment id '", spec.id, "' declares render modes ",
                     absl::StrJoin(spec.render_modes, ", "),
                     ", but an environment is not told which it was made with: declare one"));
  }
  return Register(std::move(spec),
                  [factory = std::move(factory)](const Kwargs& kwargs, const std::string&) {
                    return factory(kwargs);
                  });
}

absl::Status Registry::Register(EnvSpec spec, RenderingEnvFactory factory) {
  if (!NameOf(spec.id)) {
    return absl::InvalidArgumentError(
        absl::StrCat("environment id '", spec.id, "' is not of the form Name-vN"));
  }
  FillInSizeLimits(spec.kwargs);
  FillInSizeLimits(spec.reset_options);
  const std::string id = spec.id;
  if (!entries_.emplace(id, Entry{std::move(spec), std::move(factory)}).second) {
    return absl::AlreadyExistsError(
        absl::StrCat("environment id '", id, "' is already registered"));
  }
  return absl::OkStatus();
}

std::vector<const EnvSpec*> Registry::List() const {
  std::vector<const EnvSpec*> specs;
  for (const auto& [id, entry] : entries_) specs.push_back(&entry.spec);
  return specs;
}

absl::StatusOr<const EnvSpec*> Registry::Find(absl::string_view id) const {
  if (auto it = entries_.find(id); it != entries_.end()) return &it->second.spec;
  std::vector<std::string> same_name;
  std::vector<std::string> all;
  const std::optional<absl::string_view> name = NameOf(id);
  for (const auto& [known, entry] : entries_) {
    all.push_back(known);
    if (name && NameOf(known) == name) same_name.push_back(known);
  }
  if (!same_name.empty()) {
    return absl::NotFoundError(absl::StrCat("environment '", ShortForMessage(id),
                                            "' is not registered; versions of ", *name,
                                            " here: ", absl::StrJoin(same_name, ", ")));
  }
  return absl::NotFoundError(
      absl::StrCat("environment '", ShortForMessage(id),
                   "' is not registered; registered ids: ", absl::StrJoin(all, ", ")));
}

absl::StatusOr<int64_t> Registry::HeldBytes(absl::string_view id, const Struct& kwargs) const {
  ASSIGN_OR_RETURN(const EnvSpec* spec, Find(id));
  ASSIGN_OR_RETURN(Kwargs parsed, Kwargs::Parse(id, spec->kwargs, kwargs));
  return spec->held_bytes ? spec->held_bytes(parsed.values()) : kDefaultHeldBytes;
}

absl::StatusOr<std::unique_ptr<Env>> Registry::Make(absl::string_view id, const Struct& kwargs,
                                                    const std::string& render_mode,
                                                    std::optional<int> max_episode_steps) const {
  ASSIGN_OR_RETURN(const EnvSpec* spec, Find(id));
  if (!render_mode.empty() && std::find(spec->render_modes.begin(), spec->render_modes.end(),
                                        render_mode) == spec->render_modes.end()) {
    return absl::InvalidArgumentError(absl::StrCat(
        id, ": render_mode '", ShortForMessage(render_mode),
        "' is not declared; declared render modes: ",
        spec->render_modes.empty() ? "none" : absl::StrJoin(spec->render_modes, ", ")));
  }
  if (max_episode_steps && *max_episode_steps <= 0) {
    return absl::InvalidArgumentError(absl::StrCat(
        id, ": max_episode_steps must be a positive number of steps, got ", *max_episode_steps));
  }
  ASSIGN_OR_RETURN(Kwargs parsed, Kwargs::Parse(id, spec->kwargs, kwargs));
  ASSIGN_OR_RETURN(std::unique_ptr<Env> env,
                   entries_.find(id)->second.factory(parsed, render_mode));
  const std::optional<int> limit = max_episode_steps ? max_episode_steps : spec->max_episode_steps;
  if (limit) env = std::make_unique<TimeLimit>(std::move(env), *limit);
  return std::make_unique<OrderEnforcing>(std::move(env), *spec, render_mode);
}

}  // namespace gymrpc::envs
