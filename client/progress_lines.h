// The one-line texts the server-backed subcommands print about jobs: a
// curve point as it arrives and a job's summary.
#ifndef ROBOEMU_CLIENT_PROGRESS_LINES_H_
#define ROBOEMU_CLIENT_PROGRESS_LINES_H_

#include <string>

#include "absl/strings/string_view.h"
#include "roboemu/v1/trainer.pb.h"

namespace roboemu::client {

// "%.4g" of an rms_pct followed by `unit`; "-" when it is not finite (no
// test set, no cycle yet).
std::string Pct(double value, absl::string_view unit = "");

// "cycle   N  train X%  test Y%  lr H/O  Ts" (+ "  noise", "  reversed").
std::string ProgressLine(const v1::CurvePoint& point);

// "job ID STATE: N cycles, train X%, test Y%, Ts, stop REASON[, model M]
// [, error: E]".
std::string JobSummary(const v1::Job& job);

}  // namespace roboemu::client

#endif  // ROBOEMU_CLIENT_PROGRESS_LINES_H_
