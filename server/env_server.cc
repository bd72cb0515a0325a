#include "server/env_server.h"

#include <chrono>
#include <functional>

#include "common/status_macros.h"
#include "glog/logging.h"
#include "wire/convert.h"

namespace gymrpc::server {

EnvServer::IoThread::IoThread(std::unique_ptr<grpc::ServerCompletionQueue> queue)
    : io(std::move(queue)),
      end_idle_sessions([this] {
        // Over a copy, so that the loop does not depend on when a stream leaves the set.
        const std::vector<SessionCall*> sessions(io.sessions().begin(), io.sessions().end());
        for (SessionCall* session : sessions) session->EndIfIdle(CallTracker::Unavailable());
        const std::vector<LeaseCall*> leases(io.leases().begin(), io.leases().end());
        for (LeaseCall* lease : leases) lease->End(CallTracker::Unavailable());
      }),
      stop([this] { io.Stop(); }) {}

EnvServer::EnvServer(EnvHandlers& handlers, const Authenticator& authenticator, Options options)
    : handlers_(handlers),
      authenticator_(authenticator),
      tracker_(options.max_streams),
      session_services_{service_, handlers_, authenticator_, tracker_, options.metrics},
      lease_services_{service_, handlers_, authenticator_, tracker_, options.metrics},
      options_(options) {
  CHECK_GE(options_.io_threads, 1);
  using Service = v1::EnvService::AsyncService;
  AddEnvMethod(&Service::RequestListEnvs, &EnvHandlers::ListEnvs);
  AddEnvMethod(&Service::RequestMake, &EnvHandlers::Make);
  AddEnvMethod(&Service::RequestReset, &EnvHandlers::Reset);
  AddEnvMethod(&Service::RequestStep, &EnvHandlers::Step);
  AddEnvMethod(&Service::RequestRender, &EnvHandlers::Render);
  AddEnvMethod(&Service::RequestClose, &EnvHandlers::Close);
  AddEnvMethod(&Service::RequestGetTransitionModel, &EnvHandlers::GetTransitionModel);
  AddEnvMethod(&Service::RequestVectorReset, &EnvHandlers::VectorReset);
  AddEnvMethod(&Service::RequestVectorStep, &EnvHandlers::VectorStep);
  AddUnaryMethod(UnaryMethod<HealthService::Request, HealthService::Response>{
      .await =
          [this](grpc::ServerContext* context, HealthService::Request* request,
                 grpc::ServerAsyncResponseWriter<HealthService::Response>* responder,
                 grpc::ServerCompletionQueue* queue, void* tag) {
            health_.RequestCheck(context, request, responder, queue, queue, tag);
          },
      .answer =
          [this](const grpc::ServerContext&, const HealthService::Request& request,
                 HealthService::Response* response) { return health_.Answer(request, response); }});
  await_first_calls_.push_back([this](IoQueue& io) { SessionCall::Await(io, session_services_); });
  await_first_calls_.push_back([this](IoQueue& io) { LeaseCall::Await(io, lease_services_); });
}

template <typename Service, typename Request, typename Response, typename Handle>
void EnvServer::AddEnvMethod(void (Service::*await)(grpc::ServerContext*, Request*,
                                                    grpc::ServerAsyncResponseWriter<Response>*,
                                                    grpc::CompletionQueue*,
                                                    grpc::ServerCompletionQueue*, void*),
                             Handle handle) {
  RpcMetrics* const rpc =
      options_.metrics == nullptr
          ? nullptr
          : options_.metrics->ForMethod(MethodOfRequest(Request::descriptor()->name()));
  AddUnaryMethod(UnaryMethod<Request, Response>{
      .await =
          [this, await](grpc::ServerContext* context, Request* request,
                        grpc::ServerAsyncResponseWriter<Response>* responder,
                        grpc::ServerCompletionQueue* queue, void* tag) {
            (service_.*await)(context, request, responder, queue, queue, tag);
          },
      .answer =
          [this, handle, rpc](const grpc::ServerContext& context, const Request& request,
                              Response* response) {
            if (!tracker_.Begin()) return CallTracker::Unavailable();
            const auto start = rpc != nullptr ? std::chrono::steady_clock::now()
                                              : std::chrono::steady_clock::time_point();
            const absl::Status status = [&]() -> absl::Status {
              absl::StatusOr<std::string> caller = authenticator_.Identify(context);
              if (!caller.ok() && options_.metrics != nullptr) {
                options_.metrics->Refused(Refusal::kAuthTokenFile, "");
              }
              RETURN_IF_ERROR(caller.status());
              return std::invoke(handle, handlers_, *caller, request, response);
            }();
            tracker_.End();
            if (rpc != nullptr) {
              rpc->Observe(status.code(), std::chrono::steady_clock::now() - start);
            }
            return wire::ToGrpcStatus(status);
          }});
}

template <typename Request, typename Response>
void EnvServer::AddUnaryMethod(UnaryMethod<Request, Response> method) {
  auto stored = std::make_shared<UnaryMethod<Request, Response>>(std::move(method));
  await_first_calls_.push_back(
      [stored = stored.get()](IoQueue& io) { UnaryCall<Request, Response>::Await(io, *stored); });
  methods_.push_back(std::move(stored));
}

EnvServer::~EnvServer() {
  if (server_ != nullptr) Shutdown(std::chrono::system_clock::now());
}

void EnvServer::AddTo(grpc::ServerBuilder& builder) {
  builder.RegisterService(&service_);
  builder.RegisterService(&health_);
  for (int i = 0; i < options_.io_threads; ++i) {
    io_threads_.push_back(std::make_unique<IoThread>(builder.AddCompletionQueue()));
  }
}

void EnvServer::Start(grpc::Server* server) {
  server_ = server;
  for (std::unique_ptr<IoThread>& io_thread : io_threads_) {
    IoQueue& io = io_thread->io;
    io_thread->thread = std::thread([this, &io] {
      for (const std::function<void(IoQueue&)>& await_first_call : await_first_calls_) {
        await_first_call(io);
      }
      while (io.CompleteNext()) {
      }
    });
  }
}

void EnvServer::StartDraining() {
  tracker_.StartDraining();
  health_.StopServing();
  // The sessions belong to their io threads: each ends its own.
  for (std::unique_ptr<IoThread>& io_thread : io_threads_) {
    io_thread->drain_alarm.Set(io_thread->io.queue(), std::chrono::system_clock::now(),
                               io_thread->end_idle_sessions.tag());
  }
}

void EnvServer::Shutdown(std::chrono::system_clock::time_point deadline) {
  if (server_ == nullptr) return;
  health_.EndWatches();
  server_->Shutdown(deadline);
  for (std::unique_ptr<IoThread>& io_thread : io_threads_) {
    io_thread->stop_alarm.Set(io_thread->io.queue(), std::chrono::system_clock::now(),
                              io_thread->stop.tag());
  }
  for (std::unique_ptr<IoThread>& io_thread : io_threads_) io_thread->thread.join();
  server_ = nullptr;
}

}  // namespace gymrpc::server
