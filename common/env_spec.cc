#include "common/env_spec.h"

namespace gymrpc {

const char* KwargTypeName(KwargType type) {
  switch (type) {
    case KwargType::kBool:
      return "bool";
    case KwargType::kInt:
      return "int";
    case KwargType::kDouble:
      return "double";
    case KwargType::kString:
      return "string";
    case KwargType::kDoubleList:
      return "list of double";
    case KwargType::kStringList:
      return "list of string";
  }
  return "unknown";
}

}  // namespace gymrpc
