// gymrpc-server: serves the registered environments over gRPC until SIGINT or SIGTERM, then
// drains (new calls get UNAVAILABLE for --drain_seconds, calls in flight finish) and exits 0.
#include <grpcpp/ext/proto_server_reflection_plugin.h>
#include <grpcpp/grpcpp.h>
#include <malloc.h>
#include <signal.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <iterator>
#include <memory>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "absl/algorithm/container.h"
#include "absl/strings/str_cat.h"
#include "common/text_file.h"
#include "common/thread_pool.h"
#include "envs/physics/register_physics.h"
#include "envs/registry.h"
#include "envs/toy_text/register_toy_text.h"
#include "gflags/gflags.h"
#include "glog/logging.h"
#include "server/authenticator.h"
#include "server/env_handlers.h"
#include "server/env_server.h"
#include "server/listen_address.h"
#include "server/metrics.h"
#include "server/metrics_endpoint.h"
#include "server/metrics_process.h"
#include "server/request_bytes.h"
#include "server/session_store.h"

DEFINE_string(host, "127.0.0.1",
              "Address to listen on. The default serves this machine only; listening on another "
              "interface (e.g. 0.0.0.0) exposes the server to the network.");
DEFINE_int32(port, 50051, "Port to listen on; 0 lets the kernel pick a free one.");
DEFINE_string(listen, "",
              "More addresses to listen on beside --host:--port, comma-separated: unix:PATH for "
              "a Unix-domain socket (clients on this machine skip TCP; the socket file's "
              "permissions say who may connect, and a stale one is replaced), or HOST:PORT. Each "
              "prints a listening line of its own, after the --host:--port one (and the metrics "
              "line).");
DEFINE_int32(max_envs, 1024,
             "Maximum number of live environments, a vector environment counting its copies; "
             "Make beyond it fails.");
DEFINE_int32(max_envs_per_client, 0,
             "Maximum number of live environments one client identity (one --auth_token_file "
             "token) may hold, counted like --max_envs; 0: only --max_envs applies. Without "
             "tokens every client is the same one.");
DEFINE_int32(max_vector_copies, 1024,
             "Maximum number of copies of one vector environment (Make's num_envs).");
DEFINE_int32(max_streams, 1024,
             "Maximum number of Session streams open at once; a stream beyond them ends with "
             "RESOURCE_EXHAUSTED.");
DEFINE_int32(max_message_bytes, 4 << 20,
             "Largest request message the server answers; a larger one is refused with "
             "RESOURCE_EXHAUSTED (inside the stream, for a Session request of up to twice the "
             "limit; gRPC ends the call of a larger one before reading it).");
// What one client may cost the server: bytes, streams, time (docs/security.md).
DEFINE_int64(max_env_bytes, int64_t{1} << 30,
             "Bytes the live environments may hold together, each charged what it declares it "
             "costs (a GridWorld-v0 its cells and transition model, a vector environment every "
             "copy; 256 KiB by default); Make beyond it fails. 0: no byte budget.");
DEFINE_int64(max_env_bytes_per_client, 0,
             "Bytes the live environments of one client identity may hold, counted like "
             "--max_env_bytes; 0: only --max_env_bytes applies.");
DEFINE_int32(max_streams_per_client, 0,
             "Maximum number of Session streams one client identity may have open; 0: only "
             "--max_streams applies. Without tokens every client is the same one.");
DEFINE_int32(stream_idle_timeout_seconds, 600,
             "End a Session stream that has sent no request for this many seconds (with "
             "DEADLINE_EXCEEDED); 0 never does.");
DEFINE_int32(slow_call_threads, 1,
             "Threads that answer Make, Close and GetTransitionModel, which may take "
             "milliseconds, so that they never hold up the io threads' steps.");
DEFINE_int32(vector_threads, 0,
             "Threads that step the copies of vector environments, the calling gRPC thread "
             "included, shared by all of them; 0 means one per core.");
