#include "server/simulator_service.h"

#include <string>
#include <vector>

#include "absl/strings/str_cat.h"
#include "api/grpc_status.h"
#include "api/world_conversions.h"
#include "core/base/status_macros.h"
#include "core/world/dynamics.h"
#include "core/world/sensors.h"
#include "core/world/vehicle.h"
#include "server/controller_queries.h"

namespace roboemu::server {
namespace {

v1::Face FaceToProto(Face face) {
  switch (face) {
    case Face::kRight:
      return v1::FACE_RIGHT;
    case Face::kLeft:
      return v1::FACE_LEFT;
    case Face::kFront:
      return v1::FACE_FRONT;
    case Face::kRear:
      return v1::FACE_REAR;
  }
  return v1::FACE_UNSPECIFIED;
}

absl::Status CheckBatch(int size, absl::string_view path) {
  if (size > SimulatorServiceImpl::kMaxBatch) {
    return absl::InvalidArgumentError(absl::StrCat(
        path, ": at most ", SimulatorServiceImpl::kMaxBatch, ", got ", size));
  }
  return absl::OkStatus();
}

absl::StatusOr<std::vector<Pose>> Obstacles(
    const google::protobuf::RepeatedPtrField<v1::Pose>& poses,
    absl::string_view path) {
  if (poses.size() > SimulatorServiceImpl::kMaxObstacles) {
    return absl::InvalidArgumentError(
        absl::StrCat(path, ": at most ", SimulatorServiceImpl::kMaxObstacles,
                     ", got ", poses.size()));
  }
  std::vector<Pose> out;
  for (int i = 0; i < poses.size(); ++i) {
    ASSIGN_OR_RETURN(
        Pose pose,
        api::PoseFromProto(poses.Get(i), absl::StrCat(path, "[", i, "]")));
    out.push_back(pose);
  }
  return out;
}

// The request's `vehicle`: docs/model.md §2's defaults with its set fields.
template <typename Request>
absl::StatusOr<VehicleGeometry> RequestVehicle(const Request& request) {
  return api::VehicleFromProto(request.vehicle(), VehicleGeometry(), "vehicle");
}

}  // namespace

grpc::Status SimulatorServiceImpl::DescribeVehicle(
    grpc::ServerContext*, const v1::DescribeVehicleRequest* request,
    v1::DescribeVehicleResponse* response) {
  absl::Status status = [&]() -> absl::Status {
    ASSIGN_OR_RETURN(VehicleGeometry vehicle, RequestVehicle(*request));
    api::VehicleToProto(vehicle, response->mutable_vehicle());
    const std::vector<Sensor> sensors = SensorLayout(vehicle);
    for (size_t i = 0; i < sensors.size(); ++i) {
      v1::Sensor* sensor = response->add_sensors();
      sensor->set_index(static_cast<int>(i));
      sensor->set_face(FaceToProto(sensors[i].face));
      sensor->set_index_on_face(sensors[i].index_on_face);
      sensor->mutable_position()->set_x(sensors[i].position.x);
      sensor->mutable_position()->set_y(sensors[i].position.y);
      sensor->mutable_direction()->set_x(sensors[i].direction.x);
      sensor->mutable_direction()->set_y(sensors[i].direction.y);
    }
    return absl::OkStatus();
  }();
  return api::ToGrpcStatus(status);
}

grpc::Status SimulatorServiceImpl::SimulateSensors(
    grpc::ServerContext*, const v1::SimulateSensorsRequest* request,
    v1::SimulateSensorsResponse* response) {
  absl::Status status = [&]() -> absl::Status {
    RETURN_IF_ERROR(CheckBatch(request->scenes_size(), "scenes"));
    ASSIGN_OR_RETURN(VehicleGeometry vehicle, RequestVehicle(*request));
    ASSIGN_OR_RETURN(
        Environment environment,
        api::EnvironmentFromProto(request->environment(), "environment"));
    ASSIGN_OR_RETURN(SensorModel model,
                     SensorModel::Create(vehicle, environment));
    std::vector<double> readings(model.num_sensors());
    for (int s = 0; s < request->scenes_size(); ++s) {
      const v1::Scene& scene = request->scenes(s);
      const std::string path = absl::StrCat("scenes[", s, "]");
      ASSIGN_OR_RETURN(Pose pose,
                       api::PoseFromProto(scene.pose(), path + ".pose"));
      ASSIGN_OR_RETURN(std::vector<Pose> obstacles,
                       Obstacles(scene.obstacles(), path + ".obstacles"));
      model.ComputeReadings(pose, obstacles, absl::MakeSpan(readings));
      v1::Row* row = response->add_readings();
      for (double r : readings) row->add_values(r);
    }
    return absl::OkStatus();
  }();
  return api::ToGrpcStatus(status);
}

grpc::Status SimulatorServiceImpl::SimulateDynamics(
    grpc::ServerContext*, const v1::SimulateDynamicsRequest* request,
    v1::SimulateDynamicsResponse* response) {
  absl::Status status = [&]() -> absl::Status {
    RETURN_IF_ERROR(CheckBatch(request->controls_size(), "controls"));
    ASSIGN_OR_RETURN(DynamicsOptions dynamics,
                     api::DynamicsFromProto(request->dynamics(),
                                            DynamicsOptions(), "dynamics"));
    for (int i = 0; i < request->controls_size(); ++i) {
      ASSIGN_OR_RETURN(Control control, api::ControlFromProto(
                                            request->controls(i), dynamics,
                                            absl::StrCat("controls[", i, "]")));
      const Movement movement = ComputeMovement(dynamics, control);
      v1::Movement* out = response->add_movements();
      out->set_forward(movement.forward);
      out->set_left(movement.left);
      out->set_dtheta(movement.dtheta);
    }
    return absl::OkStatus();
  }();
  return api::ToGrpcStatus(status);
}

grpc::Status SimulatorServiceImpl::Rollout(grpc::ServerContext*,
                                           const v1::RolloutRequest* request,
                                           v1::RolloutResponse* response) {
  absl::Status status = [&]() -> absl::Status {
    if (!request->controller_model_id().empty()) {
      if (models_ == nullptr) {
        return absl::UnimplementedError("controller rollouts: no models");
      }
      return RolloutController(*models_, *request, response);
    }
    RETURN_IF_ERROR(CheckBatch(request->controls_size(), "controls"));
    ASSIGN_OR_RETURN(VehicleGeometry vehicle, RequestVehicle(*request));
    DynamicsOptions base;
    base.vehicle_width = vehicle.width;
    ASSIGN_OR_RETURN(
        DynamicsOptions dynamics,
        api::DynamicsFromProto(request->dynamics(), base, "dynamics"));
    ASSIGN_OR_RETURN(Pose start, api::PoseFromProto(request->start(), "start"));
    std::vector<Control> controls;
    for (int i = 0; i < request->controls_size(); ++i) {
      ASSIGN_OR_RETURN(Control control, api::ControlFromProto(
                                            request->controls(i), dynamics,
                                            absl::StrCat("controls[", i, "]")));
      controls.push_back(control);
    }
    ASSIGN_OR_RETURN(std::vector<Pose> obstacles,
                     Obstacles(request->obstacles(), "obstacles"));
    const std::vector<Pose> poses = roboemu::Rollout(dynamics, start, controls);
    for (const Pose& pose : poses)
      api::PoseToProto(pose, response->add_poses());
    if (request->has_environment()) {
      ASSIGN_OR_RETURN(
          Environment environment,
          api::EnvironmentFromProto(request->environment(), "environment"));
      ASSIGN_OR_RETURN(SensorModel model,
                       SensorModel::Create(vehicle, environment));
      std::vector<double> readings(model.num_sensors());
      for (const Pose& pose : poses) {
        model.ComputeReadings(pose, obstacles, absl::MakeSpan(readings));
        v1::Row* row = response->add_readings();
        for (double r : readings) row->add_values(r);
      }
    }
    return absl::OkStatus();
  }();
  return api::ToGrpcStatus(status);
}

}  // namespace roboemu::server
