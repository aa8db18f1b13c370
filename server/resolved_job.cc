#include "server/resolved_job.h"

#include <tuple>
#include <utility>
#include <vector>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "api/field_checks.h"
#include "api/training_conversions.h"
#include "api/world_conversions.h"
#include "core/base/status_macros.h"
#include "core/controller/emulated_world.h"
#include "core/emulator/emulator_training.h"
#include "core/emulator/presets.h"

namespace roboemu::server {
namespace {

absl::Status Invalid(absl::string_view field, absl::string_view rule,
                     double got) {
  return absl::InvalidArgumentError(
      absl::StrCat("controller.", field, ": ", rule, ", got ", got));
}

// InvalidArgument unless lo <= value <= hi (0 means "the recipe's" and is
// accepted when `zero_ok`).
absl::Status CheckCount(absl::string_view field, int64_t value, int64_t lo,
                        int64_t hi, bool zero_ok) {
  if ((zero_ok && value == 0) || (lo <= value && value <= hi)) {
    return absl::OkStatus();
  }
  return Invalid(field,
                 absl::StrCat("must be in [", lo, ", ", hi, "]",
                              zero_ok ? " (or 0: the recipe's)" : ""),
                 static_cast<double>(value));
}

// The task with the request's K, the recipe with the request's overrides.
absl::StatusOr<ResolvedControllerJob> ResolveController(
    const v1::ControllerJob& request) {
  ResolvedControllerJob job;
  absl::StatusOr<Task> task = NamedTask(request.task());
  if (!task.ok()) {
    return absl::InvalidArgumentError(
        absl::StrCat("controller.task: must be follow_wall or pass, got \"",
                     request.task(), "\""));
  }
  job.task = *std::move(task);
  RETURN_IF_ERROR(CheckCount("task_steps", request.task_steps(), 1,
                             kMaxControllerSteps, true));
  if (request.task_steps() > 0) job.task.steps = request.task_steps();
  if (job.task.kind == TaskKind::kFollowWall &&
      job.task.final_steps > job.task.steps) {
    return Invalid("task_steps",
                   absl::StrCat("must be >= the task's final_steps (",
                                job.task.final_steps, ")"),
                   job.task.steps);
  }
  ControllerTrainingOptions& t = job.training;
  t = RecommendedTrainingOptions(job.task);
  RETURN_IF_ERROR(
      CheckCount("hidden_units", request.hidden_units(), 1, 1024, true));
  RETURN_IF_ERROR(
      CheckCount("hidden_layers", request.hidden_layers(), 1, 4, true));
  if (request.hidden_units() > 0) {
    t.controller.hidden_units = request.hidden_units();
  }
  if (request.hidden_layers() > 0) {
    t.controller.hidden_layers = request.hidden_layers();
  }
  if (request.stages_size() > 0) t.stages.clear();
  for (int i = 0; i < request.stages_size(); ++i) {
    const v1::ControllerStage& stage = request.stages(i);
    const std::string name = absl::StrCat("stages[", i, "].");
    RETURN_IF_ERROR(
        CheckCount(name + "adam_steps", stage.adam_steps(), 1, 1000000, false));
    RETURN_IF_ERROR(CheckCount(name + "rollout_steps", stage.rollout_steps(), 1,
                               kMaxControllerSteps, false));
    if (stage.temperature() < 0) {
      return Invalid(name + "temperature", "must be >= 0", stage.temperature());
    }
    t.stages.push_back(
        {stage.adam_steps(), stage.rollout_steps(), stage.temperature()});
  }
  RETURN_IF_ERROR(CheckCount("scenes_per_batch", request.scenes_per_batch(), 1,
                             kMaxControllerScenes, true));
  if (request.scenes_per_batch() > 0) {
    t.batch_scenes = request.scenes_per_batch();
  }
  RETURN_IF_ERROR(CheckCount("truncation", request.truncation(), 1,
                             kMaxControllerSteps, true));
  t.bptt.window = request.truncation();
  if (request.algorithm() != v1::ALGORITHM_UNSPECIFIED &&
      request.algorithm() != v1::ALGORITHM_ADAM) {
    return absl::InvalidArgumentError(absl::StrCat(
        "controller.algorithm: only ALGORITHM_ADAM trains a controller, got ",
        v1::Algorithm_Name(request.algorithm())));
  }
  if (request.learning_rate() < 0) {
    return Invalid("learning_rate", "must be > 0", request.learning_rate());
  }
  if (request.learning_rate() > 0) t.learning_rate = request.learning_rate();
  if (request.max_seconds() < 0) {
    return Invalid("max_seconds", "must be >= 0", request.max_seconds());
  }
  t.max_seconds = request.max_seconds();
  if (request.seed() != 0) t.seed = request.seed();
  RETURN_IF_ERROR(
      CheckCount("report_every", request.report_every(), 1, 1000000, true));
  if (request.report_every() > 0) t.report_every = request.report_every();
  RETURN_IF_ERROR(CheckCount("validation_scenes", request.validation_scenes(),
                             1, kMaxControllerScenes, true));
  if (request.validation_scenes() > 0) {
    t.validation_scenes = request.validation_scenes();
  }
  if (request.checkpoint_every() < 0) {
    return Invalid("checkpoint_every", "must be >= 0",
                   static_cast<double>(request.checkpoint_every()));
  }
  t.checkpoint_every = request.checkpoint_every();
  RETURN_IF_ERROR(
      api::RenameField(ValidateControllerTrainingOptions(job.task, t),
                       "controller_training", "controller"));
  for (const auto& [field, id, model] :
       {std::tuple<const char*, const std::string&, std::string*>{
            "sensors", request.sensors(), &job.sensors_model},
        {"dynamics", request.dynamics(), &job.dynamics_model}}) {
    if (id.empty()) {
      return absl::InvalidArgumentError(
          absl::StrCat("controller.", field, ": a model id or \"",
                       kAnalyticalModel, "\" is required"));
    }
    if (id != kAnalyticalModel) *model = id;
  }
  return job;
}

// A controller job: the manager's view of its run in `options`.
absl::StatusOr<ResolvedJob> ResolveControllerJob(
    const v1::StartJobRequest& request) {
  if (!request.preset().empty() ||
      request.emulator_case() != v1::StartJobRequest::EMULATOR_NOT_SET ||
      request.has_options()) {
    return absl::InvalidArgumentError(
        "controller: a controller job takes no preset, emulator or options");
  }
  ResolvedJob job;
  ASSIGN_OR_RETURN(job.controller, ResolveController(request.controller()));
  const ControllerTrainingOptions& t = job.controller->training;
  TrainingOptions& o = job.options;
  o.algorithm = Algorithm::kAdam;
  o.hidden_units = t.controller.hidden_units;
  o.hidden_layers = t.controller.hidden_layers;
  o.max_cycles = 0;
  for (const ControllerStage& stage : t.stages)
    o.max_cycles += stage.adam_steps;
  o.report_every = t.report_every;
  o.checkpoint_every = t.checkpoint_every;
  o.max_seconds = t.max_seconds;
  o.seed = t.seed;
  return job;
}

// `field`'s emulator from `lookup`, InvalidArgument naming the field.
absl::StatusOr<std::shared_ptr<const TrainedEmulator>> LookUp(
    const EmulatorLookup& lookup, absl::string_view field,
    const std::string& id) {
  if (id.empty()) return nullptr;
  absl::StatusOr<std::shared_ptr<const TrainedEmulator>> emulator = lookup(id);
  if (absl::IsNotFound(emulator.status())) {
    return absl::InvalidArgumentError(
        absl::StrCat("controller.", field, ": no model \"", id,
                     "\" (a model id or \"", kAnalyticalModel, "\")"));
  }
  if (!emulator.ok()) {
    return absl::Status(
        emulator.status().code(),
        absl::StrCat("controller.", field, ": ", emulator.status().message()));
  }
  return emulator;
}

}  // namespace

absl::StatusOr<std::unique_ptr<const TrainingWorld>> ResolveControllerWorld(
    const ResolvedControllerJob& job, const EmulatorLookup& lookup) {
  if (job.sensors_model.empty() && job.dynamics_model.empty()) {
    ASSIGN_OR_RETURN(
        AnalyticalWorld world,
        AnalyticalWorld::Create(job.task, AnalyticalWorldOptions()));
    return std::make_unique<const AnalyticalWorld>(std::move(world));
  }
  ASSIGN_OR_RETURN(std::shared_ptr<const TrainedEmulator> sensors,
                   LookUp(lookup, "sensors", job.sensors_model));
  ASSIGN_OR_RETURN(std::shared_ptr<const TrainedEmulator> dynamics,
                   LookUp(lookup, "dynamics", job.dynamics_model));
  absl::StatusOr<EmulatedWorld> world =
      EmulatedWorld::Create(job.task, sensors, dynamics);
  if (!world.ok()) {
    return api::RenameField(world.status(), "emulated_world", "controller");
  }
  return std::make_unique<const EmulatedWorld>(*std::move(world));
}

absl::Status CheckControllerModels(const v1::StartJobRequest& request,
                                   const EmulatorLookup& lookup) {
  if (!request.has_controller()) return absl::OkStatus();
  ASSIGN_OR_RETURN(const ResolvedJob job, ResolveStartJobRequest(request));
  return ResolveControllerWorld(*job.controller, lookup).status();
}

absl::StatusOr<ResolvedJob> ResolveStartJobRequest(
    const v1::StartJobRequest& request) {
  RETURN_IF_ERROR(api::CheckFinite(request, ""));
  if (request.has_controller()) return ResolveControllerJob(request);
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
