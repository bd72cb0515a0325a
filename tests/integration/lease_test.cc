// The Lease RPC against the real server: environments made with a lease are closed when its call
// ends (cancelled here as a dying client's connection would end it), the others are not; a Make
// with an unknown or another client's lease makes nothing; the drain ends leases at once.
#include <gmock/gmock.h>
#include <grpcpp/grpcpp.h>
#include <gtest/gtest.h>

#include <chrono>
#include <fstream>
#include <memory>
#include <string>
#include <thread>

#include "gymrpc/v1/env_service.grpc.pb.h"
#include "tests/integration/server_process.h"
#include "tests/integration/start_server.h"
#include "tests/scratch_dir.h"

namespace gymrpc {
namespace {

using ::testing::HasSubstr;

// Generous: how long the server may take to see a cancelled call (milliseconds in practice).
constexpr std::chrono::seconds kPatience(30);
constexpr char kAlice[] = "alice-0123456789abcdef0123456789";
constexpr char kBob[] = "bob-0123456789abcdef0123456789ab";

class OpenLease {
 public:
  explicit OpenLease(v1::EnvService::Stub& stub, const std::string& token = "") {
    if (!token.empty()) context_.AddMetadata("authorization", "Bearer " + token);
    reader_ = stub.Lease(&context_, v1::LeaseRequest());
    v1::LeaseResponse response;
    if (reader_->Read(&response)) id_ = response.lease_id();
  }
  ~OpenLease() {
    if (finished_) return;
    context_.TryCancel();
    Finish().IgnoreError();
  }

  const std::string& id() const { return id_; }
  void Cancel() { context_.TryCancel(); }
  // Waits for the call's end (after the server ended it) and returns its status.
  grpc::Status Finish() {
    v1::LeaseResponse ignored;
    while (reader_->Read(&ignored)) {
    }
    finished_ = true;
    return reader_->Finish();
  }

 private:
  grpc::ClientContext context_;
  std::unique_ptr<grpc::ClientReader<v1::LeaseResponse>> reader_;
  std::string id_;
  bool finished_ = false;
};

grpc::Status Make(v1::EnvService::Stub& stub, const std::string& lease_id, std::string* handle,
                  const std::string& token = "") {
  grpc::ClientContext context;
  if (!token.empty()) context.AddMetadata("authorization", "Bearer " + token);
  v1::MakeRequest request;
  request.set_env_id("Taxi-v3");
  request.set_lease_id(lease_id);
  v1::MakeResponse response;
  const grpc::Status status = stub.Make(&context, request, &response);
  *handle = response.handle();
  return status;
}

grpc::StatusCode ResetCode(v1::EnvService::Stub& stub, const std::string& handle) {
  grpc::ClientContext context;
  v1::ResetRequest request;
  request.set_handle(handle);
  v1::ResetResponse response;
  return stub.Reset(&context, request, &response).error_code();
}

std::unique_ptr<v1::EnvService::Stub> StubFor(const testing::ServerProcess& server) {
  return v1::EnvService::NewStub(
      grpc::CreateChannel(server.target(), grpc::InsecureChannelCredentials()));
}

TEST(LeaseTest, EnvironmentsOfAnEndedLeaseAreClosedAndTheOthersLive) {
  std::unique_ptr<testing::ServerProcess> server = testing::StartServerOrFail();
  ASSERT_NE(server, nullptr);
  std::unique_ptr<v1::EnvService::Stub> stub = StubFor(*server);
  auto lease = std::make_unique<OpenLease>(*stub);
  ASSERT_FALSE(lease->id().empty());
  std::string leased, vector_leased, unleased;
  ASSERT_TRUE(Make(*stub, lease->id(), &leased).ok());
  {
    grpc::ClientContext context;
    v1::MakeRequest request;
    request.set_env_id("CartPole-v1");
    request.set_num_envs(3);
    request.set_lease_id(lease->id());
    v1::MakeResponse response;
    ASSERT_TRUE(stub->Make(&context, request, &response).ok());
    vector_leased = response.handle();
  }
  ASSERT_TRUE(Make(*stub, "", &unleased).ok());
  EXPECT_EQ(ResetCode(*stub, leased), grpc::StatusCode::OK);

  lease->Cancel();
  const auto give_up = std::chrono::steady_clock::now() + kPatience;
  while (ResetCode(*stub, leased) == grpc::StatusCode::OK &&
         std::chrono::steady_clock::now() < give_up) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  EXPECT_EQ(ResetCode(*stub, leased), grpc::StatusCode::NOT_FOUND);
  grpc::ClientContext context;
  v1::VectorResetRequest request;
  request.set_handle(vector_leased);
  v1::VectorResetResponse response;
  EXPECT_EQ(stub->VectorReset(&context, request, &response).error_code(),
            grpc::StatusCode::NOT_FOUND);
  EXPECT_EQ(ResetCode(*stub, unleased), grpc::StatusCode::OK);
  // The ended lease makes nothing more.
  std::string late;
  const grpc::Status ended = Make(*stub, lease->id(), &late);
  EXPECT_EQ(ended.error_code(), grpc::StatusCode::NOT_FOUND);
  EXPECT_THAT(ended.error_message(), HasSubstr("the lease ended"));
  EXPECT_EQ(server->Stop(), 0);
}

TEST(LeaseTest, AMakeWithABadLeaseMakesNothing) {
  testing::ScratchDir dir("gymrpc_lease_test");
  const std::string tokens = dir.Path("tokens");
  std::ofstream(tokens) << kAlice << "\n" << kBob << "\n";
  std::unique_ptr<testing::ServerProcess> server =
      testing::StartServerOrFail({"--max_envs=1", "--auth_token_file=" + tokens});
  ASSERT_NE(server, nullptr);
  std::unique_ptr<v1::EnvService::Stub> stub = StubFor(*server);
  std::string handle;
  const grpc::Status unknown = Make(*stub, "no-such-lease", &handle, kAlice);
  EXPECT_EQ(unknown.error_code(), grpc::StatusCode::NOT_FOUND);
  OpenLease alices(*stub, kAlice);
  ASSERT_FALSE(alices.id().empty());
  const grpc::Status bobs = Make(*stub, alices.id(), &handle, kBob);
  EXPECT_EQ(bobs.error_code(), grpc::StatusCode::PERMISSION_DENIED);
  EXPECT_THAT(bobs.error_message(), HasSubstr("belongs to another client"));
  // Nothing was counted against --max_envs=1.
  EXPECT_TRUE(Make(*stub, alices.id(), &handle, kAlice).ok());
  EXPECT_EQ(server->Stop(), 0);
}

TEST(LeaseTest, TheDrainEndsLeasesWithUnavailable) {
  std::unique_ptr<testing::ServerProcess> server = testing::StartServerOrFail();
  ASSERT_NE(server, nullptr);
  std::unique_ptr<v1::EnvService::Stub> stub = StubFor(*server);
  OpenLease lease(*stub);
  ASSERT_FALSE(lease.id().empty());
  int exit_code = -1;
  std::thread stop([&] { exit_code = server->Stop(); });
  const grpc::Status ended = lease.Finish();
  stop.join();
  EXPECT_EQ(ended.error_code(), grpc::StatusCode::UNAVAILABLE) << ended.error_message();
  EXPECT_EQ(exit_code, 0);
}

}  // namespace
}  // namespace gymrpc