DEFINE_int32(io_threads, 1,
             "Threads that receive and answer calls, each on a completion queue of its own. One "
             "answers a client fastest (no hand-over between threads); more answer many clients "
             "with slow steps (the elevator's) in parallel.");
DEFINE_string(auth_token_file, "",
              "A file of tokens, one per line ('#' starts a comment line): every call must then "
              "carry `authorization: Bearer <token>` metadata with one of them, or it gets "
              "UNAUTHENTICATED, and the environments a token makes are its own (another token "
              "gets PERMISSION_DENIED). Empty: no authentication, everyone shares everything.");
DEFINE_string(tls_cert_file, "",
              "PEM certificate (chain) of the server: with --tls_key_file, the server speaks TLS "
              "only. Empty: plaintext.");
DEFINE_string(tls_key_file, "", "PEM private key of --tls_cert_file.");
DEFINE_string(tls_client_ca_file, "",
              "PEM certificates of the CAs whose client certificates the server accepts: "
              "clients must then present one (mutual TLS), and without --auth_token_file a "
              "client's identity is its certificate's name.");
DEFINE_int32(idle_timeout_seconds, 600,
             "Close an environment after this many seconds without a call; 0 never does.");
DEFINE_double(drain_seconds, 1.0,
              "On SIGINT/SIGTERM, how long to answer new calls with UNAVAILABLE (and health "
              "checks with NOT_SERVING) before stopping, so that connected clients learn the "
              "server is going rather than having calls cancelled.");
DEFINE_int32(shutdown_grace_seconds, 10,
             "On SIGINT/SIGTERM, how long calls in flight may take before they are cancelled.");

// Monitoring (server/metrics.h).
DEFINE_string(metrics_address, "",
              "HOST:PORT to serve Prometheus metrics on, at /metrics; a bare PORT (or :PORT) is "
              "127.0.0.1:PORT, and port 0 lets the kernel pick one (printed on the line after "
              "the listening line). Listening on another interface (e.g. 0.0.0.0:9464) shows "
              "the environment ids and client identities to the network. Empty: no metrics.");

