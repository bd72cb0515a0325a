#include "rl/agents/hyperparameters.h"

#include <algorithm>
#include <cmath>

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "absl/strings/str_split.h"

namespace gymrpc::agents {

const std::string* Hyperparameters::Lookup(const std::string& name) {
  read_.insert(name);
  auto it = values_.find(name);
  return it == values_.end() ? nullptr : &it->second;
}

void Hyperparameters::Fail(const std::string& name, const std::string& text,
                           const std::string& expected) {
  if (!first_error_.ok()) return;
  first_error_ = absl::InvalidArgumentError(
      absl::StrCat("hyperparameter --", name, "=", text, ": expected ", expected));
}

double Hyperparameters::Double(const std::string& name, double fallback, double min, double max) {
  double value = fallback;
  if (const std::string* text = Lookup(name)) {
    if (!absl::SimpleAtod(*text, &value) || !std::isfinite(value) || value < min || value > max) {
      Fail(name, *text, absl::StrCat("a number in [", min, ", ", max, "]"));
      value = fallback;
    }
  }
  used_[name] = absl::StrCat(value);
  return value;
}

int64_t Hyperparameters::Int(const std::string& name, int64_t fallback, int64_t min, int64_t max) {
  int64_t value = fallback;
  if (const std::string* text = Lookup(name)) {
    if (!absl::SimpleAtoi(*text, &value) || value < min || value > max) {
      Fail(name, *text, absl::StrCat("a whole number in [", min, ", ", max, "]"));
      value = fallback;
    }
  }
  used_[name] = absl::StrCat(value);
  return value;
}

bool Hyperparameters::Bool(const std::string& name, bool fallback) {
  bool value = fallback;
  if (const std::string* text = Lookup(name)) {
    if (!absl::SimpleAtob(*text, &value)) {
      Fail(name, *text, "true or false");
      value = fallback;
    }
  }
  used_[name] = value ? "true" : "false";
  return value;
}

std::string Hyperparameters::Choice(const std::string& name, const std::string& fallback,
                                    const std::vector<std::string>& choices) {
  std::string value = fallback;
  if (const std::string* text = Lookup(name)) {
    if (std::find(choices.begin(), choices.end(), *text) == choices.end()) {
      Fail(name, *text, absl::StrCat("one of ", absl::StrJoin(choices, ", ")));
    } else {
      value = *text;
    }
  }
  used_[name] = value;
  return value;
}

std::string Hyperparameters::NumberOrKeyword(const std::string& name, const std::string& fallback,
                                             const std::vector<std::string>& keywords, double min,
                                             double max) {
  std::string value = fallback;
  if (const std::string* text = Lookup(name)) {
    double number = 0.0;
    const bool keyword = std::find(keywords.begin(), keywords.end(), *text) != keywords.end();
    if (keyword || (absl::SimpleAtod(*text, &number) && std::isfinite(number) && number >= min &&
                    number <= max)) {
      value = *text;
    } else {
      Fail(name, *text,
           absl::StrCat(absl::StrJoin(keywords, ", "), " or a number in [", min, ", ", max, "]"));
    }
  }
  used_[name] = value;
  return value;
}

std::vector<int64_t> Hyperparameters::IntList(const std::string& name,
                                              std::vector<int64_t> fallback, int64_t min) {
  std::vector<int64_t> value = fallback;
  if (const std::string* text = Lookup(name)) {
    value.clear();
    for (absl::string_view part : absl::StrSplit(*text, ',', absl::SkipEmpty())) {
      int64_t number = 0;
      if (!absl::SimpleAtoi(part, &number) || number < min) {
        Fail(name, *text, absl::StrCat("comma-separated whole numbers >= ", min));
        value = fallback;
        break;
      }
      value.push_back(number);
    }
  }
  used_[name] = absl::StrJoin(value, ",");
  return value;
}

std::vector<double> Hyperparameters::DoubleList(const std::string& name,
                                                std::vector<double> fallback) {
  std::vector<double> value = fallback;
  if (const std::string* text = Lookup(name)) {
    value.clear();
    for (absl::string_view part : absl::StrSplit(*text, ',', absl::SkipEmpty())) {
      double number = 0;
      if (!absl::SimpleAtod(part, &number) || !std::isfinite(number)) {
        Fail(name, *text, "comma-separated finite numbers");
        value = fallback;
        break;
      }
      value.push_back(number);
    }
  }
  used_[name] = absl::StrJoin(value, ",");
  return value;
}

absl::Status Hyperparameters::Finish() const {
  if (!first_error_.ok()) return first_error_;
  for (const auto& [name, text] : values_) {
    if (!read_.contains(name)) {
      return absl::InvalidArgumentError(absl::StrCat(
          "unknown hyperparameter --", name, "; this agent takes: ", absl::StrJoin(read_, ", ")));
    }
  }
  return absl::OkStatus();
}

}  // namespace gymrpc::agents
