#include "client/query_command.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_split.h"
#include "absl/strings/strip.h"
#include "api/names.h"
#include "client/command_error.h"
#include "client/csv.h"
#include "client/file_io.h"
#include "client/json_output.h"

namespace roboemu::client {
namespace {

using RowMatrixXd =
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// Input bytes per request, within the server's default receive limit
// (4 MB), and rows per request, within its default max_query_rows.
constexpr size_t kRequestBytes = 2 << 20;
constexpr Eigen::Index kMaxRequestRows = 65536;
// Answers up to this size come from one unary Query, larger ones from
// QueryStream (a unary answer must fit a default client's 4 MB).
constexpr size_t kUnaryAnswerBytes = 2 << 20;

// Copies `count` rows of `width` values, packed in `values`, into rows
// `first`.. of *matrix; Internal if the server sent another number.
absl::Status CopyPacked(const google::protobuf::RepeatedField<double>& values,
                        Eigen::Index first, Eigen::Index count, int width,
                        const char* what, MatrixXd* matrix) {
  if (values.size() != count * width) {
    return absl::InternalError(
        absl::StrFormat("server returned %d %s values for %d rows of %d",
                        values.size(), what, count, width));
  }
  for (Eigen::Index r = 0; r < count; ++r) {
    for (int c = 0; c < width; ++c) {
      (*matrix)(first + r, c) = values.Get(r * width + c);
    }
  }
  return absl::OkStatus();
}

absl::StatusOr<std::vector<double>> ParseNumbers(absl::string_view text,
                                                 absl::string_view flag,
                                                 int count) {
  std::vector<absl::string_view> parts = absl::StrSplit(text, ',');
  if (static_cast<int>(parts.size()) != count) {
    return absl::InvalidArgumentError(
        absl::StrFormat("%s: must be %d comma-separated numbers, got \"%s\"",
                        flag, count, text));
  }
  std::vector<double> v(count);
  for (int i = 0; i < count; ++i) {
    if (!absl::SimpleAtod(absl::StripAsciiWhitespace(parts[i]), &v[i]) ||
        !std::isfinite(v[i])) {
      return absl::InvalidArgumentError(absl::StrFormat(
          "%s: component %d must be a finite number, got \"%s\"", flag, i + 1,
          parts[i]));
    }
  }
  return v;
}

}  // namespace

void AddQueryCommand(CLI::App* app, QueryOptions* options) {
  AddIdCommand(app, "query", "evaluate a model (server)", "model id", options);
  CLI::App* q = options->command;
  q->add_option("--pose", options->pose_text, "main vehicle x,y,theta");
  q->add_option("--obstacle", options->obstacle_texts,
                "obstructing vehicle x,y,theta (repeatable)");
  q->add_option("--control", options->control_text,
                "dynamics control go,turn,angle");
  q->add_option("--input,-i", options->input,
                "CSV of inputs (header as `roboemu simulate`), - "
                "for stdin");
  q->add_option("--output,-o", options->output, "output, - for stdout")
      ->capture_default_str();
  q->add_flag("--jacobian", options->jacobian,
              "add d output / d input columns");
}

absl::Status QueryRows(const RemoteFlags& flags, const Stubs& stubs,
                       const v1::Model& model, const MatrixXd& inputs,
                       bool jacobian, MatrixXd* outputs, MatrixXd* jac) {
  const int n_in = model.num_inputs(), n_out = model.num_outputs();
  outputs->resize(inputs.rows(), n_out);
  if (jacobian) jac->resize(inputs.rows(), n_out * n_in);
  const size_t answer_per_row = 8 * (n_out + (jacobian ? n_out * n_in : 0));
  const Eigen::Index batch = std::clamp<Eigen::Index>(
      kRequestBytes / (8 * std::max(n_in, 1)), 1, kMaxRequestRows);
  // The answer's rows copied into *outputs and *jac from row `first`.
  auto copy = [&](const google::protobuf::RepeatedField<double>& out,
                  const google::protobuf::RepeatedField<double>& jacobians,
                  Eigen::Index first, Eigen::Index count) -> absl::Status {
    absl::Status status =
        CopyPacked(out, first, count, n_out, "output", outputs);
    if (status.ok() && jacobian) {
      status =
          CopyPacked(jacobians, first, count, n_out * n_in, "Jacobian", jac);
    }
    return status;
  };
  for (Eigen::Index start = 0; start < inputs.rows(); start += batch) {
    const Eigen::Index count = std::min(batch, inputs.rows() - start);
    v1::QueryRequest request;
    request.set_model_id(model.id());
    request.set_want_jacobian(jacobian);
    request.set_row_count(static_cast<int32_t>(count));
    request.mutable_packed()->Reserve(static_cast<int>(count * n_in));
    for (Eigen::Index r = start; r < start + count; ++r) {
      for (int c = 0; c < n_in; ++c) request.add_packed(inputs(r, c));
    }
    if (count * answer_per_row <= kUnaryAnswerBytes) {
      v1::QueryResponse response;
      absl::Status status =
          Call(flags, stubs.emulators.get(), &v1::Emulators::Stub::Query,
               request, &response);
      if (status.ok()) {
        status = copy(response.packed_outputs(), response.packed_jacobians(),
                      start, count);
      }
      if (!status.ok()) return status;
      continue;
    }
    grpc::ClientContext context;
    SetDeadline(flags, &context);
    auto reader = stubs.emulators->QueryStream(&context, request);
    v1::QueryChunk chunk;
    Eigen::Index next = 0;
    absl::Status copied;
    while (copied.ok() && reader->Read(&chunk)) {
      if (chunk.first_row() != next || chunk.row_count() > count - next) {
        copied = absl::InternalError(
            absl::StrFormat("server streamed rows %d.. after %d of %d",
                            chunk.first_row(), next, count));
        context.TryCancel();
        break;
      }
      copied = copy(chunk.packed_outputs(), chunk.packed_jacobians(),
                    start + next, chunk.row_count());
      next += chunk.row_count();
    }
    const absl::Status finished = api::FromGrpcStatus(reader->Finish());
    if (!copied.ok()) return copied;
    if (!finished.ok()) return finished;
    if (next != count) {
      return absl::InternalError(absl::StrFormat(
          "server streamed %d rows for %d inputs", next, count));
    }
  }
  return absl::OkStatus();
}

int RunQueryCommand(const QueryOptions& options) {
  const int modes = (!options.pose_text.empty() ? 1 : 0) +
                    (!options.control_text.empty() ? 1 : 0) +
                    (!options.input.empty() ? 1 : 0);
  if (modes != 1) {
    return FailUsage(
        options.flags.json,
        absl::InvalidArgumentError(
            "query: give exactly one of --pose, --control or --input"));
  }
  if (!options.obstacle_texts.empty() && options.pose_text.empty()) {
    return FailUsage(options.flags.json, absl::InvalidArgumentError(
                                             "query: --obstacle needs --pose"));
  }
  // Parse what needs no server first, so usage errors don't wait on it.
  std::vector<double> one_row;
  if (!options.pose_text.empty()) {
    auto pose = ParseNumbers(options.pose_text, "--pose", 3);
    if (!pose.ok()) return FailUsage(options.flags.json, pose.status());
    one_row = *pose;
    for (const std::string& text : options.obstacle_texts) {
      auto o = ParseNumbers(text, "--obstacle", 3);
      if (!o.ok()) return FailUsage(options.flags.json, o.status());
      one_row.insert(one_row.end(), o->begin(), o->end());
    }
  } else if (!options.control_text.empty()) {
    auto c = ParseNumbers(options.control_text, "--control", 3);
    if (!c.ok()) return FailUsage(options.flags.json, c.status());
    one_row = *c;
  }
  std::string csv_text;
  if (!options.input.empty()) {
    auto text = ReadInput(options.input);
    if (!text.ok()) return FailUsage(options.flags.json, text.status());
    csv_text = std::move(*text);
  }
  auto stubs = OpenStubs(options.flags);
  if (!stubs.ok()) return FailServer(options.flags.json, stubs.status());
  auto model = GetModel(options.flags, *stubs, options.id);
  if (!model.ok()) return FailServer(options.flags.json, model.status());
  const std::vector<std::string> in_header(model->input_names().begin(),
                                           model->input_names().end());
  MatrixXd inputs;
  if (options.input.empty()) {
    const bool sensors = model->kind() == v1::EMULATOR_KIND_SENSORS;
    if (sensors == options.pose_text.empty()) {
      return FailUsage(options.flags.json,
                       absl::InvalidArgumentError(absl::StrFormat(
                           "query: model %s is a %s emulator: use %s",
                           model->id(), api::EmulatorKindName(model->kind()),
                           sensors ? "--pose" : "--control")));
    }
    if (static_cast<int>(one_row.size()) != model->num_inputs()) {
      return FailUsage(options.flags.json,
                       absl::InvalidArgumentError(absl::StrFormat(
                           "query: model %s takes %d obstructing vehicles "
                           "(--obstacle), got %d",
                           model->id(), (model->num_inputs() - 3) / 3,
                           options.obstacle_texts.size())));
    }
    inputs = Eigen::Map<const RowMatrixXd>(one_row.data(), 1, one_row.size());
  } else {
    auto table = ParseNumericCsv(csv_text, in_header);
    if (!table.ok()) return FailUsage(options.flags.json, table.status());
    inputs = std::move(table->rows);
  }
  MatrixXd outputs, jac;
  absl::Status status = QueryRows(options.flags, *stubs, *model, inputs,
                                  options.jacobian, &outputs, &jac);
  if (!status.ok()) return FailServer(options.flags.json, status);
  std::string text;
  if (options.flags.json) {
    v1::QueryResponse response;
    for (Eigen::Index r = 0; r < outputs.rows(); ++r) {
      v1::Row* row = response.add_outputs();
      for (Eigen::Index c = 0; c < outputs.cols(); ++c) {
        row->add_values(outputs(r, c));
      }
      if (options.jacobian) {
        v1::Row* j = response.add_jacobians();
        for (Eigen::Index c = 0; c < jac.cols(); ++c) j->add_values(jac(r, c));
      }
    }
    text = absl::StrCat(ToJson(response), "\n");
  } else {
    MatrixXd all(outputs.rows(),
                 outputs.cols() + (options.jacobian ? jac.cols() : 0));
    all.leftCols(outputs.cols()) = outputs;
    if (options.jacobian) all.rightCols(jac.cols()) = jac;
    text = FormatNumericCsv(QueryOutputHeader(*model, options.jacobian), all);
  }
  status = WriteOutput(options.output, text);
  return status.ok() ? 0 : FailUsage(options.flags.json, status);
}

std::vector<std::string> QueryOutputHeader(const v1::Model& model,
                                           bool jacobian) {
  std::vector<std::string> header(model.output_names().begin(),
                                  model.output_names().end());
  if (jacobian) {
    for (const std::string& out : model.output_names()) {
      for (const std::string& in : model.input_names()) {
        header.push_back(absl::StrCat("d", out, "/d", in));
      }
    }
  }
  return header;
}

}  // namespace roboemu::client
