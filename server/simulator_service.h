// The Simulator gRPC service: the analytical models of core/, stateless.
#ifndef ROBOEMU_SERVER_SIMULATOR_SERVICE_H_
#define ROBOEMU_SERVER_SIMULATOR_SERVICE_H_

#include "roboemu/v1/simulator.grpc.pb.h"

namespace roboemu::server {

// Thread-safe (holds nothing).
class SimulatorServiceImpl final : public v1::Simulator::Service {
 public:
  // Scenes, controls or steps per request.
  static constexpr int kMaxBatch = 100000;
  // Obstructing vehicles per scene.
  static constexpr int kMaxObstacles = 64;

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
};

}  // namespace roboemu::server

#endif  // ROBOEMU_SERVER_SIMULATOR_SERVICE_H_
