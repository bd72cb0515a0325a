// Keyword arguments of Make and options of Reset: the declared ones (name, type, default, meaning,
// allowed values) and their validation, so that `Make("GridWorld-v0", {"slipery": true})` or
// `reset(options={"lo": 0})` fails with a message naming the key and what is allowed instead of
// being silently ignored.
#ifndef GYMRPC_ENVS_KWARGS_H_
#define GYMRPC_ENVS_KWARGS_H_

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "common/env_spec.h"
#include "common/value.h"

namespace gymrpc::envs {

// What a list of specs declares: it names the keys in messages and decides what a null means.
enum class ArgumentKind {
  kKwarg,        // Make's keyword arguments: a null takes the default, as Python's None does.
  kResetOption,  // Reset's options: a null is refused, as Gymnasium's float(None) refuses it.
};

// Validated keyword arguments or reset options: every declared key present (given or
// defaulted), every value of its declared type and inside its bounds.
class Kwargs {
 public:
  // InvalidArgument naming the key and what is allowed for an unknown key, a value of the wrong
  // type, one out of range, or a list or string over its spec's max_items or max_string_bytes.
  // `env_id` goes into the messages; what the client gave is echoed shortened
  // (ShortForMessage), its numbers exactly.
  static absl::StatusOr<Kwargs> Parse(absl::string_view env_id, const std::vector<KwargSpec>& specs,
                                      const Struct& given,
                                      ArgumentKind kind = ArgumentKind::kKwarg);
  // Parse's checks alone, for a caller that passes `given` on unchanged.
  static absl::Status Validate(absl::string_view env_id, const std::vector<KwargSpec>& specs,
                               const Struct& given, ArgumentKind kind = ArgumentKind::kKwarg);
  // What Parse returns for `given` once Validate has passed it: the defaults filled in, keys
  // that `specs` does not declare left out, nothing checked again.
  static Kwargs WithDefaults(const std::vector<KwargSpec>& specs, const Struct& given);

  bool GetBool(absl::string_view name) const;
  int64_t GetInt(absl::string_view name) const;
  double GetDouble(absl::string_view name) const;
  const std::string& GetString(absl::string_view name) const;
  std::vector<double> GetDoubleList(absl::string_view name) const;
  std::vector<std::string> GetStringList(absl::string_view name) const;
  // True when the caller gave the key (rather than taking its default).
  bool WasGiven(absl::string_view name) const;

  const Struct& values() const { return values_; }

 private:
  const Value& Get(absl::string_view name) const;

  Struct values_;
  std::vector<std::string> given_;
};

}  // namespace gymrpc::envs

#endif  // GYMRPC_ENVS_KWARGS_H_
