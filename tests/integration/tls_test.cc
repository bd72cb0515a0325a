// TLS and mutual TLS over the wire, with certificates this test makes with openssl: a TLS
// server answers only clients that trust its CA and speak TLS; a mutual-TLS server answers
// only clients with a certificate from its client CA, and an environment belongs to the
// certificate that made it.
#include <gmock/gmock.h>
#include <grpcpp/grpcpp.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <memory>
#include <string>

#include "absl/strings/str_cat.h"
#include "client_cpp/channel.h"
#include "client_cpp/remote_env.h"
#include "tests/integration/server_process.h"
#include "tests/scratch_dir.h"

namespace gymrpc::client {
namespace {

using ::testing::HasSubstr;

class TlsTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new testing::ScratchDir("gymrpc_tls_test");
    const std::string key = "-newkey ec -pkeyopt ec_paramgen_curve:prime256v1 -nodes";
    // Two CAs: ours, and a stranger's.
    for (const std::string ca : {"ca", "other_ca"}) {
      Run(absl::StrCat("openssl req -x509 ", key, " -days 2 -subj /CN=gymrpc-test-", ca,
                       " -keyout ", Path(ca + ".key"), " -out ", Path(ca + ".pem")));
    }
    // The server's certificate names 127.0.0.1, where the tests reach it.
    Run(absl::StrCat("printf 'subjectAltName=IP:127.0.0.1,DNS:localhost' > ", Path("san.ext")));
    Sign("server", "ca", "-extfile " + Path("san.ext"));
    for (const std::string client : {"alice", "bob"}) Sign(client, "ca", "");
    Sign("stranger", "other_ca", "");
  }
  static void TearDownTestSuite() {
    delete dir_;
    dir_ = nullptr;
  }

  static std::string Path(const std::string& name) { return dir_->Path(name); }
  static void Run(const std::string& command) {
    ASSERT_EQ(std::system((command + " 2>/dev/null").c_str()), 0) << command;
  }
  // A key and a certificate for `name`, signed by `ca`.
  static void Sign(const std::string& name, const std::string& ca, const std::string& extra) {
    Run(absl::StrCat(
        "openssl req -newkey ec -pkeyopt ec_paramgen_curve:prime256v1 -nodes -subj /CN=", name,
        " -keyout ", Path(name + ".key"), " -out ", Path(name + ".csr")));
    Run(absl::StrCat("openssl x509 -req -days 2 -in ", Path(name + ".csr"), " -CA ",
                     Path(ca + ".pem"), " -CAkey ", Path(ca + ".key"), " -CAcreateserial -out ",
                     Path(name + ".pem"), " ", extra));
  }
  static std::string Pem(const std::string& name) { return *ReadPemFile(Path(name)); }

  static std::unique_ptr<testing::ServerProcess> StartServer(bool mutual) {
    std::vector<std::string> flags = {"--tls_cert_file=" + Path("server.pem"),
                                      "--tls_key_file=" + Path("server.key")};
    if (mutual) flags.push_back("--tls_client_ca_file=" + Path("ca.pem"));
    absl::StatusOr<std::unique_ptr<testing::ServerProcess>> server =
        testing::ServerProcess::Start(flags);
    EXPECT_TRUE(server.ok()) << server.status();
    return server.ok() ? std::move(*server) : nullptr;
  }

  // A client trusting `ca`, presenting `client`'s certificate unless it is empty.
  static std::shared_ptr<grpc::Channel> Channel(const testing::ServerProcess& server,
                                                const std::string& ca, const std::string& client) {
    ChannelOptions options{.tls_root_certs = Pem(ca + ".pem")};
    if (!client.empty()) {
      options.tls_client_cert = Pem(client + ".pem");
      options.tls_client_key = Pem(client + ".key");
    }
    return MakeChannel(server.target(), options);
  }

  // Make with a short deadline: a refused handshake shows as UNAVAILABLE.
  static absl::StatusOr<std::unique_ptr<RemoteEnv>> MakeTaxi(std::shared_ptr<grpc::Channel> c) {
    return RemoteEnv::Make(std::move(c), "Taxi-v3", {}, {.timeout = std::chrono::seconds(5)});
  }

  inline static testing::ScratchDir* dir_ = nullptr;
};

TEST_F(TlsTest, ATlsServerAnswersOnlyTlsClientsThatTrustItsCa) {
  std::unique_ptr<testing::ServerProcess> server = StartServer(/*mutual=*/false);
  ASSERT_NE(server, nullptr);
  absl::StatusOr<std::unique_ptr<RemoteEnv>> env = MakeTaxi(Channel(*server, "ca", ""));
  ASSERT_TRUE(env.ok()) << env.status();
  EXPECT_TRUE((*env)->Reset(0).ok());
  EXPECT_EQ(MakeTaxi(MakeChannel(server->target())).status().code(),
            absl::StatusCode::kUnavailable);
  EXPECT_EQ(MakeTaxi(Channel(*server, "other_ca", "")).status().code(),
            absl::StatusCode::kUnavailable);
  env->reset();
  EXPECT_EQ(server->Stop(), 0);
}

TEST_F(TlsTest, AMutualTlsServerNeedsAClientCertificateAndKeepsEnvironmentsApart) {
  std::unique_ptr<testing::ServerProcess> server = StartServer(/*mutual=*/true);
  ASSERT_NE(server, nullptr);
  EXPECT_EQ(MakeTaxi(Channel(*server, "ca", "")).status().code(), absl::StatusCode::kUnavailable);
  EXPECT_EQ(MakeTaxi(Channel(*server, "ca", "stranger")).status().code(),
            absl::StatusCode::kUnavailable);

  absl::StatusOr<std::unique_ptr<RemoteEnv>> alices = MakeTaxi(Channel(*server, "ca", "alice"));
  ASSERT_TRUE(alices.ok()) << alices.status();
  ASSERT_TRUE((*alices)->Reset(0).ok());
  auto bob = v1::EnvService::NewStub(Channel(*server, "ca", "bob"));
  v1::ResetRequest reset;
  reset.set_handle((*alices)->handle());
  v1::ResetResponse response;
  grpc::ClientContext context;
  const grpc::Status denied = bob->Reset(&context, reset, &response);
  EXPECT_EQ(denied.error_code(), grpc::StatusCode::PERMISSION_DENIED);
  EXPECT_THAT(denied.error_message(), HasSubstr("belongs to another client"));
  EXPECT_TRUE((*alices)->Step(int64_t{0}).ok());
  alices->reset();
  EXPECT_EQ(server->Stop(), 0);
}

TEST(TlsStartTest, BadTlsFlagsFailToStart) {
  EXPECT_FALSE(testing::ServerProcess::Start({"--tls_cert_file=/nonexistent.pem"}).ok());
  EXPECT_FALSE(testing::ServerProcess::Start(
                   {"--tls_cert_file=/nonexistent.pem", "--tls_key_file=/nonexistent.key"})
                   .ok());
}

}  // namespace
}  // namespace gymrpc::client
