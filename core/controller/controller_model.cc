#include "core/controller/controller_model.h"

#include <cerrno>
#include <cstdint>
#include <cstdlib>
#include <utility>
#include <vector>

#include "absl/strings/match.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_split.h"
#include "core/base/checksum.h"
#include "core/base/status_macros.h"

namespace roboemu {
namespace {

absl::Status Corrupt(absl::string_view what) {
  return absl::DataLossError(absl::StrCat("controller text: ", what));
}

// Reads "key value" lines in order.
class LineReader {
 public:
  explicit LineReader(std::vector<absl::string_view> lines)
      : lines_(std::move(lines)) {}

  absl::StatusOr<absl::string_view> Value(absl::string_view key) {
    if (next_ >= lines_.size()) return Corrupt(absl::StrCat("no ", key));
    absl::string_view line = lines_[next_++];
    if (!absl::ConsumePrefix(&line, key) || !absl::ConsumePrefix(&line, " ")) {
      return Corrupt(absl::StrCat("expected ", key, " on line ", next_));
    }
    return line;
  }
  absl::StatusOr<int> Int(absl::string_view key) {
    ASSIGN_OR_RETURN(absl::string_view text, Value(key));
    int value = 0;
    if (!absl::SimpleAtoi(text, &value)) {
      return Corrupt(absl::StrCat(key, ": not an integer"));
    }
    return value;
  }
  absl::StatusOr<double> Double(absl::string_view key) {
    absl::string_view text;
    if (key.empty()) {
      if (next_ >= lines_.size()) return Corrupt("weights: truncated");
      text = lines_[next_++];
    } else {
      ASSIGN_OR_RETURN(text, Value(key));
    }
    const std::string copy(text);
    char* end = nullptr;
    errno = 0;
    const double value = std::strtod(copy.c_str(), &end);
    if (copy.empty() || *end != '\0' || errno == ERANGE) {
      return Corrupt(absl::StrCat(key.empty() ? "weight" : key,
                                  ": not a number on line ", next_));
    }
    return value;
  }

 private:
  std::vector<absl::string_view> lines_;
  size_t next_ = 0;
};

std::string Hex(double v) { return absl::StrFormat("%a", v); }

}  // namespace

absl::StatusOr<std::shared_ptr<const ControllerModel>> ControllerModel::Create(
    std::string task, Controller controller) {
  if (task.empty() || absl::StrContains(task, ' ') ||
      absl::StrContains(task, '\n')) {
    return absl::InvalidArgumentError(absl::StrCat(
        "task: must be a non-empty name without spaces, got \"", task, "\""));
  }
  return std::shared_ptr<const ControllerModel>(
      new ControllerModel(std::move(task), std::move(controller)));
}

bool ControllerModel::IsControllerText(absl::string_view text) {
  return absl::StartsWith(text, absl::StrCat(kControllerTextMagic, "\n"));
}

std::string ControllerModel::Serialize() const {
  const ControllerOptions& o = controller_.options();
  const NetworkWeights& n = controller_.network();
  std::string text = absl::StrCat(kControllerTextMagic, "\n");
  absl::StrAppend(&text, "task ", task_, "\n");
  absl::StrAppend(&text, "hidden_units ", o.hidden_units, "\n");
  absl::StrAppend(&text, "hidden_layers ", o.hidden_layers, "\n");
  absl::StrAppend(&text, "num_sensors ", o.num_sensors, "\n");
  absl::StrAppend(&text, "sensor_range ", Hex(o.sensor_range), "\n");
  absl::StrAppend(&text, "max_steer ", Hex(o.max_steer), "\n");
  absl::StrAppend(&text, "straight_below ", Hex(o.straight_below), "\n");
  absl::StrAppend(&text, "weights ", n.weights.size(), "\n");
  for (Eigen::Index i = 0; i < n.weights.size(); ++i) {
    absl::StrAppend(&text, Hex(n.weights(i)), "\n");
  }
  absl::StrAppend(&text, "checksum ", absl::StrFormat("%016x", Fnv1a64(text)),
                  "\n");
  return text;
}

absl::StatusOr<std::shared_ptr<const ControllerModel>> ControllerModel::Parse(
    absl::string_view text) {
  if (!IsControllerText(text)) return Corrupt("no roboemu-controller line");
  const size_t at = text.rfind("checksum ");
  if (at == absl::string_view::npos || (at > 0 && text[at - 1] != '\n')) {
    return Corrupt("no checksum");
  }
  absl::string_view sum = text.substr(at + 9);
  absl::ConsumeSuffix(&sum, "\n");
  uint64_t expected = 0;
  if (!absl::SimpleHexAtoi(sum, &expected) ||
      expected != Fnv1a64(text.substr(0, at))) {
    return Corrupt("checksum mismatch");
  }
  std::vector<absl::string_view> lines =
      absl::StrSplit(text.substr(0, at), '\n');
  lines.erase(lines.begin());  // the magic line
  LineReader in(std::move(lines));
  ASSIGN_OR_RETURN(absl::string_view task, in.Value("task"));
  ControllerOptions o;
  ASSIGN_OR_RETURN(o.hidden_units, in.Int("hidden_units"));
  ASSIGN_OR_RETURN(o.hidden_layers, in.Int("hidden_layers"));
  ASSIGN_OR_RETURN(o.num_sensors, in.Int("num_sensors"));
  ASSIGN_OR_RETURN(o.sensor_range, in.Double("sensor_range"));
  ASSIGN_OR_RETURN(o.max_steer, in.Double("max_steer"));
  ASSIGN_OR_RETURN(o.straight_below, in.Double("straight_below"));
  RETURN_IF_ERROR(ValidateControllerOptions(o));
  ASSIGN_OR_RETURN(const int count, in.Int("weights"));
  NetworkWeights n;
  n.num_inputs = NumControllerInputs(o.num_sensors);
  n.hidden_units = o.hidden_units;
  n.hidden_layers = o.hidden_layers;
  n.num_outputs = 1;
  if (count !=
      NumNetworkParameters(n.num_inputs, n.hidden_units, 1, n.hidden_layers)) {
    return Corrupt(
        absl::StrCat("weights: count ", count, " does not fit the shape"));
  }
  n.weights.resize(count);
  for (int i = 0; i < count; ++i) {
    ASSIGN_OR_RETURN(n.weights(i), in.Double(""));
  }
  ASSIGN_OR_RETURN(Controller controller, Controller::Create(o, std::move(n)));
  return Create(std::string(task), std::move(controller));
}

}  // namespace roboemu
