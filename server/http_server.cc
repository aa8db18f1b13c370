#include "server/http_server.h"

#include <httplib.h>

#include <memory>
#include <string>
#include <utility>

#include "absl/strings/match.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/strip.h"
#include "absl/time/clock.h"
#include "api/training_conversions.h"
#include "core/base/status_macros.h"
#include "server/curve_follower.h"
#include "server/log.h"
#include "server/record_views.h"
#include "server/web_assets.h"

namespace roboemu::server {
namespace {

struct HostPort {
  std::string host;
  int port = 0;
};

// Splits "host:port" or "[v6]:port".
absl::StatusOr<HostPort> ParseHostPort(absl::string_view address) {
  const size_t colon = address.rfind(':');
  HostPort parsed;
  if (colon != absl::string_view::npos && colon > 0 &&
      absl::SimpleAtoi(address.substr(colon + 1), &parsed.port) &&
      parsed.port >= 0 && parsed.port <= 65535) {
    absl::string_view host = address.substr(0, colon);
    if (absl::ConsumePrefix(&host, "[") && !absl::ConsumeSuffix(&host, "]")) {
      host = "";
    }
    parsed.host = std::string(host);
  }
  if (parsed.host.empty()) {
    return absl::InvalidArgumentError(
        absl::StrCat("http_listen: must be host:port, got \"", address, "\""));
  }
  return parsed;
}

void Send(const HttpReply& reply, httplib::Response& response) {
  response.status = reply.status;
  response.set_content(reply.body, reply.content_type);
}

// One stderr line per failed request, as RpcLogInterceptor writes per RPC.
void LogFailure(const httplib::Request& request, const HttpReply& reply) {
  if (reply.status < 400) return;
  LogLine("http_failed")
      .Add("method", request.method)
      .Add("path", request.path)
      .Add("status", reply.status)
      .Add("peer", absl::StrCat(request.remote_addr, ":", request.remote_port))
      .Emit();
}

HttpRequest ToHttpRequest(const httplib::Request& request) {
  HttpRequest converted;
  for (size_t i = 1; i < request.matches.size(); ++i) {
    converted.args.push_back(request.matches[i].str());
  }
  for (const auto& [name, value] : request.params) {
    converted.query[name] = value;
  }
  converted.body = request.body;
  return converted;
}

// "data: <json>" framed as one event (the JSON holds no newline).
std::string Event(absl::string_view type, absl::string_view json) {
  if (type.empty()) return absl::StrCat("data: ", json, "\n\n");
  return absl::StrCat("event: ", type, "\ndata: ", json, "\n\n");
}

}  // namespace

absl::StatusOr<std::unique_ptr<HttpServer>> HttpServer::Start(
    const Options& options, HttpApi* api, JobManager* manager,
    MetricsFunction metrics) {
  ASSIGN_OR_RETURN(const HostPort address,
                   ParseHostPort(options.listen_address));
  if (options.threads < 1) {
    return absl::InvalidArgumentError(
        absl::StrCat("http threads: must be >= 1, got ", options.threads));
  }
  std::unique_ptr<HttpServer> server(
      new HttpServer(options, api, manager, std::move(metrics)));
  const SecurityOptions& security = options.security;
  if (security.tls_cert_path.empty()) {
    server->http_ = std::make_unique<httplib::Server>();
  } else {
    server->http_ = std::make_unique<httplib::SSLServer>(
        security.tls_cert_path.c_str(), security.tls_key_path.c_str());
  }
  if (!server->http_->is_valid()) {
    return absl::FailedPreconditionError(absl::StrCat(
        "http_listen: cannot load the TLS certificate ", security.tls_cert_path,
        " and key ", security.tls_key_path));
  }
  const int threads = options.threads;
  server->http_->new_task_queue = [threads] {
    return new httplib::ThreadPool(threads);
  };
  // Short idle keep-alives: Stop() waits for idle connections to lapse.
  server->http_->set_keep_alive_timeout(2);
  server->AddRoutes();
  server->port_ = address.port == 0
                      ? server->http_->bind_to_any_port(address.host)
                      : (server->http_->bind_to_port(address.host, address.port)
                             ? address.port
                             : -1);
  if (server->port_ <= 0) {
    return absl::UnavailableError(
        absl::StrCat("http_listen: cannot bind ", options.listen_address));
  }
  httplib::Server* http = server->http_.get();
  server->listener_ = std::thread([http] { http->listen_after_bind(); });
  // stop() is a no-op until the loop runs, so Stop() must not come sooner.
  while (!http->is_running()) absl::SleepFor(absl::Milliseconds(1));
  return server;
}

HttpServer::HttpServer(const Options& options, HttpApi* api,
                       JobManager* manager, MetricsFunction metrics)
    : options_(options),
      api_(api),
      manager_(manager),
      metrics_(std::move(metrics)),
      tokens_(EffectiveTokens(options.security)) {}

HttpServer::~HttpServer() { Stop(); }

void HttpServer::Stop() {
  if (stopping_.exchange(true)) return;
  if (http_ != nullptr) http_->stop();
  if (listener_.joinable()) listener_.join();
}

absl::Status HttpServer::Authorize(const httplib::Request& request,
                                   absl::string_view method) const {
  if (tokens_.empty()) return absl::OkStatus();
  std::string header;
  const bool has_header = request.has_header("Authorization");
  if (has_header) header = request.get_header_value("Authorization");
  ASSIGN_OR_RETURN(const Role role,
                   tokens_.Authenticate(has_header ? &header : nullptr));
  return CheckRole(role, method);
}

void HttpServer::AddRoutes() {
  using Handler = HttpReply (HttpApi::*)(const HttpRequest&);
  struct Route {
    const char* verb;
    const char* pattern;
    const char* method;  // the RPC it stands for (server/roles.h)
    Handler handler;
  };
  static constexpr char kId[] = "([^/]+)";
  const Route routes[] = {
      {"GET", "/api/jobs", "roboemu.v1.Trainer/ListJobs", &HttpApi::ListJobs},
      {"POST", "/api/jobs", "roboemu.v1.Trainer/StartJob", &HttpApi::StartJob},
      {"GET", "/api/jobs/$", "roboemu.v1.Trainer/GetJob", &HttpApi::GetJob},
      {"GET", "/api/jobs/$/curve", "roboemu.v1.Trainer/WatchJob",
       &HttpApi::Curve},
      {"POST", "/api/jobs/$/stop", "roboemu.v1.Trainer/StopJob",
       &HttpApi::StopJob},
      {"GET", "/api/models", "roboemu.v1.Emulators/ListModels",
       &HttpApi::ListModels},
      {"GET", "/api/models/$", "roboemu.v1.Emulators/GetModel",
       &HttpApi::GetModel},
      {"GET", "/api/models/$/render", "roboemu.v1.Emulators/Query",
       &HttpApi::Render},
      {"GET", "/api/models/$/rollout", "roboemu.v1.Simulator/Rollout",
       &HttpApi::Rollout},
      {"GET", "/api/status", "roboemu.v1.Trainer/ServerStatus",
       &HttpApi::Status},
  };
  for (const Route& route : routes) {
    std::string pattern = route.pattern;
    if (const size_t at = pattern.find('$'); at != std::string::npos) {
      pattern.replace(at, 1, kId);
    }
    const std::string method = route.method;
    const Handler handler = route.handler;
    auto serve = [this, method, handler](const httplib::Request& request,
                                         httplib::Response& response) {
      const absl::Status allowed = Authorize(request, method);
      const HttpReply reply = allowed.ok()
                                  ? (api_->*handler)(ToHttpRequest(request))
                                  : ErrorReply(allowed);
      LogFailure(request, reply);
      Send(reply, response);
    };
    if (absl::string_view(route.verb) == "GET") {
      http_->Get(pattern, serve);
    } else {
      http_->Post(pattern, serve);
    }
  }
  http_->Get(
      absl::StrCat("/api/jobs/", kId, "/events"),
      [this](const httplib::Request& request, httplib::Response& response) {
        StreamEvents(request, response);
      });
  if (metrics_) {
    http_->Get("/metrics", [this](const httplib::Request& request,
                                  httplib::Response& response) {
      const absl::Status allowed = Authorize(request, kMetricsMethod);
      HttpReply reply;
      if (allowed.ok()) {
        reply.content_type = "text/plain; version=0.0.4; charset=utf-8";
        reply.body = metrics_();
      } else {
        reply = ErrorReply(allowed);
      }
      LogFailure(request, reply);
      Send(reply, response);
    });
  }
  // The pages hold no data (it all comes from the API), so they need no
  // token: the page is where one is entered.
  for (const WebAsset& asset : WebAssets()) {
    const std::string path = asset.path;
    auto serve = [&asset](const httplib::Request&,
                          httplib::Response& response) {
      response.set_header("X-Content-Type-Options", "nosniff");
      response.set_header("Content-Security-Policy",
                          "default-src 'self'; style-src 'self' "
                          "'unsafe-inline'; img-src 'self' data:");
      response.set_content(reinterpret_cast<const char*>(asset.data),
                           asset.size, asset.content_type);
    };
    http_->Get(path, serve);
    if (path == "/index.html") http_->Get("/", serve);
  }
}

void HttpServer::StreamEvents(const httplib::Request& request,
                              httplib::Response& response) {
  const std::string id = request.matches[1].str();
  absl::Status status = Authorize(request, "roboemu.v1.Trainer/WatchJob");
  int64_t from_cycle = 0;
  if (status.ok() && request.has_param("from_cycle") &&
      (!absl::SimpleAtoi(request.get_param_value("from_cycle"), &from_cycle) ||
       from_cycle < 0)) {
    status = absl::InvalidArgumentError(
        absl::StrCat("from_cycle: must be an integer >= 0, got \"",
                     request.get_param_value("from_cycle"), "\""));
  }
  if (status.ok()) status = manager_->Get(id).status();
  if (!status.ok()) {
    const HttpReply reply = ErrorReply(status);
    LogFailure(request, reply);
    Send(reply, response);
    return;
  }
  auto follower = std::make_shared<CurveFollower>(
      manager_, id, from_cycle, /*batch=*/256, options_.watch_poll);
  auto last_write = std::make_shared<absl::Time>(absl::Now());
  response.set_header("Cache-Control", "no-cache");
  response.set_chunked_content_provider(
      "text/event-stream",
      [this, follower, last_write](size_t, httplib::DataSink& sink) {
        auto write = [&](const std::string& text) {
          *last_write = absl::Now();
          return sink.write(text.data(), text.size());
        };
        absl::StatusOr<CurveFollower::Batch> batch = follower->Next();
        if (!batch.ok()) {
          write(Event("error", ErrorReply(batch.status()).body));
          sink.done();
          return true;
        }
        for (const CycleReport& point : batch->points) {
          v1::CurvePoint proto;
          api::CurvePointToProto(point, &proto);
          absl::StatusOr<std::string> json = ToJson(proto);
          if (!json.ok() || !write(Event("", *json))) return false;
        }
        if (batch->final_job.has_value()) {
          absl::StatusOr<v1::Job> job = JobToProto(*batch->final_job);
          absl::StatusOr<std::string> json =
              job.ok() ? ToJson(*job) : job.status();
          write(json.ok() ? Event("final", *json)
                          : Event("error", ErrorReply(json.status()).body));
          sink.done();
          return true;
        }
        if (stopping_.load()) {
          sink.done();
          return true;
        }
        if (absl::Now() - *last_write >= options_.keepalive) {
          return write(": keep-alive\n\n");
        }
        return true;
      });
}

}  // namespace roboemu::server
