// The dashboard's JSON API: each handler builds the gRPC request from the
// HTTP one, calls the same service implementation a gRPC call reaches, and
// answers with protobuf's JSON mapping (proto field names, every field).
#ifndef ROBOEMU_SERVER_HTTP_API_H_
#define ROBOEMU_SERVER_HTTP_API_H_

#include <google/protobuf/message.h>

#include <string>
#include <vector>

#include "absl/container/flat_hash_map.h"
#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "server/emulators_service.h"
#include "server/job_manager.h"
#include "server/model_registry.h"
#include "server/simulator_service.h"
#include "server/trainer_service.h"

namespace roboemu::server {

// What a handler sees of an HTTP request.
struct HttpRequest {
  // The path's captures, in order ("/api/jobs/{id}/stop": {id}).
  std::vector<std::string> args;
  // Query parameters (the last value of a repeated one).
  absl::flat_hash_map<std::string, std::string> query;
  std::string body;
};

// What it answers.
struct HttpReply {
  int status = 200;
  std::string content_type = "application/json";
  std::string body;
};

// Returns the HTTP status for a canonical code (NotFound: 404, ...).
int HttpStatusFor(absl::StatusCode code);
// Returns an error reply: the code's HTTP status and the JSON body
// {"error": {"code": 403, "status": "PERMISSION_DENIED", "message": "..."}}.
HttpReply ErrorReply(const absl::Status& status);
// Returns `message` in protobuf's JSON mapping with proto field names and
// every field printed; Internal if it cannot be printed.
absl::StatusOr<std::string> ToJson(const google::protobuf::Message& message);

// Stateless apart from the services it calls; thread-safe.
class HttpApi {
 public:
  // Points kept per GET .../curve answer, by default and at most.
  static constexpr int kDefaultCurveLimit = 1000;
  static constexpr int kMaxCurveLimit = 10000;

  // None owned; all must outlive the API.
  HttpApi(TrainerServiceImpl* trainer, EmulatorsServiceImpl* emulators,
          SimulatorServiceImpl* simulator, JobManager* manager,
          ModelRegistry* registry)
      : trainer_(trainer),
        emulators_(emulators),
        simulator_(simulator),
        manager_(manager),
        registry_(registry) {}

  // GET /api/jobs?state=RUNNING&page_size=N&page_token=T
  HttpReply ListJobs(const HttpRequest& request);
  // POST /api/jobs with a StartJobRequest as JSON.
  HttpReply StartJob(const HttpRequest& request);
  // GET /api/jobs/{id}
  HttpReply GetJob(const HttpRequest& request);
  // GET /api/jobs/{id}/curve?from_cycle=N&limit=L: {"points": [CurvePoint,
  // ...], "next_from_cycle": "M"}, the stored points with cycle >= N.
  HttpReply Curve(const HttpRequest& request);
  // POST /api/jobs/{id}/stop
  HttpReply StopJob(const HttpRequest& request);
  // GET /api/models?page_size=N&page_token=T
  HttpReply ListModels(const HttpRequest& request);
  // GET /api/models/{id}
  HttpReply GetModel(const HttpRequest& request);
  // GET /api/models/{id}/render?x=..&y=..&theta=..&obstacles=x,y,t;...
  // An SVG of the exact beams against the network's (server/scene_svg.h);
  // a missing coordinate is the middle of the spec's range.
  HttpReply Render(const HttpRequest& request);
  // GET /api/models/{id}/rollout?task=T&scenes=N&seed=S&task_steps=K: the
  // controller's closed-loop rollouts on the analytical models
  // (Simulator.Rollout); defaults: its own task, 6 scenes, seed 1.
  HttpReply Rollout(const HttpRequest& request);
  // GET /api/status
  HttpReply Status(const HttpRequest& request);

 private:
  TrainerServiceImpl* const trainer_;      // Not owned.
  EmulatorsServiceImpl* const emulators_;  // Not owned.
  SimulatorServiceImpl* const simulator_;  // Not owned.
  JobManager* const manager_;              // Not owned.
  ModelRegistry* const registry_;          // Not owned.
};

}  // namespace roboemu::server

#endif  // ROBOEMU_SERVER_HTTP_API_H_
