#include "tests/testing/test_server.h"

#include <grpcpp/create_channel.h>
#include <grpcpp/security/credentials.h>

#include <cstdio>
#include <cstdlib>

#include "absl/strings/str_cat.h"

namespace roboemu::testing {

server::Server::Options TestServer::DefaultOptions() {
  server::Server::Options options;
  options.listen_address = "127.0.0.1:0";
  options.store_path = ":memory:";
  options.pool_threads = 2;
  options.manager.max_running_jobs = 2;
  options.manager.max_queued_jobs = 64;
  options.watch_poll = absl::Milliseconds(50);
  return options;
}

TestServer::TestServer(server::Server::Options options) {
  absl::StatusOr<std::unique_ptr<server::Server>> server =
      server::Server::Start(options);
  if (!server.ok()) {
    std::fprintf(stderr, "TestServer: %s\n",
                 server.status().ToString().c_str());
    std::abort();
  }
  server_ = *std::move(server);
  channel_ = grpc::CreateChannel(absl::StrCat("127.0.0.1:", server_->port()),
                                 grpc::InsecureChannelCredentials());
}

TestServer::~TestServer() { server_->Shutdown(absl::Now() + absl::Seconds(5)); }

std::unique_ptr<v1::Trainer::Stub> TestServer::trainer() const {
  return v1::Trainer::NewStub(channel_);
}
std::unique_ptr<v1::Emulators::Stub> TestServer::emulators() const {
  return v1::Emulators::NewStub(channel_);
}
std::unique_ptr<v1::Simulator::Stub> TestServer::simulator() const {
  return v1::Simulator::NewStub(channel_);
}

}  // namespace roboemu::testing
