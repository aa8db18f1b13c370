#include "client/local_evaluation.h"

#include <cmath>
#include <memory>
#include <vector>

#include "absl/strings/str_format.h"
#include "client/job_runner.h"
#include "core/base/random.h"
#include "core/base/status_macros.h"
#include "core/emulator/patterns.h"
#include "core/emulator/trained_emulator.h"

namespace roboemu::client {
namespace {

// The emulator's physical outputs (num_outputs x P) at physical inputs
// (num_inputs x P).
absl::StatusOr<MatrixXd> Predict(const TrainedEmulator& emulator,
                                 const MatrixXd& inputs) {
  const MatrixXd rows = inputs.transpose();
  MatrixXd outputs;
  RETURN_IF_ERROR(emulator.Query(rows, &outputs, nullptr));
  return MatrixXd(outputs.transpose());
}

double RmsPct(const MatrixXd& scaled_error) {
  return 100 * std::sqrt(scaled_error.squaredNorm() /
                         static_cast<double>(scaled_error.size()));
}

}  // namespace

absl::StatusOr<LocalEvaluation> EvaluateLocally(
    absl::string_view serialized, const LocalEvaluationOptions& options) {
  if (options.test_patterns < 1 || options.draws < 1 || options.draw_size < 1) {
    return absl::InvalidArgumentError(absl::StrFormat(
        "local evaluation: test_patterns, draws and draw_size must be >= 1, "
        "got %d, %d, %d",
        options.test_patterns, options.draws, options.draw_size));
  }
  ASSIGN_OR_RETURN(std::shared_ptr<const TrainedEmulator> emulator,
                   TrainedEmulator::Parse(serialized));
  ASSIGN_OR_RETURN(std::unique_ptr<EmulatorPatternSource> source,
                   EmulatorPatternSource::Create(emulator->spec()));
  const LinearScaling& scaling = source->output_scaling();
  LocalEvaluation result;

  Rng rng(options.seed);
  MatrixXd inputs, targets;
  source->DrawPhysical(options.test_patterns, rng, &inputs, &targets);
  ASSIGN_OR_RETURN(MatrixXd outputs, Predict(*emulator, inputs));
  result.test_rms_pct =
      RmsPct(scaling.ToScaled(targets) - scaling.ToScaled(outputs));
  ASSIGN_OR_RETURN(
      result.breakdown,
      ComputeErrorBreakdown(emulator->spec(), inputs, targets, outputs));

  // The seed's protocol, repeated: independent small draws from the same
  // stream (which has moved past the large set).
  source->DrawPhysical(options.draws * options.draw_size, rng, &inputs,
                       &targets);
  ASSIGN_OR_RETURN(outputs, Predict(*emulator, inputs));
  const MatrixXd error = scaling.ToScaled(targets) - scaling.ToScaled(outputs);
  std::vector<double> draws;
  for (int d = 0; d < options.draws; ++d) {
    draws.push_back(RmsPct(error.middleCols(
        static_cast<Eigen::Index>(d) * options.draw_size, options.draw_size)));
  }
  result.draw_median = Quantile(draws, 0.5);
  result.draw_p10 = Quantile(draws, 0.1);
  result.draw_p90 = Quantile(draws, 0.9);
  return result;
}

}  // namespace roboemu::client
