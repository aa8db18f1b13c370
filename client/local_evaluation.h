// Evaluates an exported emulator on the client, away from the server's own
// test set: rms_pct (docs/model.md §7) on fresh patterns drawn with another
// seed, the seed's 10-pattern protocol as a distribution over many draws, and
// where the error sits (core/emulator/error_breakdown.h).
#ifndef ROBOEMU_CLIENT_LOCAL_EVALUATION_H_
#define ROBOEMU_CLIENT_LOCAL_EVALUATION_H_

#include <cstdint>
#include <string>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "core/emulator/error_breakdown.h"

namespace roboemu::client {

struct LocalEvaluationOptions {
  int test_patterns = 5000;  // the large fresh test set
  int draws = 1000;          // seed-protocol draws ...
  int draw_size = 10;        // ... of this many patterns each
  uint64_t seed = 1;         // of the fresh patterns (not the job's)
};

struct LocalEvaluation {
  double test_rms_pct = 0;  // on options.test_patterns patterns
  // rms_pct of the 10-pattern draws: median, 10th and 90th percentile.
  double draw_median = 0, draw_p10 = 0, draw_p90 = 0;
  ErrorBreakdown breakdown;  // on the large test set
};

// `serialized`: TrainedEmulator::Serialize text (the Emulators service's
// ExportModel). DataLoss / InvalidArgument for bad text or options.
absl::StatusOr<LocalEvaluation> EvaluateLocally(
    absl::string_view serialized, const LocalEvaluationOptions& options);

}  // namespace roboemu::client

#endif  // ROBOEMU_CLIENT_LOCAL_EVALUATION_H_
