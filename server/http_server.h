// The dashboard's HTTP port: the embedded pages, the JSON API of
// server/http_api.h, live curves as Server-Sent Events and /metrics; over
// TLS when the gRPC port has it, with the same bearer tokens.
#ifndef ROBOEMU_SERVER_HTTP_SERVER_H_
#define ROBOEMU_SERVER_HTTP_SERVER_H_

#include <atomic>
#include <functional>
#include <memory>
#include <string>
#include <thread>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "absl/time/time.h"
#include "server/auth.h"
#include "server/http_api.h"
#include "server/job_manager.h"

namespace httplib {
class Server;
struct Request;
struct Response;
}  // namespace httplib

namespace roboemu::server {

// Runs cpp-httplib's server on a listener thread and a worker pool of its
// own (each open event stream holds one worker). Start() returns it
// serving; Stop() may be called from any thread, once or more.
class HttpServer {
 public:
  struct Options {
    // host:port ("127.0.0.1:8080", "[::1]:0"); port 0 picks a free one.
    std::string listen_address;
    // TLS and bearer tokens, as for the gRPC port (server/auth.h).
    SecurityOptions security;
    // Worker threads: concurrent requests and open event streams.
    int threads = 8;
    // How long an event stream waits for news before it checks whether
    // its reader and the server are still there.
    absl::Duration watch_poll = absl::Milliseconds(200);
    // An idle event stream sends a comment this often, so a reader that
    // went away is noticed.
    absl::Duration keepalive = absl::Seconds(10);
  };

  // Produces the body of GET /metrics.
  using MetricsFunction = std::function<std::string()>;

  // Binds and starts serving. `api` and `manager` are not owned and must
  // outlive the server; without `metrics` GET /metrics is 404.
  // InvalidArgument for a malformed address, FailedPrecondition when the
  // TLS files can't be loaded, Unavailable when the address can't be bound.
  static absl::StatusOr<std::unique_ptr<HttpServer>> Start(
      const Options& options, HttpApi* api, JobManager* manager,
      MetricsFunction metrics = nullptr);

  // Calls Stop().
  ~HttpServer();
  HttpServer(const HttpServer&) = delete;
  HttpServer& operator=(const HttpServer&) = delete;

  // Returns the bound port.
  int port() const { return port_; }

  // Closes the listener, ends open event streams at their next poll and
  // joins every thread. Idempotent.
  void Stop();

 private:
  HttpServer(const Options& options, HttpApi* api, JobManager* manager,
             MetricsFunction metrics);

  // Installs every route on http_.
  void AddRoutes();
  // Checks that the caller of `request` may call `method` (server/roles.h):
  // Unauthenticated without a valid token, PermissionDenied when its role
  // is too weak. OK for everyone when the server has no tokens.
  absl::Status Authorize(const httplib::Request& request,
                         absl::string_view method) const;
  // Serves GET /api/jobs/{id}/events.
  void StreamEvents(const httplib::Request& request,
                    httplib::Response& response);

  // Constant after construction.
  const Options options_;
  HttpApi* const api_;         // Not owned.
  JobManager* const manager_;  // Not owned.
  const MetricsFunction metrics_;
  const TokenTable tokens_;
  std::unique_ptr<httplib::Server> http_;
  std::thread listener_;
  int port_ = 0;

  // Set by Stop(); open event streams end when they see it.
  std::atomic<bool> stopping_{false};
};

}  // namespace roboemu::server

#endif  // ROBOEMU_SERVER_HTTP_SERVER_H_