namespace {

// How long the last statuses may take to go out once no call is in flight.
constexpr std::chrono::milliseconds kLastStatusGrace(250);

std::string HostPort(const std::string& host, int port) {
  const bool ipv6 = host.find(':') != std::string::npos;
  return ipv6 ? absl::StrCat("[", host, "]:", port) : absl::StrCat(host, ":", port);
}

// The whole of `path`, or nothing (with a logged error) when it cannot be read.
std::optional<std::string> ReadFile(const std::string& path, const char* flag) {
  absl::StatusOr<std::string> contents = gymrpc::ReadWholeFile(path);
  if (!contents.ok()) {
    LOG(ERROR) << flag << ": " << contents.status().message();
    return std::nullopt;
  }
  return *std::move(contents);
}

// Plaintext, or TLS (mutual with a client CA) from the --tls_* flags; null when a file cannot
// be read.
std::shared_ptr<grpc::ServerCredentials> ServerCredentials() {
  if (FLAGS_tls_cert_file.empty()) return grpc::InsecureServerCredentials();
  const std::optional<std::string> cert = ReadFile(FLAGS_tls_cert_file, "--tls_cert_file");
  const std::optional<std::string> key = ReadFile(FLAGS_tls_key_file, "--tls_key_file");
  if (!cert || !key) return nullptr;
  grpc::SslServerCredentialsOptions options;
  options.pem_key_cert_pairs.push_back({*key, *cert});
  if (!FLAGS_tls_client_ca_file.empty()) {
    const std::optional<std::string> ca =
        ReadFile(FLAGS_tls_client_ca_file, "--tls_client_ca_file");
    if (!ca) return nullptr;
    options.pem_root_certs = *ca;
    options.client_certificate_request = GRPC_SSL_REQUEST_AND_REQUIRE_CLIENT_CERTIFICATE_AND_VERIFY;
  }
  return grpc::SslServerCredentials(options);
}

bool ValidFlags() {
  bool ok = true;
  auto check = [&ok](bool condition, const char* message) {
    if (!condition) {
      std::cerr << "gymrpc-server: " << message << "\n";
      ok = false;
    }
  };
  check(FLAGS_port >= 0 && FLAGS_port <= 65535, "--port must be in [0, 65535]");
  if (!FLAGS_listen.empty()) {
    const absl::Status listen = gymrpc::server::ParseListenAddresses(FLAGS_listen).status();
    check(listen.ok(), std::string(listen.message()).c_str());
  }
  check(FLAGS_max_envs > 0, "--max_envs must be positive");
  check(FLAGS_max_envs_per_client >= 0, "--max_envs_per_client must be >= 0");
  check(FLAGS_max_vector_copies > 0, "--max_vector_copies must be positive");
  check(FLAGS_max_streams >= 0, "--max_streams must be >= 0");
  check(FLAGS_max_message_bytes > 0, "--max_message_bytes must be positive");
  check(FLAGS_max_env_bytes >= 0, "--max_env_bytes must be >= 0");
  check(FLAGS_max_env_bytes_per_client >= 0, "--max_env_bytes_per_client must be >= 0");
  check(FLAGS_max_streams_per_client >= 0, "--max_streams_per_client must be >= 0");
  check(FLAGS_stream_idle_timeout_seconds >= 0, "--stream_idle_timeout_seconds must be >= 0");
  check(FLAGS_slow_call_threads >= 1, "--slow_call_threads must be >= 1");
  check(FLAGS_tls_cert_file.empty() == FLAGS_tls_key_file.empty(),
        "--tls_cert_file and --tls_key_file go together");
  check(FLAGS_tls_client_ca_file.empty() || !FLAGS_tls_cert_file.empty(),
        "--tls_client_ca_file needs --tls_cert_file and --tls_key_file");
  check(FLAGS_io_threads >= 1, "--io_threads must be >= 1");
  check(FLAGS_vector_threads >= 0, "--vector_threads must be >= 0");
  check(FLAGS_idle_timeout_seconds >= 0, "--idle_timeout_seconds must be >= 0");
  check(FLAGS_drain_seconds >= 0, "--drain_seconds must be >= 0");
  check(FLAGS_shutdown_grace_seconds >= 0, "--shutdown_grace_seconds must be >= 0");
  if (!FLAGS_metrics_address.empty()) {
    const absl::Status address =
        gymrpc::server::ParseMetricsAddress(FLAGS_metrics_address).status();
    check(address.ok(), std::string(address.message()).c_str());
  }
  return ok;
}

// The metrics and their endpoint, with --metrics_address; both null without it.
struct Metrics {
  std::unique_ptr<gymrpc::server::ServerMetrics> counters;
  std::unique_ptr<gymrpc::server::MetricsEndpoint> endpoint;
};

// Serves them before the gRPC port opens, so that an address it cannot serve on stops the
// server before any client comes; nullopt (with a logged error) then.
std::optional<Metrics> StartMetrics() {
  Metrics metrics;
  if (FLAGS_metrics_address.empty()) return metrics;
  metrics.counters = std::make_unique<gymrpc::server::ServerMetrics>();
  absl::StatusOr<std::unique_ptr<gymrpc::server::MetricsEndpoint>> endpoint =
      gymrpc::server::MetricsEndpoint::Start(
          FLAGS_metrics_address,
          {metrics.counters->registry(), std::make_shared<gymrpc::server::ProcessCollector>()});
  if (!endpoint.ok()) {
    LOG(ERROR) << "--metrics_address: " << endpoint.status().message();
    return std::nullopt;
  }
  metrics.endpoint = *std::move(endpoint);
  return metrics;
}

}  // namespace

