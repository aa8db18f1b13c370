// `roboemu health`: asks a server's grpc.health.v1.Health/Check whether it
// serves; the probe of deploy/ (Docker HEALTHCHECK, compose, systemd).
#ifndef ROBOEMU_CLIENT_HEALTH_COMMAND_H_
#define ROBOEMU_CLIENT_HEALTH_COMMAND_H_

#include <CLI/CLI.hpp>
#include <string>

#include "client/connection.h"

namespace roboemu::client {

// Flag storage of `roboemu health`; must outlive parsing and running.
struct HealthOptions {
  RemoteFlags flags;
  // --service NAME: the service to ask about; empty is the whole server.
  std::string service;
  CLI::App* command = nullptr;  // set by AddHealthCommand
};

// Registers the `health` subcommand (--server, --timeout, --tls-ca,
// --tls-server-name, --token-file, --json, --service) on `app`.
void AddHealthCommand(CLI::App* app, HealthOptions* options);

// Runs the check within --timeout (connection and call together): prints
// the serving status ("SERVING", or JSON with --json) and returns 0 when it
// is SERVING, 1 otherwise (NOT_SERVING, unreachable, or an error, printed
// as "roboemu: CODE: message").
int RunHealthCommand(const HealthOptions& options);

}  // namespace roboemu::client

#endif  // ROBOEMU_CLIENT_HEALTH_COMMAND_H_
