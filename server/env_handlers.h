// EnvHandlers: what each RPC does, from request message to response message, with no gRPC
// runtime in sight. The gRPC service (env_server.h) is a thin adapter over it, and the fuzzer
// and tests can drive the same code directly.
#ifndef GYMRPC_SERVER_ENV_HANDLERS_H_
#define GYMRPC_SERVER_ENV_HANDLERS_H_

#include <string>

#include "absl/status/status.h"
#include "common/thread_pool.h"
#include "envs/registry.h"
#include "gymrpc/v1/env_service.pb.h"
#include "server/lease_table.h"
#include "server/metrics.h"
#include "server/session_store.h"

namespace gymrpc::server {

class EnvHandlers {
 public:
  // All must outlive the handlers; `pool` steps the copies of vector environments (null: one
  // after the other on the calling thread), of which a vector environment has at most
  // `max_vector_copies`; `metrics` counts the refusals of those limits (null: nowhere). The
  // registry's specs are listed once, here.
  EnvHandlers(const envs::Registry& registry, SessionStore& sessions, ThreadPool* pool = nullptr,
              int max_vector_copies = 1024, ServerMetrics* metrics = nullptr);

  // Every call names its `caller`, the identity the server's Authenticator gave it (empty
  // without authentication): the environments it makes are its own, and the handle of one it
  // does not own is refused with PERMISSION_DENIED. Make charges what the environment costs
  // (Registry::HeldBytes) against the store's budgets before building anything.
  absl::Status ListEnvs(const std::string& caller, const v1::ListEnvsRequest& request,
                        v1::ListEnvsResponse* response) const;
  absl::Status Make(const std::string& caller, const v1::MakeRequest& request,
                    v1::MakeResponse* response);
  absl::Status Reset(const std::string& caller, const v1::ResetRequest& request,
                     v1::ResetResponse* response);
  absl::Status Step(const std::string& caller, const v1::StepRequest& request,
                    v1::StepResponse* response);
  absl::Status Render(const std::string& caller, const v1::RenderRequest& request,
                      v1::RenderResponse* response);
  absl::Status Close(const std::string& caller, const v1::CloseRequest& request,
                     v1::CloseResponse* response);
  absl::Status GetTransitionModel(const std::string& caller,
                                  const v1::GetTransitionModelRequest& request,
                                  v1::GetTransitionModelResponse* response);
  absl::Status VectorReset(const std::string& caller, const v1::VectorResetRequest& request,
                           v1::VectorResetResponse* response);
  absl::Status VectorStep(const std::string& caller, const v1::VectorStepRequest& request,
                          v1::VectorStepResponse* response);

  // One request of a Session stream. `bound_handle` is the stream's handle, empty until its
  // first request names one. A refused request becomes response->error (and OK is returned:
  // the stream goes on); non-OK only when the stream cannot go on: its first request names no
  // handle, or one the caller cannot use (NOT_FOUND, PERMISSION_DENIED), which would refuse
  // every later request too.
  absl::Status SessionRequest(const std::string& caller, const v1::SessionRequest& request,
                              std::string* bound_handle, v1::SessionResponse* response);

  // A Lease call opened: a new lease of `caller`, its id in the response.
  absl::Status OpenLease(const std::string& caller, v1::LeaseResponse* response);
  // A Lease call ended: closes the environments made with `lease_id` that are still open.
  void EndLease(const std::string& lease_id);
  size_t open_leases() const { return leases_.size(); }

 private:
  absl::Status ResetHandle(const std::string& caller, const std::string& handle,
                           const v1::ResetRequest& request, v1::ResetResponse* response);
  absl::Status StepHandle(const std::string& caller, const std::string& handle,
                          const v1::StepRequest& request, v1::StepResponse* response);
  absl::Status RenderHandle(const std::string& caller, const std::string& handle,
                            v1::RenderResponse* response);
  absl::Status VectorResetHandle(const std::string& caller, const std::string& handle,
                                 const v1::VectorResetRequest& request,
                                 v1::VectorResetResponse* response);
  absl::Status VectorStepHandle(const std::string& caller, const std::string& handle,
                                const v1::VectorStepRequest& request,
                                v1::VectorStepResponse* response);
  absl::Status MakeVector(const std::string& caller, const v1::MakeRequest& request,
                          const EnvSpec& spec, const Struct& kwargs,
                          std::optional<int> max_episode_steps, v1::MakeResponse* response);
  // Binds a new environment to the request's lease, if it names one; closes it if the lease
  // ended meanwhile.
  absl::Status BindToLease(const std::string& caller, const v1::MakeRequest& request,
                           const std::string& handle);

  const envs::Registry& registry_;
  SessionStore& sessions_;
  LeaseTable leases_;
  ThreadPool* pool_;
  const int max_vector_copies_;
  ServerMetrics* const metrics_;
  v1::ListEnvsResponse listing_;
};

}  // namespace gymrpc::server

#endif  // GYMRPC_SERVER_ENV_HANDLERS_H_
