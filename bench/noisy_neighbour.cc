#include "bench/noisy_neighbour.h"

#include <string>
#include <utility>

#include "absl/strings/str_cat.h"
#include "wire/convert.h"

namespace gymrpc::bench {
namespace {

v1::MakeRequest BigGridWorld() {
  v1::MakeRequest make;
  make.set_env_id("GridWorld-v0");
  auto& kwargs = *make.mutable_kwargs()->mutable_fields();
  for (int r = 0; r < 100; ++r) {
    std::string row(100, '.');
    if (r == 0) row.front() = 'S';
    if (r == 99) row.back() = 'G';
    kwargs["map"].mutable_list_value()->add_values()->set_string_value(row);
  }
  for (double p : {0.7, 0.1, 0.1, 0.1}) {
    kwargs["slip"].mutable_list_value()->add_values()->set_number_value(p);
  }
  return make;
}

}  // namespace

NoisyNeighbour::NoisyNeighbour(const std::string& target) {
  grpc::ChannelArguments arguments;
  // The model is larger than a client's default 4 MiB.
  arguments.SetMaxReceiveMessageSize(-1);
  stub_ = v1::EnvService::NewStub(
      grpc::CreateCustomChannel(target, grpc::InsecureChannelCredentials(), arguments));
  thread_ = std::thread([this] { Loop(); });
}

NoisyNeighbour::~NoisyNeighbour() {
  {
    std::lock_guard lock(mu_);
    stopping_ = true;
  }
  changed_.notify_all();
  thread_.join();
}

absl::Status NoisyNeighbour::Run() {
  std::unique_lock lock(mu_);
  running_ = true;
  changed_.notify_all();
  changed_.wait(lock, [this] { return in_round_ || !error_.ok(); });
  return std::exchange(error_, absl::OkStatus());
}

absl::Status NoisyNeighbour::Pause() {
  std::unique_lock lock(mu_);
  running_ = false;
  changed_.wait(lock, [this] { return !in_round_; });
  return std::exchange(error_, absl::OkStatus());
}

int NoisyNeighbour::rounds() const {
  std::lock_guard lock(mu_);
  return rounds_;
}

void NoisyNeighbour::Loop() {
  std::unique_lock lock(mu_);
  for (;;) {
    changed_.wait(lock, [this] { return running_ || stopping_; });
    if (stopping_) return;
    in_round_ = true;
    changed_.notify_all();
    lock.unlock();
    absl::Status status = OneRound();
    lock.lock();
    in_round_ = false;
    ++rounds_;
    if (!status.ok()) {
      error_ = std::move(status);
      running_ = false;
    }
    changed_.notify_all();
  }
}

absl::Status NoisyNeighbour::OneRound() {
  static const v1::MakeRequest* const make = new v1::MakeRequest(BigGridWorld());
  v1::MakeResponse made;
  {
    grpc::ClientContext context;
    const grpc::Status status = stub_->Make(&context, *make, &made);
    if (!status.ok()) return wire::FromGrpcStatus(status);
  }
  v1::GetTransitionModelRequest request;
  request.set_handle(made.handle());
  v1::GetTransitionModelResponse model;
  {
    grpc::ClientContext context;
    const grpc::Status status = stub_->GetTransitionModel(&context, request, &model);
    if (!status.ok()) return wire::FromGrpcStatus(status);
  }
  if (model.num_states() != 10000) {
    return absl::InternalError(absl::StrCat("the model has ", model.num_states(), " states"));
  }
  v1::CloseRequest close;
  close.set_handle(made.handle());
  v1::CloseResponse closed;
  grpc::ClientContext context;
  return wire::FromGrpcStatus(stub_->Close(&context, close, &closed));
}

}  // namespace gymrpc::bench
