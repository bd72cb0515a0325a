// Writes the fuzzer's seed corpus into the directory given as its argument: for every
// registered environment, a script that makes, resets, steps, renders and closes it, one that
// does the same through a Session, and one for a vector environment of two copies. From these
// well-formed scripts the fuzzer's mutations reach deep into the handlers within a short run.
// Then the requests that once cost the server more than they should have, or got INTERNAL:
// a 100x100 GridWorld with slip and its transition model, a 10 KB env_id, kwargs and options
// nested 33 and 40 levels deep, malformed bytes, strings that are not UTF-8, a Session given
// a 10 KB handle, a vector seed that wraps, an action just outside its Box, null kwargs and
// options, and a map over its size limit.
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "absl/strings/str_cat.h"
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

std::string Encode(RequestKind kind, uint8_t target, const google::protobuf::Message& message) {
  return EncodeRecord(kind, target, message.SerializeAsString());
}

// A map of `rows` rows of `cols` cells, start and goal in opposite corners.
google::protobuf::ListValue Map(int rows, int cols) {
  google::protobuf::ListValue map;
  for (int r = 0; r < rows; ++r) {
    std::string row(static_cast<size_t>(cols), '.');
    if (r == 0) row.front() = 'S';
    if (r == rows - 1) row.back() = 'G';
    map.add_values()->set_string_value(row);
  }
  return map;
}

// A Struct nesting `levels` structs: {"k": {"k": ... {"k": 1}}}.
google::protobuf::Struct NestedStruct(int levels) {
  google::protobuf::Struct top;
  google::protobuf::Struct* level = &top;
  for (int i = 1; i < levels; ++i) level = (*level->mutable_fields())["k"].mutable_struct_value();
  (*level->mutable_fields())["k"].set_number_value(1);
  return top;
}

// A list nesting `levels` lists: [[[ ... [1] ... ]]].
google::protobuf::Value NestedList(int levels) {
  google::protobuf::Value top;
  google::protobuf::Value* level = &top;
  for (int i = 0; i < levels; ++i) level = level->mutable_list_value()->add_values();
  level->set_number_value(1);
  return top;
}

v1::MakeRequest MakeOf(const std::string& id) {
  v1::MakeRequest make;
  make.set_env_id(id);
  return make;
}

