// Counts the calls a server has open, so that shutdown can wait for them
// and not for idle client connections (gRPC's own shutdown waits for every
// connection to close until its deadline).
#ifndef ROBOEMU_SERVER_ACTIVE_CALLS_H_
#define ROBOEMU_SERVER_ACTIVE_CALLS_H_

#include <grpcpp/support/server_interceptor.h>

#include "absl/base/thread_annotations.h"
#include "absl/synchronization/mutex.h"
#include "absl/time/time.h"

namespace roboemu::server {

// Thread-safe.
class ActiveCalls {
 public:
  void Begin() ABSL_LOCKS_EXCLUDED(mu_);
  void End() ABSL_LOCKS_EXCLUDED(mu_);
  // Returns the calls open now.
  int count() ABSL_LOCKS_EXCLUDED(mu_);
  // Blocks until no call is open or `deadline`; returns true if none is.
  bool WaitUntilIdle(absl::Time deadline) ABSL_LOCKS_EXCLUDED(mu_);

 private:
  absl::Mutex mu_;
  absl::CondVar idle_cv_;  // count_ reached 0
  int count_ ABSL_GUARDED_BY(mu_) = 0;
};

// Counts every call from its creation to its end on `calls` (not owned; it
// must outlive the server). Install with
// ServerBuilder::experimental().SetInterceptorCreators().
class ActiveCallsInterceptorFactory
    : public grpc::experimental::ServerInterceptorFactoryInterface {
 public:
  explicit ActiveCallsInterceptorFactory(ActiveCalls* calls) : calls_(calls) {}

  grpc::experimental::Interceptor* CreateServerInterceptor(
      grpc::experimental::ServerRpcInfo* info) override;

 private:
  ActiveCalls* const calls_;  // Not owned.
};

}  // namespace roboemu::server

#endif  // ROBOEMU_SERVER_ACTIVE_CALLS_H_
