// LISTEN/NOTIFY for PostgresJobStore: one session of its own that listens
// on the channels somebody subscribed to and runs their callbacks when a
// notification arrives.
#ifndef ROBOEMU_SERVER_POSTGRES_LISTENER_H_
#define ROBOEMU_SERVER_POSTGRES_LISTENER_H_

#include <atomic>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <thread>

#include "absl/base/thread_annotations.h"
#include "absl/status/statusor.h"
#include "absl/synchronization/mutex.h"
#include "absl/time/time.h"
#include "server/job_store.h"
#include "server/postgres_connection.h"

namespace roboemu::server {

// Thread-safe. A notification that arrives while the session is being
// reconnected is lost; subscribers poll as well, so they only see it late.
class PgListener {
 public:
  // Takes over `connection` and starts its thread.
  explicit PgListener(std::unique_ptr<PgConnection> connection);
  // Stops the thread; every subscription must be gone.
  ~PgListener();
  PgListener(const PgListener&) = delete;
  PgListener& operator=(const PgListener&) = delete;

  // Calls `on_change` (on the listener's thread) for each notification on
  // `channel` until the returned subscription is destroyed. Returns once
  // the session listens, so that no NOTIFY committed after it is missed
  // (or after `wait` if the session is down).
  std::unique_ptr<JobStore::Subscription> Subscribe(
      const std::string& channel, std::function<void()> on_change,
      absl::Duration wait = absl::Seconds(2)) ABSL_LOCKS_EXCLUDED(mu_);

 private:
  class Handle;
  struct Channel {
    std::map<int64_t, std::function<void()>> callbacks;
    bool listening = false;  // the session has run LISTEN for it
  };

  void Unsubscribe(const std::string& channel, int64_t key)
      ABSL_LOCKS_EXCLUDED(mu_);
  void Loop();
  // Runs the LISTENs and UNLISTENs the channels need; false if the
  // session failed.
  bool SyncChannels() ABSL_LOCKS_EXCLUDED(mu_);
  // Reconnects (a pause first if that fails); every channel must then be
  // listened to anew.
  void Restart() ABSL_LOCKS_EXCLUDED(mu_);
  // Runs the callbacks of `channel`.
  void Dispatch(const std::string& channel) ABSL_LOCKS_EXCLUDED(mu_);

  // Used by the listener's thread alone.
  const std::unique_ptr<PgConnection> connection_;
  std::atomic<bool> stop_{false};

  absl::Mutex mu_;
  absl::CondVar synced_;  // a SyncChannels pass finished
  int64_t next_key_ ABSL_GUARDED_BY(mu_) = 0;
  uint64_t syncs_ ABSL_GUARDED_BY(mu_) = 0;
  std::map<std::string, Channel> channels_ ABSL_GUARDED_BY(mu_);

  std::thread thread_;  // last: starts after the members above exist
};

}  // namespace roboemu::server

#endif  // ROBOEMU_SERVER_POSTGRES_LISTENER_H_
