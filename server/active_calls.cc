#include "server/active_calls.h"

namespace roboemu::server {
namespace {

// Lives as long as its call: gRPC destroys a call's interceptors with it.
class CountingInterceptor : public grpc::experimental::Interceptor {
 public:
  explicit CountingInterceptor(ActiveCalls* calls) : calls_(calls) {
    calls_->Begin();
  }
  ~CountingInterceptor() override { calls_->End(); }

  void Intercept(
      grpc::experimental::InterceptorBatchMethods* methods) override {
    methods->Proceed();
  }

 private:
  ActiveCalls* const calls_;  // Not owned.
};

}  // namespace

void ActiveCalls::Begin() {
  absl::MutexLock lock(&mu_);
  ++count_;
}

void ActiveCalls::End() {
  absl::MutexLock lock(&mu_);
  if (--count_ == 0) idle_cv_.SignalAll();
}

int ActiveCalls::count() {
  absl::MutexLock lock(&mu_);
  return count_;
}

bool ActiveCalls::WaitUntilIdle(absl::Time deadline) {
  absl::MutexLock lock(&mu_);
  while (count_ > 0) {
    if (idle_cv_.WaitWithDeadline(&mu_, deadline)) break;
  }
  return count_ == 0;
}

grpc::experimental::Interceptor*
ActiveCallsInterceptorFactory::CreateServerInterceptor(
    grpc::experimental::ServerRpcInfo*) {
  return new CountingInterceptor(calls_);
}

}  // namespace roboemu::server
