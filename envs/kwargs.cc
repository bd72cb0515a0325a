#include "envs/kwargs.h"

#include <algorithm>
#include <cassert>
#include <cmath>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "common/message_text.h"
#include "common/status_macros.h"

namespace gymrpc::envs {
namespace {

// "kwarg" or "reset option", for the messages.
const char* Noun(ArgumentKind kind) {
  return kind == ArgumentKind::kKwarg ? "kwarg" : "reset option";
}

bool IsWholeNumber(const Value& v) {
  return v.is_number() && std::isfinite(v.number_value()) &&
         v.number_value() == std::trunc(v.number_value()) && std::abs(v.number_value()) < 9e15;
}

bool HasType(const Value& v, KwargType type) {
  switch (type) {
    case KwargType::kBool:
      return v.is_bool();
    case KwargType::kInt:
      return IsWholeNumber(v);
    case KwargType::kDouble:
      return v.is_number();
    case KwargType::kString:
      return v.is_string();
    case KwargType::kDoubleList:
      return v.is_list() && std::all_of(v.list_value().begin(), v.list_value().end(),
                                        [](const Value& e) { return e.is_number(); });
    case KwargType::kStringList:
      return v.is_list() && std::all_of(v.list_value().begin(), v.list_value().end(),
                                        [](const Value& e) { return e.is_string(); });
  }
  return false;
}

std::string RangeText(const KwargSpec& spec) {
  if (spec.min && spec.max) {
    return absl::StrCat("in [", ExactNumber(*spec.min), ", ", ExactNumber(*spec.max), "]");
  }
  if (spec.min) return absl::StrCat(">= ", ExactNumber(*spec.min));
  return absl::StrCat("<= ", ExactNumber(*spec.max));
}

// "CartPole-v1: reset option 'low'", the start of every message about one key.
std::string Subject(absl::string_view env_id, ArgumentKind kind, const KwargSpec& spec) {
  return absl::StrCat(env_id, ": ", Noun(kind), " '", spec.name, "'");
}

absl::Status CheckNumber(absl::string_view env_id, ArgumentKind kind, const KwargSpec& spec,
                         double x) {
  if (!std::isfinite(x)) {
    return absl::InvalidArgumentError(absl::StrCat(
        Subject(env_id, kind, spec), " must be a finite number, got ", ExactNumber(x)));
  }
  if ((spec.min && x < *spec.min) || (spec.max && x > *spec.max)) {
    return absl::InvalidArgumentError(absl::StrCat(Subject(env_id, kind, spec), " must be ",
                                                   RangeText(spec), ", got ", ExactNumber(x)));
  }
  return absl::OkStatus();
}

// The declared limits on a string's bytes and a list's values; checked before anything else
// reads the value, so that a huge one costs no more than its length.
absl::Status CheckSize(absl::string_view env_id, ArgumentKind kind, const KwargSpec& spec,
                       const Value& v) {
  auto string_fits = [&](const Value& e) {
    return !e.is_string() || !spec.max_string_bytes ||
           static_cast<int64_t>(e.string_value().size()) <= *spec.max_string_bytes;
  };
  if (!string_fits(v)) {
    return absl::InvalidArgumentError(absl::StrCat(
        Subject(env_id, kind, spec), " may have at most ", *spec.max_string_bytes, " bytes, got ",
        v.string_value().size(), " (\"", ShortForMessage(v.string_value()), "\")"));
  }
  if (!v.is_list()) return absl::OkStatus();
  const List& items = v.list_value();
  if (spec.max_items && static_cast<int64_t>(items.size()) > *spec.max_items) {
    return absl::InvalidArgumentError(absl::StrCat(Subject(env_id, kind, spec),
                                                   " may have at most ", *spec.max_items,
                                                   " values, got ", items.size()));
  }
  for (size_t i = 0; i < items.size(); ++i) {
    if (!string_fits(items[i])) {
      return absl::InvalidArgumentError(absl::StrCat(
          Subject(env_id, kind, spec), " may have strings of at most ", *spec.max_string_bytes,
          " bytes, but value ", i, " has ", items[i].string_value().size()));
    }
  }
  return absl::OkStatus();
}

absl::Status CheckValue(absl::string_view env_id, ArgumentKind kind, const KwargSpec& spec,
                        const Value& v) {
  if (!HasType(v, spec.type)) {
    const char* article = spec.type == KwargType::kInt ? " must be an " : " must be a ";
    return absl::InvalidArgumentError(
        absl::StrCat(Subject(env_id, kind, spec), article, KwargTypeName(spec.type), ", got ",
                     ShortForMessage(v.DebugString()), " (", v.kind_name(), ")"));
  }
  RETURN_IF_ERROR(CheckSize(env_id, kind, spec, v));
  if (spec.type == KwargType::kString && !spec.choices.empty() &&
      std::find(spec.choices.begin(), spec.choices.end(), v.string_value()) == spec.choices.end()) {
    return absl::InvalidArgumentError(absl::StrCat(Subject(env_id, kind, spec), " must be one of ",
                                                   absl::StrJoin(spec.choices, ", "), "; got \"",
                                                   ShortForMessage(v.string_value()), "\""));
  }
  if (v.is_number()) return CheckNumber(env_id, kind, spec, v.number_value());
  if (spec.type == KwargType::kDoubleList) {
    for (const Value& e : v.list_value()) {
      RETURN_IF_ERROR(CheckNumber(env_id, kind, spec, e.number_value()));
    }
  }
  return absl::OkStatus();
}

}  // namespace

absl::StatusOr<Kwargs> Kwargs::Parse(absl::string_view env_id, const std::vector<KwargSpec>& specs,
                                     const Struct& given, ArgumentKind kind) {
  RETURN_IF_ERROR(Validate(env_id, specs, given, kind));
  return WithDefaults(specs, given);
}

absl::Status Kwargs::Validate(absl::string_view env_id, const std::vector<KwargSpec>& specs,
                              const Struct& given, ArgumentKind kind) {
  for (const auto& [given_name, value] : given) {
    const std::string& name = given_name;  // Clang 14 lambdas cannot capture bindings.
    auto spec = std::find_if(specs.begin(), specs.end(),
                             [&](const KwargSpec& s) { return s.name == name; });
    if (spec == specs.end()) {
      std::vector<std::string> known;
      for (const KwargSpec& s : specs) known.push_back(s.name);
      return absl::InvalidArgumentError(absl::StrCat(
          env_id, ": unknown ", Noun(kind), " '", ShortForMessage(name), "'; ",
          known.empty()
              ? absl::StrCat(env_id, " takes no ", Noun(kind), "s")
              : absl::StrCat("accepted ", Noun(kind), "s: ", absl::StrJoin(known, ", "))));
    }
    if (value.is_null() && kind == ArgumentKind::kKwarg) continue;
    RETURN_IF_ERROR(CheckValue(env_id, kind, *spec, value));
  }
  return absl::OkStatus();
}

Kwargs Kwargs::WithDefaults(const std::vector<KwargSpec>& specs, const Struct& given) {
  Kwargs kwargs;
  for (const KwargSpec& spec : specs) {
    auto it = given.find(spec.name);
    if (it == given.end() || it->second.is_null()) {
      kwargs.values_.emplace(spec.name, spec.default_value);
      continue;
    }
    kwargs.values_.emplace(spec.name, it->second);
    kwargs.given_.push_back(spec.name);
  }
  return kwargs;
}

const Value& Kwargs::Get(absl::string_view name) const {
  auto it = values_.find(std::string(name));
  assert(it != values_.end() && "key not declared by the environment");
  return it->second;
}

bool Kwargs::GetBool(absl::string_view name) const { return Get(name).bool_value(); }

int64_t Kwargs::GetInt(absl::string_view name) const {
  return static_cast<int64_t>(Get(name).number_value());
}

double Kwargs::GetDouble(absl::string_view name) const { return Get(name).number_value(); }

const std::string& Kwargs::GetString(absl::string_view name) const {
  return Get(name).string_value();
}

std::vector<double> Kwargs::GetDoubleList(absl::string_view name) const {
  std::vector<double> out;
  for (const Value& v : Get(name).list_value()) out.push_back(v.number_value());
  return out;
}

std::vector<std::string> Kwargs::GetStringList(absl::string_view name) const {
  std::vector<std::string> out;
  for (const Value& v : Get(name).list_value()) out.push_back(v.string_value());
  return out;
}

bool Kwargs::WasGiven(absl::string_view name) const {
  return std::find(given_.begin(), given_.end(), name) != given_.end();
}

}  // namespace gymrpc::envs
