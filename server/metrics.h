// ServerMetrics: what gymrpc-server tells Prometheus (--metrics_address, metrics_endpoint.h),
// counted where each event happens, one hook per event:
//   gymrpc_environments{env_id,client}         gauge: live environments (a vector environment
//                                              counts its copies); SessionStore
//   gymrpc_steps_total{env_id,client}          counter: environment steps served (a vector step
//                                              of N copies counts N); EnvHandlers
//   gymrpc_rpc_duration_seconds{method,code}   histogram: how long the server took to answer a
//                                              call, from its request read to its answer ready;
//                                              a Session stream's requests are
//                                              method="Session.Step" and so on; EnvServer and
//                                              SessionCall
//   gymrpc_refusals_total{code,reason,client}  counter: calls refused by a limit, the reason
//                                              being the limit's flag (max_envs, ...), or for
//                                              want of a token (auth_token_file)
//   gymrpc_session_streams                     gauge: open Session streams; SessionCall
//   gymrpc_idle_reaps_total                    counter: environments closed for being idle
//                                              (--idle_timeout_seconds); SessionStore
// The process's own (process_resident_memory_bytes, process_cpu_seconds_total, ...) are
// metrics_process.h's.
//
// `client` is the caller's identity (authenticator.h): "token 2" with --auth_token_file, never
// the token, or a certificate's name with mutual TLS; without either there is one anonymous
// client and no client label.
//
// The step path must not pay for a lookup: an environment's counters are found once, when it is
// made (ForEnv), and kept by its Session, so a step increments an atomic; its call's latency goes
// to the histogram of its method and code, resolved when the server starts (OK) or at the code's
// first call, and a histogram takes one short lock per observation (bench/metrics_figures.h
// measures the whole cost).
#ifndef GYMRPC_SERVER_METRICS_H_
#define GYMRPC_SERVER_METRICS_H_

#include <prometheus/counter.h>
#include <prometheus/family.h>
#include <prometheus/gauge.h>
#include <prometheus/histogram.h>
#include <prometheus/registry.h>

#include <array>
#include <atomic>
#include <chrono>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <utility>
#include <vector>

#include "absl/status/status.h"
#include "absl/strings/string_view.h"
#include "gymrpc/v1/env_service.pb.h"

namespace gymrpc::server {

// The counters of one environment id for one client.
struct EnvMetrics {
  prometheus::Gauge& environments;
  prometheus::Counter& steps;
};

// The latency histograms of one method, one per status code, each looked up once: the first
// call with a code finds (or makes) its histogram, later ones only observe.
class RpcMetrics {
 public:
  RpcMetrics(prometheus::Family<prometheus::Histogram>& family, std::string method);

  void Observe(absl::StatusCode code, std::chrono::steady_clock::duration elapsed);

 private:
  // absl::StatusCode's values, 0 (OK) to 16 (UNAUTHENTICATED).
  static constexpr int kCodes = 17;

  prometheus::Family<prometheus::Histogram>& family_;
  const std::string method_;
  std::array<std::atomic<prometheus::Histogram*>, kCodes> by_code_{};
};

// The limits a refusal names, by their flags.
enum class Refusal {
  kMaxEnvs,
  kMaxEnvsPerClient,
  kMaxEnvBytes,
  kMaxEnvBytesPerClient,
  kMaxVectorCopies,
  kMaxStreams,
  kMaxStreamsPerClient,
  // A request over --max_message_bytes that the server read (up to twice the limit; gRPC ends
  // the call of a larger one unread, uncounted).
  kMaxMessageBytes,
  // No token, or not one of --auth_token_file's.
  kAuthTokenFile,
};

class ServerMetrics {
 public:
  ServerMetrics();
  ServerMetrics(const ServerMetrics&) = delete;
  ServerMetrics& operator=(const ServerMetrics&) = delete;

  // What the endpoint serves.
  std::shared_ptr<prometheus::Registry> registry() const { return registry_; }

  // The counters of `env_id` for `client`, made on first use; they live as long as this object.
  // Thread-safe.
  EnvMetrics* ForEnv(const std::string& env_id, const std::string& client);
  // The latency of `method` ("Step", "Session.Step"), made on first use; call it when the
  // server starts, not per call. Thread-safe.
  RpcMetrics* ForMethod(const std::string& method);

  // One request of a Session stream, answered in `elapsed`: method "Session.<its unary
  // method>", code that of the answer's error (OK without one).
  void ObserveSessionRequest(const v1::SessionRequest& request, const v1::SessionResponse& response,
                             std::chrono::steady_clock::duration elapsed);

  void Refused(Refusal refusal, const std::string& client);
  void IdleReaped(size_t environments) { idle_reaps_.Increment(static_cast<double>(environments)); }
  void StreamOpened() { session_streams_.Increment(); }
  void StreamClosed() { session_streams_.Decrement(); }

 private:
  const std::shared_ptr<prometheus::Registry> registry_;
  prometheus::Family<prometheus::Gauge>& environments_;
  prometheus::Family<prometheus::Counter>& steps_;
  prometheus::Family<prometheus::Histogram>& rpc_duration_;
  prometheus::Family<prometheus::Counter>& refusals_;
  prometheus::Gauge& session_streams_;
  prometheus::Counter& idle_reaps_;
  std::mutex mu_;
  // std::map: its nodes, which callers point to, never move.
  std::map<std::pair<std::string, std::string>, EnvMetrics> envs_;
  std::map<std::string, RpcMetrics> methods_;
  // Indexed by SessionRequest::RequestCase, resolved when the metrics are made.
  std::vector<RpcMetrics*> session_requests_;
};

// The method label of a unary call whose request message is named `request_name`
// ("StepRequest" -> "Step").
std::string MethodOfRequest(absl::string_view request_name);

}  // namespace gymrpc::server

#endif  // GYMRPC_SERVER_METRICS_H_