std::vector<std::pair<std::string, std::string>> HardeningScripts() {
  std::vector<std::pair<std::string, std::string>> scripts;
  {
    // 6.7 MB held for a 10 KB request: twice for one client is over its share of the budget.
    v1::MakeRequest make = MakeOf("GridWorld-v0");
    auto& kwargs = *make.mutable_kwargs()->mutable_fields();
    *kwargs["map"].mutable_list_value() = Map(100, 100);
    for (double p : {0.7, 0.1, 0.1, 0.1})
      kwargs["slip"].mutable_list_value()->add_values()->set_number_value(p);
    v1::ResetRequest reset;
    reset.set_seed(4);
    v1::StepRequest step;
    step.mutable_action()->set_dtype(v1::DTYPE_INT64);
    step.mutable_action()->add_int64_values(2);
    scripts.emplace_back(
        "big_grid_world",
        Encode(RequestKind::kMake, make) + Encode(RequestKind::kReset, reset) +
            Encode(RequestKind::kStep, step) +
            Encode(RequestKind::kGetTransitionModel, v1::GetTransitionModelRequest()) +
            Encode(RequestKind::kMake, make) + Encode(RequestKind::kMake, kAnotherClient, make) +
            Encode(RequestKind::kClose, v1::CloseRequest()));
  }
  scripts.emplace_back("long_env_id", Encode(RequestKind::kMake, MakeOf(std::string(10000, 'X'))));
  for (int levels : {33, 40}) {
    v1::MakeRequest make = MakeOf("Taxi-v3");
    *make.mutable_kwargs() = NestedStruct(levels);
    v1::ResetRequest reset;
    *reset.mutable_options() = NestedStruct(levels);
    v1::MakeRequest lists = MakeOf("Taxi-v3");
    (*lists.mutable_kwargs()->mutable_fields())["is_rainy"] = NestedList(levels * 3 / 2);
    scripts.emplace_back(absl::StrCat("nested_", levels),
                         Encode(RequestKind::kMake, make) + Encode(RequestKind::kMake, lists) +
                             Encode(RequestKind::kMake, MakeOf("Taxi-v3")) +
                             Encode(RequestKind::kReset, reset));
  }
  {
    v1::StepRequest step;
    step.mutable_action()->set_dtype(v1::DTYPE_INT64);
    step.mutable_action()->add_int64_values(1);
    const std::string truncated = step.SerializeAsString();
    v1::MakeRequest key = MakeOf("Taxi-v3");
    (*key.mutable_kwargs()->mutable_fields())["KEY"].set_bool_value(true);
    std::string bad_key = key.SerializeAsString();
    bad_key.replace(bad_key.find("KEY"), 3, "K\xe2\x28");
    scripts.emplace_back(
        "bad_bytes",
        EncodeRecord(RequestKind::kMake, 0, "\xff\xff\xff\xff") +
            EncodeRecord(RequestKind::kMake, 0, "\x0a\x04Tax\xff") +
            EncodeRecord(RequestKind::kMake, 0, bad_key) +
            Encode(RequestKind::kMake, MakeOf("Taxi-v3")) +
            EncodeRecord(RequestKind::kStep, 0, truncated.substr(0, truncated.size() - 1)) +
            EncodeRecord(RequestKind::kSession, 0, "\x12\x05\x12\x03\x0a"));
  }
  {
    // A Session bound to the script's environment, then a request naming a 10 KB handle; and
    // one whose first request names it.
    v1::SessionRequest reset;
    reset.mutable_reset()->set_seed(1);
    v1::SessionRequest other;
    other.mutable_step()->set_handle(std::string(10000, 'h'));
    other.mutable_step()->mutable_action()->set_dtype(v1::DTYPE_INT64);
    other.mutable_step()->mutable_action()->add_int64_values(0);
    scripts.emplace_back("long_handles", Encode(RequestKind::kMake, MakeOf("Taxi-v3")) +
                                             Encode(RequestKind::kSession, reset) +
                                             Encode(RequestKind::kSession, other) +
                                             Encode(RequestKind::kSession, kFuzzedHandle, other));
  }
  {
    v1::MakeRequest make = MakeOf("Taxi-v3");
    make.set_num_envs(2);
    v1::VectorResetRequest reset;
    reset.set_seed(std::numeric_limits<uint64_t>::max());
    scripts.emplace_back("vector_seed_wraps", Encode(RequestKind::kMake, make) +
                                                  Encode(RequestKind::kVectorReset, reset));
  }
  {
    v1::StepRequest step;
    step.mutable_action()->set_dtype(v1::DTYPE_FLOAT64);
    step.mutable_action()->add_shape(1);
    step.mutable_action()->add_float64_values(2.000000001);
    v1::ResetRequest reset;
    reset.set_seed(0);
    scripts.emplace_back("box_just_outside", Encode(RequestKind::kMake, MakeOf("Pendulum-v1")) +
                                                 Encode(RequestKind::kReset, reset) +
                                                 Encode(RequestKind::kStep, step));
  }
  {
    v1::MakeRequest nulls = MakeOf("GridWorld-v0");
    auto& kwargs = *nulls.mutable_kwargs()->mutable_fields();
    kwargs["preset"].set_null_value(google::protobuf::NULL_VALUE);
    kwargs["map"].set_null_value(google::protobuf::NULL_VALUE);
    v1::MakeRequest too_tall = MakeOf("GridWorld-v0");
    *(*too_tall.mutable_kwargs()->mutable_fields())["map"].mutable_list_value() = Map(101, 4);
    v1::ResetRequest null_option;
    (*null_option.mutable_options()->mutable_fields())["low"].set_null_value(
        google::protobuf::NULL_VALUE);
    scripts.emplace_back("nulls_and_sizes", Encode(RequestKind::kMake, nulls) +
                                                Encode(RequestKind::kMake, too_tall) +
                                                Encode(RequestKind::kMake, MakeOf("CartPole-v1")) +
                                                Encode(RequestKind::kReset, 1, null_option));
  }
  return scripts;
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
  for (const auto& [name, script] : fuzz::HardeningScripts()) {
    std::ofstream(std::string(argv[1]) + "/" + name, std::ios::binary) << script;
    ++written;
  }
  std::printf("%d seed scripts written to %s\n", written, argv[1]);
  return 0;
}