int main(int argc, char** argv) {
  gflags::SetUsageMessage("serves reinforcement-learning environments over gRPC");
  gflags::ParseCommandLineFlags(&argc, &argv, true);
  FLAGS_logtostderr = true;
  google::InitGoogleLogging(argv[0]);
  if (!ValidFlags()) return EXIT_FAILURE;
  // glibc gives the top of a thread's heap back to the kernel whenever more than 128 KiB of it
  // is free, and each give-back flushes the TLBs of every CPU: a vector step's response frees
  // that much, so it paid a flush per call (8% of the server's time at 256 Taxi copies).
  mallopt(M_TRIM_THRESHOLD, 64 << 20);

  // Block the stop signals in every thread (gRPC's threads inherit this mask); main waits for
  // them with sigwait, so no handler runs in signal context.
  sigset_t stop_signals;
  sigemptyset(&stop_signals);
  sigaddset(&stop_signals, SIGINT);
  sigaddset(&stop_signals, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &stop_signals, nullptr);

  gymrpc::envs::Registry registry;
  for (const absl::Status& s :
       {gymrpc::envs::RegisterToyTextEnvs(registry), gymrpc::envs::RegisterPhysicsEnvs(registry)}) {
    if (!s.ok()) {
      LOG(ERROR) << "registering environments failed: " << s;
      return EXIT_FAILURE;
    }
  }
  const std::optional<Metrics> metrics = StartMetrics();
  if (!metrics) return EXIT_FAILURE;
  gymrpc::server::SessionStore sessions(
      {.max_sessions = static_cast<size_t>(FLAGS_max_envs),
       .max_sessions_per_owner = static_cast<size_t>(FLAGS_max_envs_per_client),
       .max_bytes = FLAGS_max_env_bytes,
       .max_bytes_per_owner = FLAGS_max_env_bytes_per_client,
       .idle_timeout = std::chrono::seconds(FLAGS_idle_timeout_seconds),
       .metrics = metrics->counters.get()});
  const int vector_threads =
      FLAGS_vector_threads > 0
          ? FLAGS_vector_threads
          : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  gymrpc::ThreadPool vector_pool(vector_threads);
  gymrpc::server::EnvHandlers handlers(registry, sessions, &vector_pool, FLAGS_max_vector_copies,
                                       metrics->counters.get());
  gymrpc::server::Authenticator authenticator;
  if (!FLAGS_auth_token_file.empty()) {
    absl::StatusOr<gymrpc::server::Authenticator> from_file =
        gymrpc::server::Authenticator::FromTokenFile(FLAGS_auth_token_file);
    if (!from_file.ok()) {
      LOG(ERROR) << "--auth_token_file: " << from_file.status();
      return EXIT_FAILURE;
    }
    authenticator = *std::move(from_file);
  }
  gymrpc::server::EnvServer env_server(
      handlers, authenticator,
      {.io_threads = FLAGS_io_threads,
       .max_streams = FLAGS_max_streams,
       .max_streams_per_client = FLAGS_max_streams_per_client,
       .stream_idle_timeout = std::chrono::seconds(FLAGS_stream_idle_timeout_seconds),
       .max_request_bytes = static_cast<size_t>(FLAGS_max_message_bytes),
       .slow_call_threads = FLAGS_slow_call_threads,
       .metrics = metrics->counters.get()});

  grpc::reflection::InitProtoReflectionServerBuilderPlugin();
  grpc::ServerBuilder builder;
  // gRPC shares ports between processes by default (SO_REUSEPORT): a second server on a busy
  // port would start and steal half the connections instead of failing.
  builder.AddChannelArgument(GRPC_ARG_ALLOW_REUSEPORT, 0);
  // Without BDP probing, each stream's HTTP/2 receive window stays at its initial size
  // instead of growing to megabytes: a Session client that writes requests and never reads
  // the answers made the server buffer 40 MB of its requests per stream before its writes
  // stalled, and about 1 MB with it off. Requests are small; a large one takes a few more
  // window updates.
  builder.AddChannelArgument(GRPC_ARG_HTTP2_BDP_PROBE, 0);
  int port = 0;
  const std::shared_ptr<grpc::ServerCredentials> credentials = ServerCredentials();
  if (credentials == nullptr) return EXIT_FAILURE;
  builder.AddListeningPort(HostPort(FLAGS_host, FLAGS_port), credentials, &port);
  // --listen's addresses, with the same credentials; ValidFlags checked the flag.
  const std::vector<gymrpc::server::ListenAddress> more_addresses =
      FLAGS_listen.empty() ? std::vector<gymrpc::server::ListenAddress>()
                           : *gymrpc::server::ParseListenAddresses(FLAGS_listen);
  // gRPC sets each selected port at BuildAndStart: 0 for an address it could not listen on.
  std::vector<int> more_ports(more_addresses.size(), 0);
  for (size_t i = 0; i < more_addresses.size(); ++i) {
    builder.AddListeningPort(more_addresses[i].uri, credentials, &more_ports[i]);
  }
  builder.SetMaxReceiveMessageSize(gymrpc::server::TransportMessageLimit(FLAGS_max_message_bytes));
  env_server.AddTo(builder);
  std::unique_ptr<grpc::Server> server = builder.BuildAndStart();
  if (server == nullptr || port == 0 || absl::c_linear_search(more_ports, 0)) {
    LOG(ERROR) << "cannot listen on " << HostPort(FLAGS_host, FLAGS_port)
               << (FLAGS_listen.empty() ? "" : absl::StrCat(" and ", FLAGS_listen))
               << " (is a port in use, an address not on this machine, or a socket's directory "
                  "missing or not writable?)";
    return EXIT_FAILURE;
  }
  env_server.Start(server.get());
  std::cout << "gymrpc-server listening on " << HostPort(FLAGS_host, port) << std::endl;
  if (metrics->endpoint != nullptr) {
    std::cout << "gymrpc-server metrics on " << metrics->endpoint->address() << std::endl;
  }
  for (size_t i = 0; i < more_addresses.size(); ++i) {
    std::cout << "gymrpc-server listening on "
              << gymrpc::server::ListeningName(more_addresses[i], more_ports[i]) << std::endl;
  }
  LOG(INFO) << registry.List().size() << " environments registered; --max_envs=" << FLAGS_max_envs
            << " --idle_timeout_seconds=" << FLAGS_idle_timeout_seconds
            << " --io_threads=" << FLAGS_io_threads << " --vector_threads=" << vector_threads
            << (authenticator.enabled() ? "; calls need a token" : "; no token needed")
            << (FLAGS_tls_cert_file.empty()        ? "; plaintext"
                : FLAGS_tls_client_ca_file.empty() ? "; TLS"
                                                   : "; mutual TLS");

  int signal_number = 0;
  sigwait(&stop_signals, &signal_number);
  LOG(INFO) << "received " << strsignal(signal_number) << "; draining calls in flight";
  const auto deadline =
      std::chrono::system_clock::now() + std::chrono::seconds(FLAGS_shutdown_grace_seconds);
  env_server.StartDraining();
  std::this_thread::sleep_for(std::chrono::duration<double>(FLAGS_drain_seconds));
  const bool calls_done = env_server.WaitForCallsInFlight(deadline);
  if (!calls_done) {
    LOG(WARNING) << "calls still in flight after --shutdown_grace_seconds; cancelling them";
  }
  // With no call or stream left, nothing is lost by closing the connections soon: the grace
  // lets the last statuses (a health Watch's) go out. Waiting longer would wait for idle
  // clients to acknowledge gRPC's graceful GOAWAY, which a client with no call in flight reads
  // only at its next backup poll (every 5 s).
  env_server.Shutdown(calls_done
                          ? std::min(deadline, std::chrono::system_clock::now() + kLastStatusGrace)
                          : deadline);
  LOG(INFO) << "stopped";
  return EXIT_SUCCESS;
}
