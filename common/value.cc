#include "common/value.h"

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"

namespace gymrpc {

const char* Value::kind_name() const {
  static constexpr const char* kNames[] = {"null", "bool", "number", "string", "list", "struct"};
  return kNames[data_.index()];
}

std::string Value::DebugString() const {
  if (is_null()) return "null";
  if (is_bool()) return bool_value() ? "true" : "false";
  if (is_number()) return absl::StrCat(number_value());
  if (is_string()) return absl::StrCat("\"", string_value(), "\"");
  if (is_list()) {
    return absl::StrCat(
        "[",
        absl::StrJoin(list_value(), ", ",
                      [](std::string* out, const Value& v) { out->append(v.DebugString()); }),
        "]");
  }
  return absl::StrCat("{",
                      absl::StrJoin(struct_value(), ", ",
                                    [](std::string* out, const auto& entry) {
                                      absl::StrAppend(out, "\"", entry.first,
                                                      "\": ", entry.second.DebugString());
                                    }),
                      "}");
}

}  // namespace gymrpc
