#include "server/record_views.h"

#include <string>

#include "absl/strings/str_cat.h"
#include "api/text_fields.h"
#include "api/time_conversions.h"

namespace roboemu::server {

absl::StatusOr<v1::Job> JobToProto(const JobRecord& job) {
  v1::Job proto;
  proto.set_id(job.id);
  // Clamped: stores from before the limits may hold longer names.
  proto.set_display_name(
      std::string(api::ClampText(job.display_name, api::kMaxDisplayNameBytes)));
  proto.set_state(job.state);
  if (!proto.mutable_request()->ParseFromString(job.request)) {
    return absl::DataLossError(
        absl::StrCat("job ", job.id, ": corrupt request"));
  }
  proto.mutable_request()->set_display_name(proto.display_name());
  api::TimeToProto(job.create_time, proto.mutable_create_time());
  if (job.start_time != absl::InfinitePast()) {
    api::TimeToProto(job.start_time, proto.mutable_start_time());
  } else {
    proto.clear_start_time();
  }
  if (job.end_time != absl::InfinitePast()) {
    api::TimeToProto(job.end_time, proto.mutable_end_time());
  } else {
    proto.clear_end_time();
  }
  proto.set_error(job.error);
  proto.set_cycles(job.cycles);
  proto.set_train_rms_pct(job.train_rms_pct);
  proto.set_test_rms_pct(job.test_rms_pct);
  proto.set_model_id(job.model_id);
  proto.set_stop_reason(job.stop_reason);
  proto.set_elapsed_seconds(job.elapsed_seconds);
  return proto;
}

absl::StatusOr<v1::Model> ModelToProto(const ModelRecord& model) {
  v1::Model proto;
  if (!proto.ParseFromString(model.metadata)) {
    return absl::DataLossError(
        absl::StrCat("model ", model.id, ": corrupt metadata"));
  }
  proto.set_display_name(std::string(
      api::ClampText(proto.display_name(), api::kMaxDisplayNameBytes)));
  proto.set_id(model.id);
  proto.set_job_id(model.job_id);
  api::TimeToProto(model.create_time, proto.mutable_create_time());
  return proto;
}

}  // namespace roboemu::server
