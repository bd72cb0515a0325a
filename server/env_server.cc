#include "server/env_server.h"

#include <chrono>
#include <functional>

#include "common/status_macros.h"
#include "glog/logging.h"
#include "server/request_bytes.h"
#include "wire/convert.h"

namespace gymrpc::server {

EnvServer::IoThread::IoThread(std::unique_ptr<grpc::ServerCompletionQueue> queue,
                              std::chrono::milliseconds stream_idle_timeout)
    : io(std::move(queue)),
      end_idle_sessions([this] {
        // Over a copy, so that the loop does not depend on when a stream leaves the set.
        const std::vector<SessionCall*> sessions(io.sessions().begin(), io.sessions().end());
        for (SessionCall* session : sessions) session->EndIfIdle(CallTracker::Unavailable());
        const std::vector<LeaseCall*> leases(io.leases().begin(), io.leases().end());
        for (LeaseCall* lease : leases) lease->End(CallTracker::Unavailable());
      }),
      stop([this] {
        io.Stop();
        idle_sweep.Stop();
      }),
      idle_sweep(io, stream_idle_timeout) {}

EnvServer::EnvServer(EnvHandlers& handlers, const Authenticator& authenticator, Options options)
    : handlers_(handlers),
      authenticator_(authenticator),
      options_(options),
      tracker_(options.max_streams, options.max_streams_per_client, options.metrics),
      health_(options.max_request_bytes),
      slow_calls_(options.slow_call_threads) {
  CHECK_GE(options_.io_threads, 1);
  using Service = RawEnvService;
  using namespace v1;  // NOLINT: the request and response types, for the lines below
  AddEnvMethod<ListEnvsRequest, ListEnvsResponse>(&Service::RequestListEnvs,
                                                  &EnvHandlers::ListEnvs);
  AddEnvMethod<MakeRequest, MakeResponse>(&Service::RequestMake, &EnvHandlers::Make, &slow_calls_);
  AddEnvMethod<ResetRequest, ResetResponse>(&Service::RequestReset, &EnvHandlers::Reset);
  AddEnvMethod<StepRequest, StepResponse>(&Service::RequestStep, &EnvHandlers::Step);
  AddEnvMethod<RenderRequest, RenderResponse>(&Service::RequestRender, &EnvHandlers::Render);
  AddEnvMethod<CloseRequest, CloseResponse>(&Service::RequestClose, &EnvHandlers::Close,
                                            &slow_calls_);
  AddEnvMethod<GetTransitionModelRequest, GetTransitionModelResponse>(
      &Service::RequestGetTransitionModel, &EnvHandlers::GetTransitionModel, &slow_calls_);
  AddEnvMethod<VectorResetRequest, VectorResetResponse>(&Service::RequestVectorReset,
                                                        &EnvHandlers::VectorReset);
  AddEnvMethod<VectorStepRequest, VectorStepResponse>(&Service::RequestVectorStep,
                                                      &EnvHandlers::VectorStep);
  // Raw as well, so that a probe's bad bytes are INVALID_ARGUMENT too.
  AddUnaryMethod(UnaryMethod<grpc::ByteBuffer, grpc::ByteBuffer>{
      .await =
          [this](grpc::ServerContext* context, grpc::ByteBuffer* request,
                 grpc::ServerAsyncResponseWriter<grpc::ByteBuffer>* responder,
                 grpc::ServerCompletionQueue* queue, void* tag) {
            health_.RequestCheck(context, request, responder, queue, queue, tag);
          },
      .answer =
          [this](const grpc::ServerContext&, grpc::ByteBuffer& request_bytes,
                 grpc::ByteBuffer* response_bytes) {
            HealthService::Request request;
            HealthService::Response response;
            if (absl::Status parsed =
                    ParseRequest(request_bytes, options_.max_request_bytes, request);
                !parsed.ok()) {
              return wire::ToGrpcStatus(parsed);
            }
            const grpc::Status status = health_.Answer(request, &response);
            if (!status.ok()) return status;
            return wire::ToGrpcStatus(SerializeResponse(response, response_bytes));
          }});
  await_first_calls_.push_back([this](IoQueue& io) { SessionCall::Await(io, session_services_); });
  await_first_calls_.push_back([this](IoQueue& io) { LeaseCall::Await(io, lease_services_); });
}

template <typename Request, typename Response, typename Handle>
void EnvServer::AddEnvMethod(
    void (RawEnvService::*await)(grpc::ServerContext*, grpc::ByteBuffer*,
                                 grpc::ServerAsyncResponseWriter<grpc::ByteBuffer>*,
                                 grpc::CompletionQueue*, grpc::ServerCompletionQueue*, void*),
    Handle handle, SlowCallPool* pool) {
  RpcMetrics* const rpc =
      options_.metrics == nullptr
          ? nullptr
          : options_.metrics->ForMethod(MethodOfRequest(Request::descriptor()->name()));
  AddUnaryMethod(UnaryMethod<grpc::ByteBuffer, grpc::ByteBuffer>{
      .await =
          [this, await](grpc::ServerContext* context, grpc::ByteBuffer* request,
                        grpc::ServerAsyncResponseWriter<grpc::ByteBuffer>* responder,
                        grpc::ServerCompletionQueue* queue, void* tag) {
            (service_.*await)(context, request, responder, queue, queue, tag);
          },
      .answer =
          [this, handle, rpc](const grpc::ServerContext& context, grpc::ByteBuffer& request_bytes,
                              grpc::ByteBuffer* response_bytes) {
            if (!tracker_.Begin()) return CallTracker::Unavailable();
            const auto start = rpc != nullptr ? std::chrono::steady_clock::now()
                                              : std::chrono::steady_clock::time_point();
            // Request and response on one arena, freed at once: a vector step's response holds
            // a Struct of infos per copy.
            google::protobuf::Arena arena;
            auto* request = google::protobuf::Arena::CreateMessage<Request>(&arena);
            auto* response = google::protobuf::Arena::CreateMessage<Response>(&arena);
            const absl::Status status = [&]() -> absl::Status {
              absl::StatusOr<std::string> caller = authenticator_.Identify(context);
              if (!caller.ok() && options_.metrics != nullptr) {
                options_.metrics->Refused(Refusal::kAuthTokenFile, "");
              }
              RETURN_IF_ERROR(caller.status());
              const absl::Status parsed =
                  ParseRequest(request_bytes, options_.max_request_bytes, *request);
              if (absl::IsResourceExhausted(parsed) && options_.metrics != nullptr) {
                options_.metrics->Refused(Refusal::kMaxMessageBytes, *caller);
              }
              RETURN_IF_ERROR(parsed);
              RETURN_IF_ERROR(std::invoke(handle, handlers_, *caller, *request, response));
              return SerializeResponse(*response, response_bytes);
            }();
            tracker_.End();
            if (rpc != nullptr) {
              rpc->Observe(status.code(), std::chrono::steady_clock::now() - start);
            }
            return wire::ToGrpcStatus(status);
          },
      .pool = pool});
}

template <typename Request, typename Response>
void EnvServer::AddUnaryMethod(UnaryMethod<Request, Response> method) {
  auto stored = std::make_shared<UnaryMethod<Request, Response>>(std::move(method));
  await_first_calls_.push_back([stored = stored.get()](IoQueue& io) {
    for (int i = 0; i < UnaryCall<Request, Response>::Concurrency(*stored); ++i) {
      UnaryCall<Request, Response>::Await(io, *stored);
    }
  });
  methods_.push_back(std::move(stored));
}

EnvServer::~EnvServer() {
  if (server_ != nullptr) Shutdown(std::chrono::system_clock::now());
}

void EnvServer::AddTo(grpc::ServerBuilder& builder) {
  builder.RegisterService(&service_);
  builder.RegisterService(&health_);
  for (int i = 0; i < options_.io_threads; ++i) {
    io_threads_.push_back(
        std::make_unique<IoThread>(builder.AddCompletionQueue(), options_.stream_idle_timeout));
  }
}

void EnvServer::Start(grpc::Server* server) {
  server_ = server;
  for (std::unique_ptr<IoThread>& io_thread : io_threads_) {
    IoThread* self = io_thread.get();
    io_thread->thread = std::thread([this, self] {
      for (const std::function<void(IoQueue&)>& await_first_call : await_first_calls_) {
        await_first_call(self->io);
      }
      self->idle_sweep.Start();
      while (self->io.CompleteNext()) {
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
