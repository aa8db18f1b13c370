// A trained controller as a stored model: the Controller and the task it
// was trained for, in a portable, checksummed text form.
#ifndef ROBOEMU_CORE_CONTROLLER_CONTROLLER_MODEL_H_
#define ROBOEMU_CORE_CONTROLLER_CONTROLLER_MODEL_H_

#include <memory>
#include <string>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "core/controller/controller.h"

namespace roboemu {

// The first line of every controller text; no emulator text starts so.
inline constexpr absl::string_view kControllerTextMagic =
    "roboemu-controller 1";

// Immutable after Create; shared as std::shared_ptr<const ControllerModel>.
class ControllerModel {
 public:
  // Returns InvalidArgument for an empty task name or one with a space or
  // a newline.
  static absl::StatusOr<std::shared_ptr<const ControllerModel>> Create(
      std::string task, Controller controller);

  const std::string& task() const { return task_; }
  const Controller& controller() const { return controller_; }

  // Returns the text form, one item per line:
  //   roboemu-controller 1
  //   task <name>
  //   hidden_units <n>  hidden_layers <n>  num_sensors <n>
  //   sensor_range <a>  max_steer <a>  straight_below <a>
  //   weights <count>, then one weight per line (NetworkWeights layout)
  //   checksum <16 hex digits>  FNV-1a 64 of every byte before it
  // Doubles are C99 hex floats ("%a"): Parse gives back the same bits.
  std::string Serialize() const;
  // DataLoss for corrupt or truncated text, InvalidArgument for a
  // well-formed but invalid controller.
  static absl::StatusOr<std::shared_ptr<const ControllerModel>> Parse(
      absl::string_view text);

  // Whether `text` is a controller's text (starts with the magic line).
  static bool IsControllerText(absl::string_view text);

 private:
  ControllerModel(std::string task, Controller controller)
      : task_(std::move(task)), controller_(std::move(controller)) {}

  // Constant after construction.
  std::string task_;
  Controller controller_;
};

}  // namespace roboemu

#endif  // ROBOEMU_CORE_CONTROLLER_CONTROLLER_MODEL_H_
