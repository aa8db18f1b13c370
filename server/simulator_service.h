// The Simulator gRPC service: the analytical models of core/, stateless.
#ifndef ROBOEMU_SERVER_SIMULATOR_SERVICE_H_
#define ROBOEMU_SERVER_SIMULATOR_SERVICE_H_

#include "roboemu/v1/simulator.grpc.pb.h"
#include "server/model_registry.h"

namespace roboemu::server {

// Thread-safe (holds nothing).
class SimulatorServiceImpl final : public v1::Simulator::Service {
 public:
  // Scenes, controls or steps per request.
  static constexpr int kMaxBatch = 100000;
  // Obstructing vehicles per scene.
  static constexpr int kMaxObstacles = 64;

  // `models` (not owned, may be null: no controller rollouts) holds the
  // controllers Rollout's controller_model_id names.
  explicit SimulatorServiceImpl(ModelRegistry* models = nullptr)
      : models_(models) {}

  grpc::Status DescribeVehicle(grpc::ServerContext* context,
                               const v1::DescribeVehicleRequest* request,
                               v1::DescribeVehicleResponse* response) override;
  grpc::Status SimulateSensors(grpc::ServerContext* context,
                               const v1::SimulateSensorsRequest* request,
                               v1::SimulateSensorsResponse* response) override;
  grpc::Status SimulateDynamics(
      grpc::ServerContext* context, const v1::SimulateDynamicsRequest* request,
      v1::SimulateDynamicsResponse* response) override;
  grpc::Status Rollout(grpc::ServerContext* context,
                       const v1::RolloutRequest* request,
                       v1::RolloutResponse* response) override;

 private:
  ModelRegistry* const models_;  // Not owned; may be null.
};

}  // namespace roboemu::server

#endif  // ROBOEMU_SERVER_SIMULATOR_SERVICE_H_
