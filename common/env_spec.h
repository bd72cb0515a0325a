// What an environment id offers before anything is made: its spec (description, time limit,
// render modes) and the keyword arguments and reset options it accepts. The registry publishes
// it, the wire carries it to clients, and kwargs and options are validated against it.
#ifndef GYMRPC_COMMON_ENV_SPEC_H_
#define GYMRPC_COMMON_ENV_SPEC_H_

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "common/value.h"

namespace gymrpc {

enum class KwargType { kBool, kInt, kDouble, kString, kDoubleList, kStringList };

// "bool", "int", "double", "string", "list of double", "list of string".
const char* KwargTypeName(KwargType type);

// One keyword argument of Make, or one reset option.
struct KwargSpec {
  std::string name;
  KwargType type = KwargType::kDouble;
  // The value when the key is not given, or given as null (a kwarg only: a null reset option is
  // refused), as a Python None means "the default". A null default means the environment
  // decides (its description says how); check WasGiven before reading it.
  Value default_value;
  std::string description;
  // Strings: the allowed values (empty: any string).
  std::vector<std::string> choices = {};
  // Numbers and lists of numbers: inclusive bounds on every value.
  std::optional<double> min = std::nullopt;
  std::optional<double> max = std::nullopt;
  // Lists: the most values they may have. Strings, and each string of a list of strings: the
  // most bytes (UTF-8) they may have. Registry::Register gives every list and string that
  // declares none the defaults below, so that no kwarg is larger than its spec says; a string
  // with choices needs none (it is one of them).
  std::optional<int64_t> max_items = std::nullopt;
  std::optional<int64_t> max_string_bytes = std::nullopt;
};

// The limits of lists and strings that declare none.
inline constexpr int64_t kDefaultMaxItems = 1024;
inline constexpr int64_t kDefaultMaxStringBytes = 1024;

// What a made environment holds in memory, in bytes, for the server's budget (--max_env_bytes):
// the largest of the per-environment figures of bench/README.md's server_memory_bench (Taxi-v3,
// 216 KiB with its transition model), rounded up. An environment whose cost depends on its
// kwargs declares EnvSpec::held_bytes instead.
inline constexpr int64_t kDefaultHeldBytes = 256 << 10;

struct EnvSpec {
  std::string id;  // "Taxi-v3": a name, "-v", a version number.
  std::string description;
  std::optional<int> max_episode_steps;  // The TimeLimit; nullopt means none.
  std::optional<double> reward_threshold;
  std::vector<std::string> render_modes;  // "ansi", "rgb_array".
  // Gymnasium's metadata["render_fps"]: frames a second when the frames play in real time (one
  // a step, so 1 / the step's simulated duration); nullopt for an environment that does not
  // render.
  std::optional<double> render_fps;
  std::vector<KwargSpec> kwargs;
  // The options reset() accepts: OrderEnforcing validates them as kwargs are (except that a null
  // is refused rather than defaulted), and the environment reads them with these defaults.
  std::vector<KwargSpec> reset_options;
  // What one environment made with `kwargs` (validated, defaults filled in) holds at most, in
  // bytes, whatever is later asked of it (a lazily built transition model included): the
  // server charges it against its budget before making the environment. Unset:
  // kDefaultHeldBytes.
  std::function<int64_t(const Struct& kwargs)> held_bytes;
};

}  // namespace gymrpc

#endif  // GYMRPC_COMMON_ENV_SPEC_H_
