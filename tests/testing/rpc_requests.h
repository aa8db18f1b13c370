// Requests the in-process server tests send again and again.
#ifndef ROBOEMU_TESTS_TESTING_RPC_REQUESTS_H_
#define ROBOEMU_TESTS_TESTING_RPC_REQUESTS_H_

#include <cstdint>
#include <string>

#include "roboemu/v1/emulators.pb.h"
#include "roboemu/v1/trainer.pb.h"

namespace roboemu::testing {

// A small en1v4 job named "small": 4 hidden units, 40 training and 40 test
// patterns, `cycles` cycles with seed `seed`, a curve point every cycle
// (every 1000 beyond 100000 cycles, so that a "forever" job fits the
// server's default max_curve_points_per_job).
v1::StartJobRequest SmallJob(int64_t cycles, uint64_t seed = 1);

// A small dyn1v1 job: 4 hidden units, 40 training and 40 test patterns,
// `cycles` cycles.
v1::StartJobRequest SmallDynamicsJob(int64_t cycles);

// A small controller job named "small controller" for `task` through the
// models `sensors` and `dynamics` ("analytical" or model ids): a 4-unit
// one-layer controller, `steps` Adam steps of rollouts of K = 10 on 2
// scenes, a task of 30 steps, 4 validation scenes, a point every step,
// seed 1.
v1::StartJobRequest SmallControllerJob(
    int steps, const std::string& sensors = "analytical",
    const std::string& dynamics = "analytical",
    const std::string& task = "follow_wall");

// A Query of `model_id` with `rows` rows of `width` inputs, the value of
// row r, column c being 0.5 + 0.25 r + 0.1 c.
v1::QueryRequest QueryRows(const std::string& model_id, int rows, int width);
// The same query in the packed layout (packed and row_count).
v1::QueryRequest PackedQuery(const std::string& model_id, int rows, int width);

// A request whose job_id (or model_id) is `id`: GetJobRequest,
// StopJobRequest, DeleteModelRequest, ...
template <typename Request>
Request WithJobId(const std::string& id) {
  Request request;
  request.set_job_id(id);
  return request;
}
template <typename Request>
Request WithModelId(const std::string& id) {
  Request request;
  request.set_model_id(id);
  return request;
}

}  // namespace roboemu::testing

#endif  // ROBOEMU_TESTS_TESTING_RPC_REQUESTS_H_
