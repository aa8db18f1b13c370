// In-process harness: the same server::Server that main.cc runs, on
// 127.0.0.1:0, with stubs; shut down in the destructor.
#ifndef ROBOEMU_TESTS_TESTING_TEST_SERVER_H_
#define ROBOEMU_TESTS_TESTING_TEST_SERVER_H_

#include <grpcpp/channel.h>

#include <memory>
#include <string>

#include "roboemu/v1/emulators.grpc.pb.h"
#include "roboemu/v1/simulator.grpc.pb.h"
#include "roboemu/v1/trainer.grpc.pb.h"
#include "server/server.h"

namespace roboemu::testing {

// Not thread-safe itself; the stubs it hands out are.
class TestServer {
 public:
  // Returns the options TestServer uses by default: 127.0.0.1:0, an
  // in-memory store, 2 pool threads, a short watch poll.
  static server::Server::Options DefaultOptions();

  // Starts the server; aborts the test binary if it can't.
  explicit TestServer(server::Server::Options options = DefaultOptions());
  ~TestServer();

  server::Server& server() { return *server_; }
  int port() const { return server_->port(); }
  // A channel over TCP to 127.0.0.1:port().
  std::shared_ptr<grpc::Channel> channel() const { return channel_; }

  // Stubs on channel(); each call returns a new stub.
  std::unique_ptr<v1::Trainer::Stub> trainer() const;
  std::unique_ptr<v1::Emulators::Stub> emulators() const;
  std::unique_ptr<v1::Simulator::Stub> simulator() const;

 private:
  std::unique_ptr<server::Server> server_;
  std::shared_ptr<grpc::Channel> channel_;
};

}  // namespace roboemu::testing

#endif  // ROBOEMU_TESTS_TESTING_TEST_SERVER_H_
