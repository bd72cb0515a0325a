// Value and Struct: the JSON-like data of Gymnasium's `info` dicts, reset options and make
// kwargs. They travel as google.protobuf.Struct; this is the protobuf-free core form.
#ifndef GYMRPC_COMMON_VALUE_H_
#define GYMRPC_COMMON_VALUE_H_

#include <cstdint>
#include <map>
#include <string>
#include <variant>
#include <vector>

namespace gymrpc {

class Value;
using List = std::vector<Value>;
using Struct = std::map<std::string, Value>;

// A null, bool, number (a double, as in JSON and protobuf's Value), string, list or struct.
class Value {
 public:
  Value() = default;
  Value(bool b) : data_(b) {}
  Value(double d) : data_(d) {}
  Value(int i) : data_(static_cast<double>(i)) {}
  Value(int64_t i) : data_(static_cast<double>(i)) {}
  Value(const char* s) : data_(std::string(s)) {}
  Value(std::string s) : data_(std::move(s)) {}
  Value(List l) : data_(std::move(l)) {}
  Value(Struct s) : data_(std::move(s)) {}

  bool is_null() const { return std::holds_alternative<std::monostate>(data_); }
  bool is_bool() const { return std::holds_alternative<bool>(data_); }
  bool is_number() const { return std::holds_alternative<double>(data_); }
  bool is_string() const { return std::holds_alternative<std::string>(data_); }
  bool is_list() const { return std::holds_alternative<List>(data_); }
  bool is_struct() const { return std::holds_alternative<Struct>(data_); }

  // Accessors require the matching kind (check with is_*() first).
  bool bool_value() const { return std::get<bool>(data_); }
  double number_value() const { return std::get<double>(data_); }
  const std::string& string_value() const { return std::get<std::string>(data_); }
  const List& list_value() const { return std::get<List>(data_); }
  const Struct& struct_value() const { return std::get<Struct>(data_); }

  // "null", "bool", "number", "string", "list" or "struct", for error messages.
  const char* kind_name() const;
  // Compact JSON-like text, for error messages and logs.
  std::string DebugString() const;

  friend bool operator==(const Value& a, const Value& b) { return a.data_ == b.data_; }

 private:
  std::variant<std::monostate, bool, double, std::string, List, Struct> data_;
};

}  // namespace gymrpc

#endif  // GYMRPC_COMMON_VALUE_H_
