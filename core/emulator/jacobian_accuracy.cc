#include "core/emulator/jacobian_accuracy.h"

#include <cmath>
#include <limits>
#include <memory>
#include <numeric>
#include <utility>

#include "absl/strings/str_format.h"
#include "core/base/random.h"
#include "core/base/status_macros.h"
#include "core/emulator/patterns.h"

namespace roboemu {
namespace {

// A one-sided difference over jump_margin may differ from the central one
// by this fraction of a typical derivative (curvature) and still count as
// smooth; a jump of the reading within the margin changes it by the jump
// over the margin, orders of magnitude more.
constexpr double kSmoothTolerance = 0.05;

absl::Status ValidateOptions(const JacobianAccuracyOptions& o) {
  if (o.points < 1 || o.points > 1'000'000) {
    return absl::InvalidArgumentError(absl::StrFormat(
        "options.points: must be in [1, 1000000], got %d", o.points));
  }
  if (!(o.step > 0.0 && o.step <= 1e-2)) {
    return absl::InvalidArgumentError(
        absl::StrFormat("options.step: must be in (0, 0.01], got %g", o.step));
  }
  if (!(o.jump_margin > 0.0 && o.jump_margin <= 1.0)) {
    return absl::InvalidArgumentError(absl::StrFormat(
        "options.jump_margin: must be in (0, 1], got %g", o.jump_margin));
  }
  return absl::OkStatus();
}

std::vector<int> PoseInputs(const EmulatorSpec& spec) {
  if (spec.kind == EmulatorKind::kDynamics) return {2};  // the angle
  std::vector<int> inputs(NumInputs(spec));
  std::iota(inputs.begin(), inputs.end(), 0);
  return inputs;
}

// The model's outputs at `inputs` with row `row` moved by `offset`. The
// dynamics model accepts its controls only in their ranges (the angle in
// [0, max_steer]): moved values are clamped there, and ModelDerivative
// never compares the points that needed it.
absl::Status MovedOutputs(const EmulatorSpec& spec,
                          const EmulatorPatternSource& source,
                          const Eigen::Ref<const MatrixXd>& inputs, int row,
                          double offset, MatrixXd* outputs) {
  MatrixXd moved = inputs;
  moved.row(row).array() += offset;
  if (spec.kind == EmulatorKind::kDynamics) {
    moved.row(row) = moved.row(row)
                         .cwiseMax(source.input_scaling().lo()(row))
                         .cwiseMin(source.input_scaling().hi()(row));
  }
  return ComputeModelOutputs(spec, moved, outputs);
}

// Central differences of the model by input `row` at physical `inputs`
// (num_inputs x P): *derivative (num_outputs x P); with `smooth` non-null
// also whether each reading is smooth within the margin.
absl::Status ModelDerivative(const EmulatorSpec& spec,
                             const EmulatorPatternSource& source,
                             const Eigen::Ref<const MatrixXd>& inputs, int row,
                             const JacobianAccuracyOptions& options,
                             MatrixXd* derivative, Eigen::ArrayXXi* smooth) {
  const double range =
      source.input_scaling().hi()(row) - source.input_scaling().lo()(row);
  const double h = options.step * range;
  MatrixXd up, down;
  RETURN_IF_ERROR(MovedOutputs(spec, source, inputs, row, h, &up));
  RETURN_IF_ERROR(MovedOutputs(spec, source, inputs, row, -h, &down));
  *derivative = (up - down) / (2.0 * h);
  if (smooth == nullptr) return absl::OkStatus();
  const double m = options.jump_margin;
  MatrixXd here, right, left;
  RETURN_IF_ERROR(ComputeModelOutputs(spec, inputs, &here));
  RETURN_IF_ERROR(MovedOutputs(spec, source, inputs, row, m, &right));
  RETURN_IF_ERROR(MovedOutputs(spec, source, inputs, row, -m, &left));
  const VectorXd out_range =
      source.output_scaling().hi() - source.output_scaling().lo();
  const double lo = source.input_scaling().lo()(row);
  const double hi = source.input_scaling().hi()(row);
  smooth->resize(derivative->rows(), derivative->cols());
  for (Eigen::Index p = 0; p < derivative->cols(); ++p) {
    const bool clamped = spec.kind == EmulatorKind::kDynamics &&
                         (inputs(row, p) - m < lo || inputs(row, p) + m > hi);
    for (Eigen::Index o = 0; o < derivative->rows(); ++o) {
      const double d = (*derivative)(o, p);
      const double allowed =
          kSmoothTolerance * (std::abs(d) + out_range(o) / range);
      const double slope_right = (right(o, p) - here(o, p)) / m;
      const double slope_left = (here(o, p) - left(o, p)) / m;
      (*smooth)(o, p) = !clamped && std::isfinite(d) &&
                        std::abs(slope_right - d) <= allowed &&
                        std::abs(slope_left - d) <= allowed;
    }
  }
  return absl::OkStatus();
}

}  // namespace

absl::StatusOr<JacobianAccuracy> MeasureJacobianAccuracy(
    const EmulatorSpec& spec, const JacobianFunction& jacobian,
    const JacobianAccuracyOptions& options) {
  RETURN_IF_ERROR(ValidateOptions(options));
  ASSIGN_OR_RETURN(std::unique_ptr<EmulatorPatternSource> source,
                   EmulatorPatternSource::Create(spec));
  Rng rng(options.seed);
  MatrixXd inputs, targets;
  source->DrawPhysical(options.points, rng, &inputs, &targets);
  std::vector<MatrixXd> jacobians;
  RETURN_IF_ERROR(jacobian(inputs.transpose(), &jacobians));
  const int outputs = NumOutputs(spec);
  if (static_cast<int>(jacobians.size()) != inputs.cols()) {
    return absl::InternalError(absl::StrFormat(
        "jacobian: %d matrices for %d rows", jacobians.size(), inputs.cols()));
  }
  JacobianAccuracy result;
  result.inputs = PoseInputs(spec);
  const VectorXd in_range =
      source->input_scaling().hi() - source->input_scaling().lo();
  const VectorXd out_range =
      source->output_scaling().hi() - source->output_scaling().lo();
  VectorXd error2 = VectorXd::Zero(outputs);
  VectorXd model2 = VectorXd::Zero(outputs);
  MatrixXd derivative;
  Eigen::ArrayXXi smooth;
  for (int i : result.inputs) {
    RETURN_IF_ERROR(ModelDerivative(spec, *source, inputs, i, options,
                                    &derivative, &smooth));
    for (Eigen::Index p = 0; p < inputs.cols(); ++p) {
      for (int o = 0; o < outputs; ++o) {
        if (!smooth(o, p)) {
          ++result.skipped;
          continue;
        }
        // d scaled output / d scaled input. The difference first: equal
        // derivatives give exactly 0.
        const double scale = in_range(i) / out_range(o);
        const double model = derivative(o, p) * scale;
        const double error = (jacobians[p](o, i) - derivative(o, p)) * scale;
        error2(o) += error * error;
        model2(o) += model * model;
        ++result.compared;
      }
    }
  }
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  result.relative_rms_error.resize(outputs);
  for (int o = 0; o < outputs; ++o) {
    result.relative_rms_error(o) =
        model2(o) > 0.0 ? std::sqrt(error2(o) / model2(o)) : kNaN;
  }
  result.overall =
      model2.sum() > 0.0 ? std::sqrt(error2.sum() / model2.sum()) : kNaN;
  return result;
}

absl::StatusOr<JacobianAccuracy> MeasureJacobianAccuracy(
    const TrainedEmulator& emulator, const JacobianAccuracyOptions& options) {
  return MeasureJacobianAccuracy(
      emulator.spec(),
      [&emulator](const Eigen::Ref<const MatrixXd>& inputs,
                  std::vector<MatrixXd>* jacobians) {
        MatrixXd outputs;
        return emulator.Query(inputs, &outputs, jacobians);
      },
      options);
}

JacobianFunction ModelJacobianFunction(const EmulatorSpec& spec,
                                       const JacobianAccuracyOptions& options) {
  return [spec, options](const Eigen::Ref<const MatrixXd>& rows,
                         std::vector<MatrixXd>* jacobians) -> absl::Status {
    ASSIGN_OR_RETURN(std::unique_ptr<EmulatorPatternSource> source,
                     EmulatorPatternSource::Create(spec));
    const MatrixXd inputs = rows.transpose();
    jacobians->assign(inputs.cols(),
                      MatrixXd::Zero(NumOutputs(spec), NumInputs(spec)));
    MatrixXd derivative;
    for (int i : PoseInputs(spec)) {
      RETURN_IF_ERROR(ModelDerivative(spec, *source, inputs, i, options,
                                      &derivative, nullptr));
      for (Eigen::Index p = 0; p < inputs.cols(); ++p) {
        (*jacobians)[p].col(i) = derivative.col(p);
      }
    }
    return absl::OkStatus();
  };
}

}  // namespace roboemu
