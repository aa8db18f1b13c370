#include "server/resolved_job.h"

#include <utility>
#include <vector>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "api/field_checks.h"
#include "api/training_conversions.h"
#include "api/world_conversions.h"
#include "core/base/status_macros.h"
#include "core/emulator/emulator_training.h"
#include "core/emulator/presets.h"

namespace roboemu::server {

absl::StatusOr<ResolvedJob> ResolveStartJobRequest(
    const v1::StartJobRequest& request) {
  RETURN_IF_ERROR(api::CheckFinite(request, ""));
  ResolvedJob job;
  bool have_spec = false;
  if (!request.preset().empty()) {
    absl::StatusOr<Preset> preset = FindPreset(request.preset());
    if (!preset.ok()) {
      std::vector<std::string> names;
      for (const Preset& p : AllPresets()) names.push_back(p.name);
      return absl::InvalidArgumentError(
          absl::StrCat("preset: must be one of ", absl::StrJoin(names, ", "),
                       ", got \"", request.preset(), "\""));
    }
    job.preset = preset->name;
    job.options = preset->options;
    job.encoding = preset->encoding;
    absl::StatusOr<EmulatorSpec> spec = StandardEmulatorSpec(preset->emulator);
    if (!spec.ok()) {
      return absl::InternalError(
          absl::StrCat("preset ", preset->name, ": ", spec.status().message()));
    }
    job.spec = *std::move(spec);
    have_spec = true;
  }
  switch (request.emulator_case()) {
    case v1::StartJobRequest::kStandardEmulator: {
      absl::StatusOr<EmulatorSpec> spec =
          StandardEmulatorSpec(request.standard_emulator());
      if (!spec.ok()) {
        return absl::InvalidArgumentError(
            absl::StrCat("standard_emulator: must be one of ",
                         absl::StrJoin(StandardEmulatorNames(), ", "),
                         ", got \"", request.standard_emulator(), "\""));
      }
      job.spec = *std::move(spec);
      have_spec = true;
      break;
    }
    case v1::StartJobRequest::kCustomEmulator: {
      ASSIGN_OR_RETURN(job.spec,
                       api::EmulatorSpecFromProto(request.custom_emulator(),
                                                  "custom_emulator"));
      have_spec = true;
      break;
    }
    case v1::StartJobRequest::EMULATOR_NOT_SET:
      break;
  }
  if (!have_spec) {
    return absl::InvalidArgumentError(
        "emulator: a preset, standard_emulator or custom_emulator is required");
  }
  ASSIGN_OR_RETURN(job.options, api::TrainingOptionsFromProto(
                                    request.options(), job.options, "options"));
  if (request.options().has_encoding()) {
    ASSIGN_OR_RETURN(job.encoding,
                     api::EncodingFromProto(request.options().encoding(),
                                            job.encoding, "options.encoding"));
  }
  // Whether an encoding applies depends on the emulator (e.g. the straight
  // flag is for dynamics only) and the algorithm.
  RETURN_IF_ERROR(api::RenameField(
      ValidateEmulatorTraining(job.spec, job.encoding, job.options), "training",
      "options"));
  return job;
}

}  // namespace roboemu::server
