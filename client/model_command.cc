#include <string>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_join.h"
#include "api/names.h"
#include "client/command_error.h"
#include "client/id_commands.h"
#include "client/json_output.h"
#include "client/progress_lines.h"
#include "client/stubs.h"

namespace roboemu::client {
namespace {

std::string ModelText(const v1::Model& m) {
  std::string text = absl::StrCat(
      "id: ", m.id(), "\nname: ", m.display_name(), "\njob: ", m.job_id(),
      "\nkind: ", api::EmulatorKindName(m.kind()),
      "\nemulator: ", m.spec().name(), "\nenvironment: ", m.environment(),
      "\npreset: ", m.preset(), "\nshape: ", m.num_inputs(), "-",
      m.hidden_units(), "-", m.num_outputs(),
      "\ninputs: ", absl::StrJoin(m.input_names(), ","),
      "\ntrain_rms_pct: ", Pct(m.train_rms_pct()),
      "\ntest_rms_pct: ", Pct(m.test_rms_pct()), "\ncycles: ", m.cycles(),
      "\nwall_seconds: ", absl::StrFormat("%.3f", m.wall_seconds()),
      "\nper-output test rms_pct:");
  for (int i = 0; i < m.test_rms_pct_per_output_size(); ++i) {
    const std::string name =
        i < m.output_names_size() ? m.output_names(i) : absl::StrCat(i);
    absl::StrAppendFormat(&text, "\n  %-8s %s", name,
                          Pct(m.test_rms_pct_per_output(i)));
  }
  return text;
}

}  // namespace

void AddModelCommand(CLI::App* app, IdCommandOptions* options) {
  AddIdCommand(app, "model", "show a model (server)", "model id", options);
}

int RunModelCommand(const IdCommandOptions& options) {
  absl::StatusOr<Stubs> stubs = OpenStubs(options.flags);
  if (!stubs.ok()) return FailServer(options.flags.json, stubs.status());
  const absl::StatusOr<v1::Model> model =
      GetModel(options.flags, *stubs, options.id);
  if (!model.ok()) return FailServer(options.flags.json, model.status());
  return PrintReply(options.flags.json, *model, ModelText(*model));
}

}  // namespace roboemu::client
