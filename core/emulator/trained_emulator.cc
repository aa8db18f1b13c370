#include "core/emulator/trained_emulator.h"

#include <algorithm>
#include <cerrno>
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <utility>
#include <vector>

#include "absl/strings/escaping.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_split.h"
#include "absl/strings/strip.h"
#include "core/base/checksum.h"
#include "core/base/geometry.h"
#include "core/base/status_macros.h"
#include "core/nn/network.h"
#include "core/world/sensors.h"

namespace roboemu {
namespace {

// Text format (docs/model-format.md):
//   roboemu-emulator <version>
//   <key> <value>            one per line, in the fixed order written below
//   weights <count>
//   <hex float>              count lines
//   metadata <bytes>         version 4, optional: then exactly that many
//   <opaque UTF-8>           bytes and a newline
//   checksum <16 hex digits> FNV-1a 64 of every byte before this line
constexpr absl::string_view kMagic = "roboemu-emulator";
// Version 1: the seed's encoding and one hidden layer. Version 2 adds the
// encoding and hidden_layers, version 3 the wall and obstacle flags;
// versions 1 to 3 are only read. Version 4, written for every model, has
// every line of version 3, the optional metadata block and the standard
// FNV-1a offset basis.
constexpr int kEncodingVersion = 2;
constexpr int kFlagsVersion = 3;
constexpr int kVersion = 4;
// Versions 1 to 3 start their checksum from this basis (the standard one
// with its last digit dropped); every model stored before version 4
// carries it.
constexpr uint64_t kLegacyChecksumBasis = 1469598103934665603ULL;

uint64_t ModelChecksum(absl::string_view text, int version) {
  return Fnv1a64(text,
                 version < kVersion ? kLegacyChecksumBasis : kFnv1aOffsetBasis);
}

// Returns the version on the first line of `text`.
absl::StatusOr<int> HeaderVersion(absl::string_view text) {
  absl::string_view line = text.substr(0, text.find('\n'));
  int version = 0;
  if (!absl::ConsumePrefix(&line, kMagic) || !absl::ConsumePrefix(&line, " ") ||
      !absl::SimpleAtoi(line, &version)) {
    return absl::DataLossError(absl::StrCat("emulator text line 1: expected \"",
                                            kMagic, " <version>\""));
  }
  if (version < 1 || version > kVersion) {
    return absl::DataLossError(absl::StrFormat(
        "emulator text: unsupported version %d (this build reads 1 to %d)",
        version, kVersion));
  }
  return version;
}

// Returns OK if `metadata` is valid UTF-8 of at most kMaxMetadataBytes
// bytes (RFC 3629: no overlong forms, surrogates or code points above
// U+10FFFF).
absl::Status ValidateMetadata(absl::string_view metadata) {
  if (metadata.size() > TrainedEmulator::kMaxMetadataBytes) {
    return absl::InvalidArgumentError(
        absl::StrFormat("metadata: must be at most %d bytes, got %d",
                        TrainedEmulator::kMaxMetadataBytes, metadata.size()));
  }
  const auto* bytes = reinterpret_cast<const unsigned char*>(metadata.data());
  const size_t n = metadata.size();
  for (size_t i = 0; i < n;) {
    const unsigned char c = bytes[i];
    int extra = 0;
    uint32_t lo = 0x80;  // the smallest code point of this length
    uint32_t code = c;
    if (c >= 0xf0 && c <= 0xf4) {
      extra = 3;
      lo = 0x10000;
      code = c & 0x07;
    } else if (c >= 0xe0 && c <= 0xef) {
      extra = 2;
      lo = 0x800;
      code = c & 0x0f;
    } else if (c >= 0xc2 && c <= 0xdf) {
      extra = 1;
      code = c & 0x1f;
    } else if (c >= 0x80) {
      extra = -1;  // a continuation byte or one never used
    }
    bool ok = extra >= 0 && i + extra < n;
    for (int k = 1; ok && k <= extra; ++k) {
      ok = (bytes[i + k] & 0xc0) == 0x80;
      code = (code << 6) | (bytes[i + k] & 0x3f);
    }
    if (ok && extra > 0) {
      ok = code >= lo && code <= 0x10ffff && (code < 0xd800 || code > 0xdfff);
    }
    if (!ok) {
      return absl::InvalidArgumentError(absl::StrFormat(
          "metadata: must be valid UTF-8, got byte 0x%02x at offset %d", c, i));
    }
    i += extra + 1;
  }
  return absl::OkStatus();
}

std::string Hex(double v) { return absl::StrFormat("%a", v); }

const char* KindName(EmulatorKind kind) {
  return kind == EmulatorKind::kDynamics ? "dynamics" : "sensors";
}
absl::StatusOr<EmulatorForm> ParseForm(absl::string_view name) {
  if (name == "whole_vehicle") return EmulatorForm::kWholeVehicle;
  if (name == "per_sensor") return EmulatorForm::kPerSensor;
  if (name == "per_sensor_split") return EmulatorForm::kPerSensorSplit;
  return absl::DataLossError("emulator text: unknown encoding.form");
}
const char* SteeringName(SteeringModel m) {
  return m == SteeringModel::kAckermann ? "ackermann" : "seed";
}

// Reads the lines of a serialized emulator in order.
class Reader {
 public:
  explicit Reader(absl::string_view text) : text_(text) {}

