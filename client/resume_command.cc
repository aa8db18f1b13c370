#include "absl/strings/str_cat.h"
#include "client/id_commands.h"
#include "client/progress_lines.h"

namespace roboemu::client {

void AddResumeCommand(CLI::App* app, IdCommandOptions* options) {
  AddIdCommand(app, "resume",
               "continue an INTERRUPTED job from its last checkpoint (server)",
               "job id", options);
}

int RunResumeCommand(const IdCommandOptions& options) {
  return CallJobAndPrint(options, &v1::Trainer::Stub::ResumeJob,
                         [](const v1::Job& job) {
                           return absl::StrCat("resumed ", JobSummary(job));
                         });
}

}  // namespace roboemu::client
