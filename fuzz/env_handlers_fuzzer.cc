// The libFuzzer target: arbitrary bytes, read as a script of requests (request_script.h),
// parsed as the server parses them (wire/parse_message.h) and answered by the same EnvHandlers
// the gRPC service calls. A finding is a crash, a sanitizer report, or a request answered
// INTERNAL or UNKNOWN, by the parse or the handler: those codes mean a bug in gymrpc, never a
// bad request. Each input starts from an empty store, so any finding reproduces from its input
// alone. scripts/fuzz builds and runs it.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "envs/physics/register_physics.h"
#include "envs/registry.h"
#include "envs/toy_text/register_toy_text.h"
#include "fuzz/request_script.h"
#include "google/protobuf/stubs/logging.h"
#include "gymrpc/v1/env_service.pb.h"
#include "server/env_handlers.h"
#include "server/session_store.h"
#include "wire/parse_message.h"

namespace gymrpc::fuzz {
namespace {

// Small limits keep each input fast, and let scripts reach the limits' refusals: two 100x100
// GridWorlds with slip (6.7 MB each) fit in the byte budget, a third does not.
constexpr size_t kMaxEnvs = 8;
constexpr int64_t kMaxEnvBytes = 16 << 20;
constexpr int kMaxVectorCopies = 4;
constexpr int kMaxRequestsPerInput = 32;

const envs::Registry& TheRegistry() {
  static const envs::Registry* const registry = [] {
    auto* r = new envs::Registry;
    if (!envs::RegisterToyTextEnvs(*r).ok() || !envs::RegisterPhysicsEnvs(*r).ok()) std::abort();
    return r;
  }();
  return *registry;
}

class ScriptRunner {
 public:
  ScriptRunner()
      : sessions_({.max_sessions = kMaxEnvs,
                   .max_sessions_per_owner = kMaxEnvs / 2,
                   .max_bytes = kMaxEnvBytes,
                   .max_bytes_per_owner = kMaxEnvBytes / 2 + (4 << 20)}),
        handlers_(TheRegistry(), sessions_, /*pool=*/nullptr, kMaxVectorCopies) {}

  void Run(const Record& record) {
    const std::string caller = (record.target & kAnotherClient) ? "token 1" : "token 0";
    switch (record.kind) {
      case RequestKind::kListEnvs:
        Call<v1::ListEnvsRequest, v1::ListEnvsResponse>(
            record, [&](const auto& request, auto* response) {
              return handlers_.ListEnvs(caller, request, response);
            });
        break;
      case RequestKind::kMake:
        Call<v1::MakeRequest, v1::MakeResponse>(record, [&](const auto& request, auto* response) {
          absl::Status status = handlers_.Make(caller, request, response);
          if (status.ok()) handles_.push_back(response->handle());
          return status;
        });
        break;
      case RequestKind::kReset:
        Call<v1::ResetRequest, v1::ResetResponse>(record, [&](const auto& request, auto* response) {
          return handlers_.Reset(caller, request, response);
        });
        break;
      case RequestKind::kStep:
        Call<v1::StepRequest, v1::StepResponse>(record, [&](const auto& request, auto* response) {
          return handlers_.Step(caller, request, response);
        });
        break;
      case RequestKind::kRender:
        Call<v1::RenderRequest, v1::RenderResponse>(
            record, [&](const auto& request, auto* response) {
              return handlers_.Render(caller, request, response);
            });
        break;
      case RequestKind::kClose:
        Call<v1::CloseRequest, v1::CloseResponse>(record, [&](const auto& request, auto* response) {
          absl::Status status = handlers_.Close(caller, request, response);
          if (status.ok()) std::erase(handles_, request.handle());
          return status;
        });
        break;
      case RequestKind::kGetTransitionModel:
        Call<v1::GetTransitionModelRequest, v1::GetTransitionModelResponse>(
            record, [&](const auto& request, auto* response) {
              return handlers_.GetTransitionModel(caller, request, response);
            });
        break;
      case RequestKind::kVectorReset:
        Call<v1::VectorResetRequest, v1::VectorResetResponse>(
            record, [&](const auto& request, auto* response) {
              return handlers_.VectorReset(caller, request, response);
            });
        break;
      case RequestKind::kVectorStep:
        Call<v1::VectorStepRequest, v1::VectorStepResponse>(
            record, [&](const auto& request, auto* response) {
              return handlers_.VectorStep(caller, request, response);
            });
        break;
      case RequestKind::kSession:
        // The stream's bound handle is the picked one; its requests may name another.
        Call<v1::SessionRequest, v1::SessionResponse>(
            record, [&](const auto& request, auto* response) {
              std::string bound = PickedHandle(record.target).value_or("");
              return handlers_.SessionRequest(caller, request, &bound, response);
            });
        break;
      case RequestKind::kCount:
        break;
    }
  }

 private:
  // The handle of an environment this script made, or nullopt to keep the fuzzed one.
  std::optional<std::string> PickedHandle(uint8_t target) const {
    const uint8_t pick = target & ~kAnotherClient;
    if (pick == kFuzzedHandle || handles_.empty()) return std::nullopt;
    return handles_[pick % handles_.size()];
  }

  // Parses the record's message as a Request (a request that names a handle gets the picked
  // one) and checks what `handler` answers.
  template <typename Request, typename Response, typename Handler>
  void Call(const Record& record, Handler handler) {
    Request request;
    const absl::string_view bytes(record.message.data(), record.message.size());
    if (absl::Status parsed = wire::ParseMessage(bytes, request); !parsed.ok()) {
      Check(parsed, request);  // Bytes the server refuses before any handler sees them.
      return;
    }
    if constexpr (requires { request.set_handle(std::string()); }) {
      if (std::optional<std::string> handle = PickedHandle(record.target)) {
        request.set_handle(*handle);
      }
    }
    Response response;
    Check(handler(request, &response), request);
  }

  static void Check(const absl::Status& status, const google::protobuf::Message& request) {
    if (status.code() != absl::StatusCode::kInternal &&
        status.code() != absl::StatusCode::kUnknown) {
      return;
    }
    std::fprintf(stderr, "a request was answered %s, a bug and never a client's mistake:\n%s\n",
                 status.ToString().c_str(), request.DebugString().c_str());
    std::abort();
  }

  server::SessionStore sessions_;
  server::EnvHandlers handlers_;
  std::vector<std::string> handles_;
};

}  // namespace
}  // namespace gymrpc::fuzz

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  // Protobuf logs every string field of invalid UTF-8 it parses; the fuzzer makes many.
  google::protobuf::SetLogHandler(nullptr);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace gymrpc::fuzz;
  std::string_view script(reinterpret_cast<const char*>(data), size);
  ScriptRunner runner;
  Record record;
  for (int i = 0; i < kMaxRequestsPerInput && NextRecord(script, record); ++i) runner.Run(record);
  return 0;
}