  bool AtEnd() const { return pos_ >= text_.size(); }

  absl::StatusOr<absl::string_view> Value(absl::string_view key) {
    if (AtEnd()) {
      return absl::DataLossError(
          absl::StrCat("emulator text: truncated, expected \"", key, "\""));
    }
    ASSIGN_OR_RETURN(absl::string_view line, Line());
    if (!absl::ConsumePrefix(&line, key) || !absl::ConsumePrefix(&line, " ")) {
      return absl::DataLossError(absl::StrFormat(
          "emulator text line %d: expected \"%s <value>\", got \"%s\"",
          line_number_, key, absl::CHexEscape(line.substr(0, 60))));
    }
    return line;
  }

  absl::StatusOr<double> Double(absl::string_view key) {
    ASSIGN_OR_RETURN(absl::string_view v, Value(key));
    return ParseDouble(v);
  }

  absl::StatusOr<double> ParseDouble(absl::string_view v) {
    const std::string s(v);
    char* end = nullptr;
    errno = 0;
    const double d = std::strtod(s.c_str(), &end);
    if (s.empty() || end != s.c_str() + s.size() || errno == ERANGE ||
        !std::isfinite(d)) {
      return absl::DataLossError(
          absl::StrFormat("emulator text line %d: malformed number \"%s\"",
                          line_number_, absl::CHexEscape(v.substr(0, 60))));
    }
    return d;
  }

  absl::StatusOr<int> Int(absl::string_view key) {
    ASSIGN_OR_RETURN(absl::string_view v, Value(key));
    int i = 0;
    if (!absl::SimpleAtoi(v, &i)) {
      return absl::DataLossError(
          absl::StrFormat("emulator text line %d: malformed integer \"%s\"",
                          line_number_, absl::CHexEscape(v.substr(0, 60))));
    }
    return i;
  }

  absl::StatusOr<bool> Bool(absl::string_view key) {
    ASSIGN_OR_RETURN(int v, Int(key));
    if (v != 0 && v != 1) {
      return absl::DataLossError(absl::StrFormat(
          "emulator text line %d: %s must be 0 or 1", line_number_, key));
    }
    return v == 1;
  }

  absl::StatusOr<Range> RangeValue(absl::string_view key) {
    ASSIGN_OR_RETURN(absl::string_view v, Value(key));
    std::vector<absl::string_view> parts = absl::StrSplit(v, ' ');
    if (parts.size() != 2) {
      return absl::DataLossError(absl::StrFormat(
          "emulator text line %d: %s needs two numbers", line_number_, key));
    }
    Range r;
    ASSIGN_OR_RETURN(r.lo, ParseDouble(parts[0]));
    ASSIGN_OR_RETURN(r.hi, ParseDouble(parts[1]));
    return r;
  }

  // The next line, without its newline.
  absl::StatusOr<absl::string_view> Line() {
    const size_t end = text_.find('\n', pos_);
    if (AtEnd() || end == absl::string_view::npos) {
      return absl::DataLossError("emulator text: truncated");
    }
    absl::string_view line = text_.substr(pos_, end - pos_);
    pos_ = end + 1;
    ++line_number_;
    return line;
  }

