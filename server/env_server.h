// EnvServer: gymrpc's gRPC services on the async API. Each io thread drives a completion queue
// of its own and answers the calls that come on it inline: the thread that reads a request off
// the socket also steps the environment and writes the answer, with no hand-over to another
// thread. On the 2-core machine that halves the cost of a step over the wire against gRPC's
// callback API, whose calls hop between threads (bench/README.md has the figures). One io
// thread is the fastest for one client; more serve many clients with slow steps in parallel,
// at the price of hand-overs (gRPC's pollers then take each other's socket events).
//
// Every EnvService call, and the first request of a Session stream, is identified by the
// Authenticator (UNAUTHENTICATED when it must carry a token and does not); health checks are
// not, since probes carry no credentials.
//
// The EnvService methods are raw (raw_env_service.h): each request is parsed here, so that a
// request over --max_message_bytes is RESOURCE_EXHAUSTED and bytes that are no request are
// INVALID_ARGUMENT, each with a message, never gRPC's INTERNAL. Make, Close and
// GetTransitionModel, which may take milliseconds, are answered on a SlowCallPool, so that
// they never hold up an io thread's steps.
//
// Draining (call_tracker.h): from StartDraining() on, the health service says NOT_SERVING, new
// calls get UNAVAILABLE, which clients know to retry elsewhere, idle Session streams and Lease
// calls are ended, and the calls in flight finish; only then does Shutdown stop gRPC.
#ifndef GYMRPC_SERVER_ENV_SERVER_H_
#define GYMRPC_SERVER_ENV_SERVER_H_

#include <grpcpp/alarm.h>
#include <grpcpp/grpcpp.h>

#include <chrono>
#include <functional>
#include <memory>
#include <thread>
#include <vector>

#include "gymrpc/v1/env_service.grpc.pb.h"
#include "server/authenticator.h"
#include "server/call_tracker.h"
#include "server/completion_event.h"
#include "server/env_handlers.h"
#include "server/health_service.h"
#include "server/idle_stream_sweep.h"
#include "server/io_queue.h"
#include "server/lease_call.h"
#include "server/metrics.h"
#include "server/raw_env_service.h"
#include "server/session_call.h"
#include "server/slow_call_pool.h"
#include "server/unary_call.h"

namespace gymrpc::server {

class EnvServer {
 public:
  struct Options {
    // Threads that receive and answer calls, each with its own completion queue; >= 1.
    int io_threads = 1;
    // Session streams open at once, in total and per client (zero: only the total); a stream
    // beyond them ends with RESOURCE_EXHAUSTED.
    int max_streams = 1024;
    int max_streams_per_client = 0;
    // How long a Session stream may wait for its next request; zero: forever.
    std::chrono::milliseconds stream_idle_timeout{0};
    // The largest request answered; a larger one is RESOURCE_EXHAUSTED. The server's gRPC
    // limit must be TransportMessageLimit of it (request_bytes.h).
    size_t max_request_bytes = 4 << 20;
    // Threads that answer Make, Close and GetTransitionModel; >= 1.
    int slow_call_threads = 1;
    // Where the calls' latencies, the open streams and the refusals are counted; null: nowhere.
    // Must outlive the server.
    ServerMetrics* metrics = nullptr;
  };

  // `handlers` and `authenticator` must outlive the server.
  EnvServer(EnvHandlers& handlers, const Authenticator& authenticator, Options options);
  // Shuts down if Shutdown was not called.
  ~EnvServer();
  EnvServer(const EnvServer&) = delete;
  EnvServer& operator=(const EnvServer&) = delete;

  // Registers the services and the io threads' completion queues; before BuildAndStart.
  void AddTo(grpc::ServerBuilder& builder);
  // Starts the io threads; after BuildAndStart gave `server`.
  void Start(grpc::Server* server);

  // NOT_SERVING, new calls UNAVAILABLE and idle Session streams ended, from now on.
  void StartDraining();
  // Waits until no call is in flight and no Session stream is open, or `deadline` passes; true
  // when none is.
  bool WaitForCallsInFlight(std::chrono::system_clock::time_point deadline) const {
    return tracker_.WaitForCallsInFlight(deadline);
  }
  // Shuts gRPC down (cancelling the calls still in flight at `deadline`) and joins the io
  // threads.
  void Shutdown(std::chrono::system_clock::time_point deadline);

 private:
  struct IoThread {
    IoThread(std::unique_ptr<grpc::ServerCompletionQueue> queue,
             std::chrono::milliseconds stream_idle_timeout);
    IoQueue io;
    // Ends the idle Session streams and every Lease call of the queue.
    FunctionEvent end_idle_sessions;
    FunctionEvent stop;
    IdleStreamSweep idle_sweep;
    grpc::Alarm drain_alarm;
    grpc::Alarm stop_alarm;
    std::thread thread;
  };

  // Serves a unary method of EnvService: `await` is the raw service's Request method, `handle`
  // the EnvHandlers member that answers the parsed request, on `pool` when not null.
  template <typename Request, typename Response, typename Handle>
  void AddEnvMethod(void (RawEnvService::*await)(grpc::ServerContext*, grpc::ByteBuffer*,
                                                 grpc::ServerAsyncResponseWriter<grpc::ByteBuffer>*,
                                                 grpc::CompletionQueue*,
                                                 grpc::ServerCompletionQueue*, void*),
                    Handle handle, SlowCallPool* pool = nullptr);
  template <typename Request, typename Response>
  void AddUnaryMethod(UnaryMethod<Request, Response> method);

  EnvHandlers& handlers_;
  const Authenticator& authenticator_;
  const Options options_;
  CallTracker tracker_;
  RawEnvService service_;
  HealthService health_;
  SlowCallPool slow_calls_;
  const SessionServices session_services_{service_,
                                          handlers_,
                                          authenticator_,
                                          tracker_,
                                          options_.max_request_bytes,
                                          options_.stream_idle_timeout,
                                          options_.metrics};
  const LeaseServices lease_services_{
      service_,     handlers_,       authenticator_, tracker_, options_.max_request_bytes,
      &slow_calls_, options_.metrics};
  // The methods' descriptions, which their calls point to, and what awaits each one's first call
  // on a queue.
  std::vector<std::shared_ptr<void>> methods_;
  std::vector<std::function<void(IoQueue&)>> await_first_calls_;
  std::vector<std::unique_ptr<IoThread>> io_threads_;
  grpc::Server* server_ = nullptr;
};

}  // namespace gymrpc::server

#endif  // GYMRPC_SERVER_ENV_SERVER_H_
