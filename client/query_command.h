// `roboemu query ID`: evaluates a model on the server for one pose
// (--pose, --obstacle), one control (--control) or a CSV of inputs
// (--input, the header of `roboemu simulate`), optionally with Jacobians.
#ifndef ROBOEMU_CLIENT_QUERY_COMMAND_H_
#define ROBOEMU_CLIENT_QUERY_COMMAND_H_

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "client/connection.h"
#include "client/stubs.h"
#include "core/base/eigen.h"
#include "roboemu/v1/emulators.pb.h"

namespace roboemu::client {

// Flag storage of `roboemu query`; must outlive parsing and running.
struct QueryOptions : IdCommandOptions {
  std::string pose_text;                    // --pose x,y,theta
  std::vector<std::string> obstacle_texts;  // --obstacle x,y,theta (each)
  std::string control_text;                 // --control go,turn,angle
  std::string input;                        // --input: CSV path or "-"
  std::string output = "-";                 // --output: CSV path or "-"
  bool jacobian = false;                    // --jacobian
};

// Registers `query ID` and its flags on `app`, bound to `options`.
void AddQueryCommand(CLI::App* app, QueryOptions* options);

// Writes the outputs as CSV (a QueryResponse with --json). Returns 0; 2 for
// a usage error (not exactly one of --pose, --control, --input; a bad
// number or CSV; inputs that do not fit the model); 1 for an error of the
// server or the connection.
int RunQueryCommand(const QueryOptions& options);

// Queries `inputs` (rows x model.num_inputs()) in batches of the packed
// layout, each by one unary Query if its answer is small, else by
// QueryStream (so any number of rows works with the default 4 MB
// limits); fills `outputs`
// (rows x num_outputs) and, with `jacobian`, `jac` (rows x num_outputs *
// num_inputs, row-major per input row). Errors: the server's, or Internal
// for a response of the wrong shape.
absl::Status QueryRows(const RemoteFlags& flags, const Stubs& stubs,
                       const v1::Model& model, const MatrixXd& inputs,
                       bool jacobian, MatrixXd* outputs, MatrixXd* jac);

// The query CSV's output header: model.output_names() (+ d<out>/d<in>
// columns with jacobians). Exposed for tests.
std::vector<std::string> QueryOutputHeader(const v1::Model& model,
                                           bool jacobian);

}  // namespace roboemu::client

#endif  // ROBOEMU_CLIENT_QUERY_COMMAND_H_