  // The next `count` bytes, whatever they hold, then a newline.
  absl::StatusOr<absl::string_view> Bytes(size_t count, absl::string_view key) {
    if (text_.size() - pos_ <= count || text_[pos_ + count] != '\n') {
      return absl::DataLossError(absl::StrFormat(
          "emulator text line %d: %s: expected %d bytes and a newline",
          line_number_, key, count));
    }
    absl::string_view bytes = text_.substr(pos_, count);
    pos_ += count + 1;
    line_number_ += std::count(bytes.begin(), bytes.end(), '\n') + 1;
    return bytes;
  }

 private:
  absl::string_view text_;
  size_t pos_ = 0;
  size_t line_number_ = 0;  // of the last line read, from 1
};

}  // namespace

TrainedEmulator::TrainedEmulator(EmulatorSpec spec, FeatureEncoder encoder,
                                 NetworkWeights network,
                                 LinearScaling input_scaling,
                                 LinearScaling output_scaling,
                                 std::string metadata)
    : spec_(std::move(spec)),
      encoder_(std::move(encoder)),
      num_outputs_(NumOutputs(spec_)),
      network_(std::move(network)),
      input_scaling_(std::move(input_scaling)),
      output_scaling_(std::move(output_scaling)),
      metadata_(std::move(metadata)) {}

absl::StatusOr<std::shared_ptr<const TrainedEmulator>> TrainedEmulator::Create(
    EmulatorSpec spec, NetworkWeights network) {
  return Create(std::move(spec), EmulatorEncoding{}, std::move(network));
}

absl::StatusOr<std::shared_ptr<const TrainedEmulator>> TrainedEmulator::Create(
    EmulatorSpec spec, const EmulatorEncoding& encoding, NetworkWeights network,
    std::string metadata) {
  ASSIGN_OR_RETURN(FeatureEncoder encoder,
                   FeatureEncoder::Create(spec, encoding));
  RETURN_IF_ERROR(ValidateNetworkWeights(network));
  if (network.num_inputs != encoder.num_features() ||
      network.num_outputs != encoder.num_network_outputs()) {
    return absl::InvalidArgumentError(absl::StrFormat(
        "network: shape %d-%d-%d does not fit emulator \"%s\" with %s (%d "
        "network inputs, %d outputs)",
        network.num_inputs, network.hidden_units, network.num_outputs,
        spec.name, DescribeEncoding(encoding), encoder.num_features(),
        encoder.num_network_outputs()));
  }
  RETURN_IF_ERROR(ValidateMetadata(metadata));
  LinearScaling in = InputScaling(spec);
  LinearScaling out = OutputScaling(spec);
  return std::shared_ptr<const TrainedEmulator>(new TrainedEmulator(
      std::move(spec), std::move(encoder), std::move(network), std::move(in),
      std::move(out), std::move(metadata)));
}

absl::StatusOr<std::shared_ptr<const TrainedEmulator>>
TrainedEmulator::WithMetadata(std::string metadata) const {
  RETURN_IF_ERROR(ValidateMetadata(metadata));
  return std::shared_ptr<const TrainedEmulator>(
      new TrainedEmulator(spec_, encoder_, network_, input_scaling_,
                          output_scaling_, std::move(metadata)));
}

absl::Status TrainedEmulator::Query(const Eigen::Ref<const MatrixXd>& inputs,
                                    MatrixXd* outputs,
                                    std::vector<MatrixXd>* jacobians) const {
  MatrixXd columns;
  RETURN_IF_ERROR(QueryColumns(inputs.transpose(), &columns, jacobians));
  *outputs = columns.transpose();
  return absl::OkStatus();
}

absl::Status TrainedEmulator::QueryColumns(
    const Eigen::Ref<const MatrixXd>& columns, MatrixXd* outputs,
    std::vector<MatrixXd>* jacobians) const {
  const auto inputs = columns.transpose();
  if (inputs.cols() != num_inputs()) {
    return absl::InvalidArgumentError(
        absl::StrFormat("query.inputs: must have %d columns (%s), got %d",
                        num_inputs(), spec_.name, inputs.cols()));
  }
  if (!inputs.allFinite()) {
    for (Eigen::Index r = 0; r < inputs.rows(); ++r) {
      for (Eigen::Index c = 0; c < inputs.cols(); ++c) {
        if (!std::isfinite(inputs(r, c))) {
          return absl::InvalidArgumentError(absl::StrFormat(
              "query.inputs: row %d column %d: must be finite, got %g", r, c,
              inputs(r, c)));
        }
      }
    }
  }
  MatrixXd physical_in = columns;
  if (spec_.kind == EmulatorKind::kSensors) {
    // Headings (every third input) are angles: theta and theta + 2 pi are
    // the same pose, and the patterns were drawn in [-pi, pi).
    for (Eigen::Index row = 2; row < physical_in.rows(); row += 3) {
      physical_in.row(row) = physical_in.row(row).unaryExpr(&WrapAngle);
    }
  }
  if (!IsSeedEncoding(encoding())) {
    QueryEncoded(physical_in, outputs, jacobians);
    return absl::OkStatus();
  }
  const MatrixXd scaled_in = input_scaling_.ToScaled(physical_in);
  MatrixXd scaled_out;
  EvaluateNetwork(network_, scaled_in, &scaled_out);
  *outputs = output_scaling_.ToPhysical(scaled_out);
  if (jacobians != nullptr) {
    // Chain rule: d phys_out / d phys_in
    //   = diag(out half-range) J_scaled diag(1 / in half-range).
    const VectorXd out_per = output_scaling_.PhysicalPerScaled();
    const VectorXd in_per = input_scaling_.PhysicalPerScaled();
    jacobians->resize(inputs.rows());
    MatrixXd j;
    for (Eigen::Index r = 0; r < inputs.rows(); ++r) {
      NetworkJacobian(network_, scaled_in.col(r), &j);
      (*jacobians)[r] =
          out_per.asDiagonal() * j * in_per.cwiseInverse().asDiagonal();
    }
  }
  return absl::OkStatus();
}

void TrainedEmulator::QueryEncoded(const MatrixXd& physical_in,
                                   MatrixXd* outputs,
                                   std::vector<MatrixXd>* jacobians) const {
  const Eigen::Index rows = physical_in.cols();
  const int per_scene = encoder_.columns_per_scene();
  const bool split = encoding().form == EmulatorForm::kPerSensorSplit;
  MatrixXd features, scaled_out;
  encoder_.Encode(physical_in, &features);
  EvaluateNetwork(network_, features, &scaled_out);
  // Split form: row 0 the walls' scaled reading, row 1 the vehicles'; the
  // reading scales as x / R, so it combines them as they are. `use_walls`
  // records which part each reading is (the Jacobian's row).
  std::vector<bool> use_walls;
  if (split) {
    const Eigen::Index n = scaled_out.cols();
    use_walls.resize(n);
    MatrixXd combined(1, n);
    for (Eigen::Index c = 0; c < n; ++c) {
      combined(0, c) = CombineSplitReadings(scaled_out(0, c), scaled_out(1, c));
      use_walls[c] = combined(0, c) == scaled_out(0, c);
    }
    scaled_out = std::move(combined);
  }
  // Per-sensor: column scene * C + sensor holds one reading, so the same
  // memory read as num_outputs x rows is the vehicle-level output.
  const Eigen::Map<const MatrixXd> vehicle_out(scaled_out.data(), num_outputs_,
                                               rows);
  *outputs = output_scaling_.ToPhysical(vehicle_out);
  if (jacobians == nullptr) return;
  // Chain rule: d phys_out / d phys_in = diag(out half-range) *
  // d net / d feature * d feature / d phys_in, one network column at a time.
  const VectorXd out_per = output_scaling_.PhysicalPerScaled();
  jacobians->resize(rows);
  std::vector<MatrixXd> feature_jacobians;
  MatrixXd net;
  for (Eigen::Index r = 0; r < rows; ++r) {
    encoder_.EncodeJacobian(physical_in.col(r), &feature_jacobians);
    MatrixXd& j = (*jacobians)[r];
    j.resize(num_outputs_, num_inputs());
    for (int c = 0; c < per_scene; ++c) {
      const Eigen::Index column = r * per_scene + c;
      NetworkJacobian(network_, features.col(column), &net);
      if (per_scene == 1) {
        j = net * feature_jacobians[c];
      } else if (split) {
        j.row(c) = net.row(use_walls[column] ? 0 : 1) * feature_jacobians[c];
      } else {
        j.row(c) = net * feature_jacobians[c];
      }
    }
    j = out_per.asDiagonal() * j;
  }
}

std::string TrainedEmulator::Serialize() const {
  const EmulatorSpec& s = spec_;
  const EmulatorEncoding& e = encoding();
  std::string t = absl::StrCat(kMagic, " ", kVersion, "\n");
  absl::StrAppend(&t, "name ", absl::CEscape(s.name), "\n");
  absl::StrAppend(&t, "kind ", KindName(s.kind), "\n");
  absl::StrAppend(&t, "vehicle.width ", Hex(s.vehicle.width), "\n");
  absl::StrAppend(&t, "vehicle.dist_axle_rear ", Hex(s.vehicle.dist_axle_rear),
                  "\n");
  absl::StrAppend(&t, "vehicle.dist_axle_front ",
                  Hex(s.vehicle.dist_axle_front), "\n");
  absl::StrAppend(&t, "vehicle.sensor_range ", Hex(s.vehicle.sensor_range),
                  "\n");
  absl::StrAppend(&t, "vehicle.right_sensors ", s.vehicle.right_sensors, "\n");
  absl::StrAppend(&t, "vehicle.left_sensors ", s.vehicle.left_sensors, "\n");
  absl::StrAppend(&t, "vehicle.front_sensors ", s.vehicle.front_sensors, "\n");
  absl::StrAppend(&t, "vehicle.rear_sensors ", s.vehicle.rear_sensors, "\n");
  absl::StrAppend(&t, "environment.name ", absl::CEscape(s.environment.name),
                  "\n");
  absl::StrAppend(&t, "environment.walls ", s.environment.walls.size(), "\n");
  for (const Wall& w : s.environment.walls) {
    absl::StrAppend(&t, "wall ", Hex(w.normal.x), " ", Hex(w.normal.y), " ",
                    Hex(w.offset), "\n");
  }
  absl::StrAppend(&t, "wall_thickness ", Hex(s.wall_thickness), "\n");
  absl::StrAppend(&t, "num_obstacles ", s.num_obstacles, "\n");
  auto range = [&t](absl::string_view key, const Range& r) {
    absl::StrAppend(&t, key, " ", Hex(r.lo), " ", Hex(r.hi), "\n");
  };
  range("x", s.x);
  range("y", s.y);
  range("theta", s.theta);
  range("obstacle_x", s.obstacle_x);
  range("obstacle_y", s.obstacle_y);
  range("obstacle_theta", s.obstacle_theta);
  absl::StrAppend(&t, "dynamics.dist_per_interval ",
                  Hex(s.dynamics.dist_per_interval), "\n");
  absl::StrAppend(&t, "dynamics.steering ", SteeringName(s.dynamics.steering),
                  "\n");
  absl::StrAppend(&t, "dynamics.steer_scale ", Hex(s.dynamics.steer_scale),
                  "\n");
  absl::StrAppend(&t, "dynamics.wheelbase ", Hex(s.dynamics.wheelbase), "\n");
  absl::StrAppend(&t, "dynamics.max_steer ", Hex(s.dynamics.max_steer), "\n");
  absl::StrAppend(&t, "dynamics.vehicle_width ", Hex(s.dynamics.vehicle_width),
                  "\n");
  absl::StrAppend(&t, "zero_angle_probability ", Hex(s.zero_angle_probability),
                  "\n");
  absl::StrAppend(&t, "encoding.form ", EmulatorFormName(e.form), "\n");
  absl::StrAppend(&t, "encoding.heading_cos_sin ", e.heading_cos_sin ? 1 : 0,
                  "\n");
  absl::StrAppend(&t, "encoding.relative_obstacles ",
                  e.relative_obstacles ? 1 : 0, "\n");
  absl::StrAppend(&t, "encoding.straight_flag ", e.straight_flag ? 1 : 0, "\n");
  absl::StrAppend(&t, "encoding.wall_flags ", e.wall_flags ? 1 : 0, "\n");
  absl::StrAppend(&t, "encoding.obstacle_flags ", e.obstacle_flags ? 1 : 0,
                  "\n");
  absl::StrAppend(&t, "network.num_inputs ", network_.num_inputs, "\n");
  absl::StrAppend(&t, "network.hidden_units ", network_.hidden_units, "\n");
  absl::StrAppend(&t, "network.hidden_layers ", network_.hidden_layers, "\n");
  absl::StrAppend(&t, "network.num_outputs ", network_.num_outputs, "\n");
  absl::StrAppend(&t, "weights ", network_.weights.size(), "\n");
  for (Eigen::Index i = 0; i < network_.weights.size(); ++i) {
    absl::StrAppend(&t, Hex(network_.weights[i]), "\n");
  }
  if (!metadata_.empty()) {
    absl::StrAppend(&t, "metadata ", metadata_.size(), "\n", metadata_, "\n");
  }
  absl::StrAppend(
      &t, absl::StrFormat("checksum %016x\n", ModelChecksum(t, kVersion)));
  return t;
}

absl::StatusOr<std::shared_ptr<const TrainedEmulator>> TrainedEmulator::Parse(
    absl::string_view text) {
  // The checksum line covers every byte before it.
  const size_t pos = text.rfind("checksum ");
  if (pos == absl::string_view::npos || (pos > 0 && text[pos - 1] != '\n')) {
    return absl::DataLossError("emulator text: no checksum line");
  }
  absl::string_view sum_text = text.substr(pos + 9);
  absl::ConsumeSuffix(&sum_text, "\n");
  uint64_t sum = 0;
  if (sum_text.size() != 16 || !absl::SimpleHexAtoi(sum_text, &sum)) {
    return absl::DataLossError("emulator text: malformed checksum line");
  }
  // The version picks the checksum's basis.
  ASSIGN_OR_RETURN(const int version, HeaderVersion(text.substr(0, pos)));
  if (sum != ModelChecksum(text.substr(0, pos), version)) {
    return absl::DataLossError("emulator text: checksum mismatch");
  }

  Reader in(text.substr(0, pos));
  EmulatorSpec s;
  RETURN_IF_ERROR(in.Int(kMagic).status());
  ASSIGN_OR_RETURN(absl::string_view name, in.Value("name"));
  std::string error;
  if (!absl::CUnescape(name, &s.name, &error)) {
    return absl::DataLossError(absl::StrCat("emulator text: name: ", error));
  }
  ASSIGN_OR_RETURN(absl::string_view kind, in.Value("kind"));
  if (kind == "sensors") {
    s.kind = EmulatorKind::kSensors;
  } else if (kind == "dynamics") {
    s.kind = EmulatorKind::kDynamics;
  } else {
    return absl::DataLossError("emulator text: unknown kind");
  }
  ASSIGN_OR_RETURN(s.vehicle.width, in.Double("vehicle.width"));
  ASSIGN_OR_RETURN(s.vehicle.dist_axle_rear,
                   in.Double("vehicle.dist_axle_rear"));
  ASSIGN_OR_RETURN(s.vehicle.dist_axle_front,
                   in.Double("vehicle.dist_axle_front"));
  ASSIGN_OR_RETURN(s.vehicle.sensor_range, in.Double("vehicle.sensor_range"));
  ASSIGN_OR_RETURN(s.vehicle.right_sensors, in.Int("vehicle.right_sensors"));
  ASSIGN_OR_RETURN(s.vehicle.left_sensors, in.Int("vehicle.left_sensors"));
  ASSIGN_OR_RETURN(s.vehicle.front_sensors, in.Int("vehicle.front_sensors"));
  ASSIGN_OR_RETURN(s.vehicle.rear_sensors, in.Int("vehicle.rear_sensors"));
  ASSIGN_OR_RETURN(absl::string_view env_name, in.Value("environment.name"));
  if (!absl::CUnescape(env_name, &s.environment.name, &error)) {
    return absl::DataLossError(
        absl::StrCat("emulator text: environment.name: ", error));
  }
  ASSIGN_OR_RETURN(int num_walls, in.Int("environment.walls"));
  if (num_walls < 0 || num_walls > 10000) {
    return absl::DataLossError("emulator text: bad wall count");
  }
  for (int i = 0; i < num_walls; ++i) {
    ASSIGN_OR_RETURN(absl::string_view v, in.Value("wall"));
    std::vector<absl::string_view> parts = absl::StrSplit(v, ' ');
    if (parts.size() != 3) {
      return absl::DataLossError("emulator text: a wall needs three numbers");
    }
    Wall w;
    ASSIGN_OR_RETURN(w.normal.x, in.ParseDouble(parts[0]));
    ASSIGN_OR_RETURN(w.normal.y, in.ParseDouble(parts[1]));
    ASSIGN_OR_RETURN(w.offset, in.ParseDouble(parts[2]));
    s.environment.walls.push_back(w);
  }
  ASSIGN_OR_RETURN(s.wall_thickness, in.Double("wall_thickness"));
  ASSIGN_OR_RETURN(s.num_obstacles, in.Int("num_obstacles"));
  ASSIGN_OR_RETURN(s.x, in.RangeValue("x"));
  ASSIGN_OR_RETURN(s.y, in.RangeValue("y"));
  ASSIGN_OR_RETURN(s.theta, in.RangeValue("theta"));
  ASSIGN_OR_RETURN(s.obstacle_x, in.RangeValue("obstacle_x"));
  ASSIGN_OR_RETURN(s.obstacle_y, in.RangeValue("obstacle_y"));
  ASSIGN_OR_RETURN(s.obstacle_theta, in.RangeValue("obstacle_theta"));
  ASSIGN_OR_RETURN(s.dynamics.dist_per_interval,
                   in.Double("dynamics.dist_per_interval"));
  ASSIGN_OR_RETURN(absl::string_view steering, in.Value("dynamics.steering"));
  if (steering == "seed") {
    s.dynamics.steering = SteeringModel::kSeed;
  } else if (steering == "ackermann") {
    s.dynamics.steering = SteeringModel::kAckermann;
  } else {
    return absl::DataLossError("emulator text: unknown steering model");
  }
  ASSIGN_OR_RETURN(s.dynamics.steer_scale, in.Double("dynamics.steer_scale"));
  ASSIGN_OR_RETURN(s.dynamics.wheelbase, in.Double("dynamics.wheelbase"));
  ASSIGN_OR_RETURN(s.dynamics.max_steer, in.Double("dynamics.max_steer"));
  ASSIGN_OR_RETURN(s.dynamics.vehicle_width,
                   in.Double("dynamics.vehicle_width"));
  ASSIGN_OR_RETURN(s.zero_angle_probability,
                   in.Double("zero_angle_probability"));
  EmulatorEncoding encoding;
  NetworkWeights net;
  if (version >= kEncodingVersion) {
    ASSIGN_OR_RETURN(absl::string_view form, in.Value("encoding.form"));
    ASSIGN_OR_RETURN(encoding.form, ParseForm(form));
    ASSIGN_OR_RETURN(encoding.heading_cos_sin,
                     in.Bool("encoding.heading_cos_sin"));
    ASSIGN_OR_RETURN(encoding.relative_obstacles,
                     in.Bool("encoding.relative_obstacles"));
    ASSIGN_OR_RETURN(encoding.straight_flag, in.Bool("encoding.straight_flag"));
  }
  if (version >= kFlagsVersion) {
    ASSIGN_OR_RETURN(encoding.wall_flags, in.Bool("encoding.wall_flags"));
    ASSIGN_OR_RETURN(encoding.obstacle_flags,
                     in.Bool("encoding.obstacle_flags"));
  }
  ASSIGN_OR_RETURN(net.num_inputs, in.Int("network.num_inputs"));
  ASSIGN_OR_RETURN(net.hidden_units, in.Int("network.hidden_units"));
  if (version >= kEncodingVersion) {
    ASSIGN_OR_RETURN(net.hidden_layers, in.Int("network.hidden_layers"));
  }
  ASSIGN_OR_RETURN(net.num_outputs, in.Int("network.num_outputs"));
  ASSIGN_OR_RETURN(int count, in.Int("weights"));
  if (count < 0 || count > 100000000) {
    return absl::DataLossError("emulator text: bad weight count");
  }
  net.weights.resize(count);
  for (int i = 0; i < count; ++i) {
    ASSIGN_OR_RETURN(absl::string_view line, in.Line());
    ASSIGN_OR_RETURN(net.weights[i], in.ParseDouble(line));
  }
  std::string metadata;
  const bool has_metadata = version >= kVersion && !in.AtEnd();
  if (has_metadata) {
    ASSIGN_OR_RETURN(const int length, in.Int("metadata"));
    if (length < 0 || length > kMaxMetadataBytes) {
      return absl::DataLossError(
          absl::StrFormat("emulator text: metadata: bad length %d (at most %d)",
                          length, kMaxMetadataBytes));
    }
    ASSIGN_OR_RETURN(absl::string_view bytes, in.Bytes(length, "metadata"));
    metadata = std::string(bytes);
  }
  if (!in.AtEnd()) {
    return absl::DataLossError(
        absl::StrCat("emulator text: unexpected text after ",
                     has_metadata ? "metadata" : "weights"));
  }
  return Create(std::move(s), encoding, std::move(net), std::move(metadata));
}

}  // namespace roboemu
