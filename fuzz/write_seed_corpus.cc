// Writes the fuzzer's seed corpus into the directory given as its argument: for every
// registered environment, a script that makes, resets, steps, renders and closes it, one that
// does the same through a Session, and one for a vector environment of two copies. From these
// well-formed scripts the fuzzer's mutations reach deep into the handlers within a short run.
#include <cstdio>
#include <fstream>
#include <string>

#include "envs/physics/register_physics.h"
#include "envs/registry.h"
#include "envs/toy_text/register_toy_text.h"
#include "fuzz/request_script.h"
#include "gymrpc/v1/env_service.pb.h"
#include "server/env_handlers.h"
#include "server/session_store.h"

namespace gymrpc::fuzz {
namespace {

// The action of all zeros (the lowest value for discrete spaces), repeated `copies` times
// along a leading axis when `copies` > 0.
v1::Tensor ZeroAction(const v1::Space& space, int copies) {
  v1::Tensor action;
  if (copies > 0) action.add_shape(copies);
  const int64_t count = copies > 0 ? copies : 1;
  if (space.has_discrete()) {
    action.set_dtype(v1::DTYPE_INT64);
    for (int64_t i = 0; i < count; ++i) action.add_int64_values(space.discrete().start());
  } else if (space.has_box()) {
    action.set_dtype(v1::DTYPE_FLOAT32);
    int64_t size = 1;
    for (int64_t extent : space.box().shape()) {
      action.add_shape(extent);
      size *= extent;
    }
    for (int64_t i = 0; i < count * size; ++i) action.add_float32_values(0.0f);
  } else {
    action.set_dtype(v1::DTYPE_INT64);
    action.add_shape(space.multi_discrete().nvec_size());
    for (int64_t i = 0; i < count; ++i) {
      for (int64_t start : space.multi_discrete().starts()) action.add_int64_values(start);
    }
  }
  return action;
}

std::string Encode(RequestKind kind, const google::protobuf::Message& message) {
  return EncodeRecord(kind, /*target=*/0, message.SerializeAsString());
}

std::string SingleScript(const v1::EnvSpec& spec) {
  v1::MakeRequest make;
  make.set_env_id(spec.id());
  if (spec.render_modes_size() > 0) make.set_render_mode(spec.render_modes(0));
  v1::ResetRequest reset;
  reset.set_seed(1);
  v1::StepRequest step;
  *step.mutable_action() = ZeroAction(spec.action_space(), 0);
  std::string script = Encode(RequestKind::kMake, make) + Encode(RequestKind::kReset, reset);
  for (int i = 0; i < 3; ++i) script += Encode(RequestKind::kStep, step);
  script += Encode(RequestKind::kRender, v1::RenderRequest());
  script += Encode(RequestKind::kGetTransitionModel, v1::GetTransitionModelRequest());
  return script + Encode(RequestKind::kClose, v1::CloseRequest());
}

std::string SessionScript(const v1::EnvSpec& spec) {
  v1::MakeRequest make;
  make.set_env_id(spec.id());
  v1::SessionRequest reset;
  reset.mutable_reset()->set_seed(2);
  v1::SessionRequest step;
  *step.mutable_step()->mutable_action() = ZeroAction(spec.action_space(), 0);
  return Encode(RequestKind::kMake, make) + Encode(RequestKind::kSession, reset) +
         Encode(RequestKind::kSession, step) + Encode(RequestKind::kSession, step);
}

std::string VectorScript(const v1::EnvSpec& spec, bool pack_infos) {
  constexpr int kCopies = 2;
  v1::MakeRequest make;
  make.set_env_id(spec.id());
  make.set_num_envs(kCopies);
  make.set_pack_infos(pack_infos);
  v1::VectorResetRequest reset;
  reset.set_seed(3);
  v1::VectorStepRequest step;
  *step.mutable_actions() = ZeroAction(spec.action_space(), kCopies);
  return Encode(RequestKind::kMake, make) + Encode(RequestKind::kVectorReset, reset) +
         Encode(RequestKind::kVectorStep, step) + Encode(RequestKind::kVectorStep, step);
}

}  // namespace
}  // namespace gymrpc::fuzz

int main(int argc, char** argv) {
  using namespace gymrpc;
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s DIRECTORY\n", argv[0]);
    return 2;
  }
  envs::Registry registry;
  if (!envs::RegisterToyTextEnvs(registry).ok() || !envs::RegisterPhysicsEnvs(registry).ok()) {
    return 1;
  }
  server::SessionStore sessions({});
  server::EnvHandlers handlers(registry, sessions);
  v1::ListEnvsResponse listing;
  if (!handlers.ListEnvs("", v1::ListEnvsRequest(), &listing).ok()) return 1;
  int written = 0;
  for (const v1::EnvSpec& spec : listing.envs()) {
    const std::pair<const char*, std::string> scripts[] = {
        {"single", fuzz::SingleScript(spec)},
        {"session", fuzz::SessionScript(spec)},
        {"vector", fuzz::VectorScript(spec, /*pack_infos=*/false)},
        {"vector_packed", fuzz::VectorScript(spec, /*pack_infos=*/true)},
    };
    for (const auto& [kind, script] : scripts) {
      std::ofstream(std::string(argv[1]) + "/" + spec.id() + "-" + kind, std::ios::binary)
          << script;
      ++written;
    }
  }
  std::printf("%d seed scripts written to %s\n", written, argv[1]);
  return 0;
}
