#include "server/http_api.h"

#include <google/protobuf/util/json_util.h>
#include <grpcpp/server_context.h>

#include <cmath>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "absl/strings/ascii.h"
#include "absl/strings/match.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"
#include "api/grpc_status.h"
#include "api/json_text.h"
#include "api/training_conversions.h"
#include "core/base/status_macros.h"
#include "server/scene_svg.h"

namespace roboemu::server {
namespace {

// Returns the reply of a finished call: `response` as JSON, or the error.
HttpReply JsonReply(const grpc::Status& status,
                    const google::protobuf::Message& response) {
  if (!status.ok()) return ErrorReply(api::FromGrpcStatus(status));
  absl::StatusOr<std::string> json = ToJson(response);
  if (!json.ok()) return ErrorReply(json.status());
  HttpReply reply;
  reply.body = *std::move(json);
  return reply;
}

// Runs one unary method of a service the way a gRPC call would, on a
// context of its own (the implementations read nothing from it).
template <typename Request, typename Response, typename Service>
HttpReply Call(Service* service,
               grpc::Status (Service::*method)(grpc::ServerContext*,
                                               const Request*, Response*),
               const Request& request) {
  grpc::ServerContext context;
  Response response;
  const grpc::Status status = (service->*method)(&context, &request, &response);
  return JsonReply(status, response);
}

const std::string* Find(const HttpRequest& request, absl::string_view name) {
  const auto it = request.query.find(name);
  return it == request.query.end() ? nullptr : &it->second;
}

absl::StatusOr<int64_t> IntParam(const HttpRequest& request,
                                 absl::string_view name, int64_t fallback) {
  const std::string* text = Find(request, name);
  if (text == nullptr || text->empty()) return fallback;
  int64_t value = 0;
  if (!absl::SimpleAtoi(*text, &value)) {
    return absl::InvalidArgumentError(
        absl::StrCat(name, ": must be an integer, got \"", *text, "\""));
  }
  return value;
}

absl::StatusOr<double> DoubleParam(const HttpRequest& request,
                                   absl::string_view name, double fallback) {
  const std::string* text = Find(request, name);
  if (text == nullptr || text->empty()) return fallback;
  double value = 0;
  if (!absl::SimpleAtod(*text, &value) || !std::isfinite(value)) {
    return absl::InvalidArgumentError(
        absl::StrCat(name, ": must be a finite number, got \"", *text, "\""));
  }
  return value;
}

double Middle(const Range& range) { return 0.5 * (range.lo + range.hi); }

// Parses "x,y,theta;x,y,theta;..."; without the parameter every obstacle
// stands in the middle of its pose region.
absl::StatusOr<std::vector<Pose>> ObstaclesParam(const HttpRequest& request,
                                                 const EmulatorSpec& spec) {
  const std::string* text = Find(request, "obstacles");
  if (text == nullptr || text->empty()) {
    return std::vector<Pose>(
        spec.num_obstacles,
        Pose{Middle(spec.obstacle_x), Middle(spec.obstacle_y),
             Middle(spec.obstacle_theta)});
  }
  std::vector<Pose> poses;
  for (absl::string_view item : absl::StrSplit(*text, ';')) {
    std::vector<absl::string_view> parts = absl::StrSplit(item, ',');
    double v[3];
    bool ok = parts.size() == 3;
    for (int i = 0; ok && i < 3; ++i) {
      ok = absl::SimpleAtod(absl::StripAsciiWhitespace(parts[i]), &v[i]) &&
           std::isfinite(v[i]);
    }
    if (!ok) {
      return absl::InvalidArgumentError(absl::StrCat(
          "obstacles: each must be x,y,theta (finite numbers), got \"", item,
          "\""));
    }
    poses.push_back(Pose{v[0], v[1], v[2]});
  }
  return poses;
}

// The JSON name or the enum name of a job state ("RUNNING",
// "JOB_STATE_RUNNING"); unset for an empty parameter.
absl::StatusOr<v1::JobState> StateParam(const HttpRequest& request) {
  const std::string* text = Find(request, "state");
  if (text == nullptr || text->empty()) return v1::JOB_STATE_UNSPECIFIED;
  v1::JobState state;
  const std::string name = absl::AsciiStrToUpper(*text);
  if (v1::JobState_Parse(name, &state) ||
      v1::JobState_Parse(absl::StrCat("JOB_STATE_", name), &state)) {
    return state;
  }
  return absl::InvalidArgumentError(
      absl::StrCat("state: unknown job state \"", *text, "\""));
}

absl::Status RequireArg(const HttpRequest& request, absl::string_view name) {
  if (request.args.empty() || request.args[0].empty()) {
    return absl::InvalidArgumentError(
        absl::StrCat(name, ": must not be empty"));
  }
  return absl::OkStatus();
}

// Sets page_size and page_token of a List request from the query; the
// service checks their values.
template <typename ListRequest>
absl::Status SetPage(const HttpRequest& request, ListRequest* list) {
  ASSIGN_OR_RETURN(const int64_t page_size, IntParam(request, "page_size", 0));
  list->set_page_size(
      static_cast<int32_t>(std::clamp<int64_t>(page_size, -1, 1 << 30)));
  if (const std::string* token = Find(request, "page_token")) {
    list->set_page_token(*token);
  }
  return absl::OkStatus();
}

HttpReply ReplyOr(const absl::StatusOr<HttpReply>& reply) {
  return reply.ok() ? *reply : ErrorReply(reply.status());
}

}  // namespace

int HttpStatusFor(absl::StatusCode code) {
  switch (code) {
    case absl::StatusCode::kOk:
      return 200;
    case absl::StatusCode::kInvalidArgument:
    case absl::StatusCode::kFailedPrecondition:
    case absl::StatusCode::kOutOfRange:
      return 400;
    case absl::StatusCode::kUnauthenticated:
      return 401;
    case absl::StatusCode::kPermissionDenied:
      return 403;
    case absl::StatusCode::kNotFound:
      return 404;
    case absl::StatusCode::kAlreadyExists:
    case absl::StatusCode::kAborted:
      return 409;
    case absl::StatusCode::kResourceExhausted:
      return 429;
    case absl::StatusCode::kCancelled:
      return 499;
    case absl::StatusCode::kUnimplemented:
      return 501;
    case absl::StatusCode::kUnavailable:
      return 503;
    case absl::StatusCode::kDeadlineExceeded:
      return 504;
    default:
      return 500;
  }
}

HttpReply ErrorReply(const absl::Status& status) {
  HttpReply reply;
  reply.status = HttpStatusFor(status.code());
  reply.body = absl::StrCat(
      "{\"error\": {\"code\": ", reply.status, ", \"status\": \"",
      absl::StatusCodeToString(status.code()),
      "\", \"message\": ", api::JsonString(status.message()), "}}");
  return reply;
}

absl::StatusOr<std::string> ToJson(const google::protobuf::Message& message) {
  google::protobuf::util::JsonPrintOptions options;
  options.preserve_proto_field_names = true;
  options.always_print_primitive_fields = true;
  std::string json;
  const auto status =
      google::protobuf::util::MessageToJsonString(message, &json, options);
  if (!status.ok()) {
    return absl::InternalError(absl::StrCat(
        "json: cannot print ", message.GetTypeName(), ": ", status.ToString()));
  }
  return json;
}

HttpReply HttpApi::ListJobs(const HttpRequest& request) {
  return ReplyOr([&]() -> absl::StatusOr<HttpReply> {
    v1::ListJobsRequest list;
    ASSIGN_OR_RETURN(const v1::JobState state, StateParam(request));
    list.set_state(state);
    RETURN_IF_ERROR(SetPage(request, &list));
    return Call(trainer_, &TrainerServiceImpl::ListJobs, list);
  }());
}

HttpReply HttpApi::StartJob(const HttpRequest& request) {
  v1::StartJobRequest start;
  google::protobuf::util::JsonParseOptions options;
  const auto status = google::protobuf::util::JsonStringToMessage(
      request.body, &start, options);
  if (!status.ok()) {
    return ErrorReply(absl::InvalidArgumentError(absl::StrCat(
        "body: not a StartJobRequest in JSON: ", status.ToString())));
  }
  return Call(trainer_, &TrainerServiceImpl::StartJob, start);
}

HttpReply HttpApi::GetJob(const HttpRequest& request) {
  v1::GetJobRequest get;
  if (!request.args.empty()) get.set_job_id(request.args[0]);
  return Call(trainer_, &TrainerServiceImpl::GetJob, get);
}

HttpReply HttpApi::Curve(const HttpRequest& request) {
  return ReplyOr([&]() -> absl::StatusOr<HttpReply> {
    RETURN_IF_ERROR(RequireArg(request, "job_id"));
    const std::string& id = request.args[0];
    ASSIGN_OR_RETURN(const int64_t from_cycle,
                     IntParam(request, "from_cycle", 0));
    ASSIGN_OR_RETURN(const int64_t limit,
                     IntParam(request, "limit", kDefaultCurveLimit));
    if (from_cycle < 0) {
      return absl::InvalidArgumentError(
          absl::StrCat("from_cycle: must be >= 0, got ", from_cycle));
    }
    if (limit < 1 || limit > kMaxCurveLimit) {
      return absl::InvalidArgumentError(absl::StrCat(
          "limit: must be in [1, ", kMaxCurveLimit, "], got ", limit));
    }
    RETURN_IF_ERROR(manager_->Get(id).status());
    ASSIGN_OR_RETURN(std::vector<CycleReport> points,
                     manager_->ReadCurve(id, from_cycle, limit));
    HttpReply reply;
    reply.body = "{\"points\": [";
    for (size_t i = 0; i < points.size(); ++i) {
      v1::CurvePoint point;
      api::CurvePointToProto(points[i], &point);
      ASSIGN_OR_RETURN(std::string json, ToJson(point));
      absl::StrAppend(&reply.body, i == 0 ? "" : ", ", json);
    }
    const int64_t next = points.empty() ? from_cycle : points.back().cycle + 1;
    absl::StrAppend(&reply.body, "], \"next_from_cycle\": \"", next, "\"}");
    return reply;
  }());
}

HttpReply HttpApi::StopJob(const HttpRequest& request) {
  v1::StopJobRequest stop;
  if (!request.args.empty()) stop.set_job_id(request.args[0]);
  return Call(trainer_, &TrainerServiceImpl::StopJob, stop);
}

HttpReply HttpApi::ListModels(const HttpRequest& request) {
  return ReplyOr([&]() -> absl::StatusOr<HttpReply> {
    v1::ListModelsRequest list;
    RETURN_IF_ERROR(SetPage(request, &list));
    return Call(emulators_, &EmulatorsServiceImpl::ListModels, list);
  }());
}

HttpReply HttpApi::GetModel(const HttpRequest& request) {
  v1::GetModelRequest get;
  if (!request.args.empty()) get.set_model_id(request.args[0]);
  return Call(emulators_, &EmulatorsServiceImpl::GetModel, get);
}

HttpReply HttpApi::Rollout(const HttpRequest& request) {
  return ReplyOr([&]() -> absl::StatusOr<HttpReply> {
    RETURN_IF_ERROR(RequireArg(request, "model_id"));
    v1::RolloutRequest rollout;
    rollout.set_controller_model_id(request.args[0]);
    if (const std::string* task = Find(request, "task")) {
      rollout.set_task(*task);
    }
    // Out-of-range values reach the service, which names the field.
    ASSIGN_OR_RETURN(const int64_t scenes, IntParam(request, "scenes", 6));
    ASSIGN_OR_RETURN(const int64_t seed, IntParam(request, "seed", 1));
    ASSIGN_OR_RETURN(const int64_t steps, IntParam(request, "task_steps", 0));
    rollout.set_scenes(static_cast<int32_t>(
        std::clamp<int64_t>(scenes, -1, SimulatorServiceImpl::kMaxBatch + 1)));
    if (seed < 0) {
      return absl::InvalidArgumentError(
          absl::StrCat("seed: must be >= 0, got ", seed));
    }
    rollout.set_seed(static_cast<uint64_t>(seed));
    rollout.set_task_steps(
        static_cast<int32_t>(std::clamp<int64_t>(steps, -1, int64_t{1} << 30)));
    return Call(simulator_, &SimulatorServiceImpl::Rollout, rollout);
  }());
}

HttpReply HttpApi::Render(const HttpRequest& request) {
  return ReplyOr([&]() -> absl::StatusOr<HttpReply> {
    RETURN_IF_ERROR(RequireArg(request, "model_id"));
    const std::string& id = request.args[0];
    ASSIGN_OR_RETURN(std::shared_ptr<const TrainedEmulator> emulator,
                     registry_->Get(id));
    const EmulatorSpec& spec = emulator->spec();
    if (spec.kind != EmulatorKind::kSensors) {
      return absl::FailedPreconditionError(absl::StrCat(
          "model_id: ", id, " emulates dynamics; a scene needs sensors"));
    }
    Pose pose;
    ASSIGN_OR_RETURN(pose.x, DoubleParam(request, "x", Middle(spec.x)));
    ASSIGN_OR_RETURN(pose.y, DoubleParam(request, "y", Middle(spec.y)));
    ASSIGN_OR_RETURN(pose.theta,
                     DoubleParam(request, "theta", Middle(spec.theta)));
    ASSIGN_OR_RETURN(std::vector<Pose> obstacles,
                     ObstaclesParam(request, spec));
    // The network's readings come through the Query method, as a client's.
    v1::QueryRequest query;
    query.set_model_id(id);
    v1::Row* row = query.add_inputs();
    std::vector<Pose> scene{pose};
    scene.insert(scene.end(), obstacles.begin(), obstacles.end());
    for (const Pose& p : scene) {
      row->add_values(p.x);
      row->add_values(p.y);
      row->add_values(p.theta);
    }
    grpc::ServerContext context;
    v1::QueryResponse answer;
    RETURN_IF_ERROR(
        api::FromGrpcStatus(emulators_->Query(&context, &query, &answer)));
    if (answer.outputs_size() != 1) {
      return absl::InternalError("query: expected one output row");
    }
    const auto& values = answer.outputs(0).values();
    ASSIGN_OR_RETURN(
        std::string svg,
        RenderSceneSvg(spec, pose, obstacles,
                       absl::MakeConstSpan(values.data(), values.size())));
    HttpReply reply;
    reply.content_type = "image/svg+xml";
    reply.body = std::move(svg);
    return reply;
  }());
}

HttpReply HttpApi::Status(const HttpRequest&) {
  return Call(trainer_, &TrainerServiceImpl::ServerStatus,
              v1::ServerStatusRequest());
}

}  // namespace roboemu::server
