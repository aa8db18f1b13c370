#include "core/emulator/error_breakdown.h"

#include <cmath>

#include "absl/strings/str_format.h"
#include "core/base/status_macros.h"
#include "core/emulator/patterns.h"

namespace roboemu {
namespace {

// Sensors: marks kNearJump where moving one input by +/- kJumpStep of its
// range changes the scaled reading by more than kJumpThreshold.
absl::Status MarkJumps(const EmulatorSpec& spec,
                       const EmulatorPatternSource& source,
                       const Eigen::Ref<const MatrixXd>& inputs,
                       const MatrixXd& readings, Eigen::MatrixXi* classes) {
  const VectorXd in_lo = source.input_scaling().lo();
  const VectorXd in_hi = source.input_scaling().hi();
  // Scaled reading = physical * 2 / (hi - lo) + offset: only the factor
  // matters for a difference.
  const VectorXd out_per_physical =
      source.output_scaling().PhysicalPerScaled().cwiseInverse();
  MatrixXd moved_readings;
  for (int i = 0; i < inputs.rows(); ++i) {
    for (double sign : {-1.0, 1.0}) {
      MatrixXd moved = inputs;
      moved.row(i).array() += sign * kJumpStep * (in_hi(i) - in_lo(i));
      RETURN_IF_ERROR(ComputeModelOutputs(spec, moved, &moved_readings));
      for (Eigen::Index p = 0; p < inputs.cols(); ++p) {
        for (Eigen::Index o = 0; o < readings.rows(); ++o) {
          const double change =
              std::abs(moved_readings(o, p) - readings(o, p)) *
              out_per_physical(o);
          if (change > kJumpThreshold) {
            (*classes)(o, p) = static_cast<int>(ReadingClass::kNearJump);
          }
        }
      }
    }
  }
  return absl::OkStatus();
}

// Sensors with obstructing vehicles: marks kObstructed (unless already near
// a jump) where the reading differs from the scene without them.
absl::Status MarkObstructed(const EmulatorSpec& spec,
                            const Eigen::Ref<const MatrixXd>& inputs,
                            const MatrixXd& readings,
                            Eigen::MatrixXi* classes) {
  EmulatorSpec alone = spec;
  alone.num_obstacles = 0;
  MatrixXd alone_readings;
  RETURN_IF_ERROR(ComputeModelOutputs(alone, inputs.topRows(NumInputs(alone)),
                                      &alone_readings));
  for (Eigen::Index p = 0; p < inputs.cols(); ++p) {
    for (Eigen::Index o = 0; o < readings.rows(); ++o) {
      if ((*classes)(o, p) == static_cast<int>(ReadingClass::kRest) &&
          alone_readings(o, p) != readings(o, p)) {
        (*classes)(o, p) = static_cast<int>(ReadingClass::kObstructed);
      }
    }
  }
  return absl::OkStatus();
}

}  // namespace

absl::StatusOr<Eigen::MatrixXi> ClassifyReadings(
    const EmulatorSpec& spec, const Eigen::Ref<const MatrixXd>& inputs) {
  ASSIGN_OR_RETURN(std::unique_ptr<EmulatorPatternSource> source,
                   EmulatorPatternSource::Create(spec));
  if (inputs.rows() != NumInputs(spec)) {
    return absl::InvalidArgumentError(absl::StrFormat(
        "inputs: must have %d rows, got %d", NumInputs(spec), inputs.rows()));
  }
  Eigen::MatrixXi classes = Eigen::MatrixXi::Constant(
      NumOutputs(spec), inputs.cols(), static_cast<int>(ReadingClass::kRest));
  if (spec.kind == EmulatorKind::kDynamics) {
    // Row 2 is the angle; the movement jumps between angle 0 and the
    // smallest positive angles.
    for (Eigen::Index p = 0; p < inputs.cols(); ++p) {
      if (inputs(2, p) > 0 && inputs(2, p) < kSmallAngle) {
        classes.col(p).setConstant(static_cast<int>(ReadingClass::kNearJump));
      }
    }
    return classes;
  }
  MatrixXd readings;
  RETURN_IF_ERROR(ComputeModelOutputs(spec, inputs, &readings));
  RETURN_IF_ERROR(MarkJumps(spec, *source, inputs, readings, &classes));
  if (spec.num_obstacles > 0) {
    RETURN_IF_ERROR(MarkObstructed(spec, inputs, readings, &classes));
  }
  return classes;
}

absl::StatusOr<ErrorBreakdown> BreakDownError(
    const Eigen::Ref<const Eigen::MatrixXi>& classes,
    const Eigen::Ref<const MatrixXd>& scaled_targets,
    const Eigen::Ref<const MatrixXd>& scaled_outputs) {
  if (scaled_targets.rows() != classes.rows() ||
      scaled_targets.cols() != classes.cols() ||
      scaled_outputs.rows() != classes.rows() ||
      scaled_outputs.cols() != classes.cols()) {
    return absl::InvalidArgumentError(absl::StrFormat(
        "error breakdown: classes are %dx%d, targets %dx%d, outputs %dx%d",
        classes.rows(), classes.cols(), scaled_targets.rows(),
        scaled_targets.cols(), scaled_outputs.rows(), scaled_outputs.cols()));
  }
  ErrorBreakdown b;
  std::array<double, kNumReadingClasses> count{}, squared{};
  for (Eigen::Index p = 0; p < classes.cols(); ++p) {
    for (Eigen::Index o = 0; o < classes.rows(); ++o) {
      const int c = classes(o, p);
      if (c < 0 || c >= kNumReadingClasses) {
        return absl::InvalidArgumentError(absl::StrFormat(
            "error breakdown: class %d of reading (%d, %d) out of range", c, o,
            p));
      }
      const double e = scaled_targets(o, p) - scaled_outputs(o, p);
      count[c] += 1;
      squared[c] += e * e;
    }
  }
  b.readings = classes.size();
  for (double s : squared) b.sum_squared_error += s;
  for (int c = 0; c < kNumReadingClasses; ++c) {
    if (b.readings > 0) b.reading_share[c] = count[c] / b.readings;
    if (b.sum_squared_error > 0) {
      b.error_share[c] = squared[c] / b.sum_squared_error;
    }
  }
  return b;
}

absl::StatusOr<ErrorBreakdown> ComputeErrorBreakdown(
    const EmulatorSpec& spec, const Eigen::Ref<const MatrixXd>& inputs,
    const Eigen::Ref<const MatrixXd>& targets,
    const Eigen::Ref<const MatrixXd>& outputs) {
  ASSIGN_OR_RETURN(std::unique_ptr<EmulatorPatternSource> source,
                   EmulatorPatternSource::Create(spec));
  ASSIGN_OR_RETURN(Eigen::MatrixXi classes, ClassifyReadings(spec, inputs));
  if (targets.rows() != source->num_outputs() ||
      outputs.rows() != source->num_outputs()) {
    return absl::InvalidArgumentError(absl::StrFormat(
        "error breakdown: targets and outputs must have %d rows, got %d, %d",
        source->num_outputs(), targets.rows(), outputs.rows()));
  }
  return BreakDownError(classes, source->output_scaling().ToScaled(targets),
                        source->output_scaling().ToScaled(outputs));
}

}  // namespace roboemu
