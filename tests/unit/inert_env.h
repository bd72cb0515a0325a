// InertEnv: a do-nothing environment for the tests of what holds environments (the session
// store, the lease table), which never look inside one.
#ifndef GYMRPC_TESTS_UNIT_INERT_ENV_H_
#define GYMRPC_TESTS_UNIT_INERT_ENV_H_

#include <cstdint>
#include <optional>
#include <string>

#include "envs/env.h"

namespace gymrpc::testing {

class InertEnv : public envs::Env {
 public:
  const Space& observation_space() const override { return space_; }
  const Space& action_space() const override { return space_; }
  absl::StatusOr<ResetResult> Reset(std::optional<uint64_t>, const Struct&) override {
    return ResetResult{Tensor::Scalar(int64_t{0}), {}};
  }
  absl::StatusOr<StepResult> Step(const Tensor&) override {
    return StepResult{Tensor::Scalar(int64_t{0}), 0.0, false, false, {}};
  }
  absl::StatusOr<RenderFrame> Render() override { return RenderFrame(std::string()); }

 private:
  Space space_ = Space::Discrete(1);
};

}  // namespace gymrpc::testing

#endif  // GYMRPC_TESTS_UNIT_INERT_ENV_H_
