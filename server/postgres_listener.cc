#include "server/postgres_listener.h"

#include <poll.h>

#include <utility>
#include <vector>

namespace roboemu::server {
namespace {

// How long the thread waits in poll(): the delay before a new
// subscription's LISTEN runs, and the retry period while disconnected.
constexpr int kPollMillis = 20;

}  // namespace

class PgListener::Handle : public JobStore::Subscription {
 public:
  Handle(PgListener* listener, std::string channel, int64_t key)
      : listener_(listener), channel_(std::move(channel)), key_(key) {}
  ~Handle() override { listener_->Unsubscribe(channel_, key_); }

 private:
  PgListener* const listener_;
  const std::string channel_;
  const int64_t key_;
};

PgListener::PgListener(std::unique_ptr<PgConnection> connection)
    : connection_(std::move(connection)), thread_([this] { Loop(); }) {}

PgListener::~PgListener() {
  stop_.store(true);
  thread_.join();
}

std::unique_ptr<JobStore::Subscription> PgListener::Subscribe(
    const std::string& channel, std::function<void()> on_change,
    absl::Duration wait) {
  absl::MutexLock lock(&mu_);
  const int64_t key = next_key_++;
  channels_[channel].callbacks.emplace(key, std::move(on_change));
  // Two passes: one that began before the subscription may have missed it.
  const uint64_t target = syncs_ + 2;
  const absl::Time deadline = absl::Now() + wait;
  while (syncs_ < target && !channels_[channel].listening) {
    if (synced_.WaitWithDeadline(&mu_, deadline)) break;
  }
  return std::make_unique<Handle>(this, channel, key);
}

void PgListener::Unsubscribe(const std::string& channel, int64_t key) {
  absl::MutexLock lock(&mu_);
  auto it = channels_.find(channel);
  if (it != channels_.end()) it->second.callbacks.erase(key);
}

bool PgListener::SyncChannels() {
  std::vector<std::pair<std::string, bool>> changes;
  {
    absl::MutexLock lock(&mu_);
    for (auto it = channels_.begin(); it != channels_.end();) {
      const bool wanted = !it->second.callbacks.empty();
      if (wanted != it->second.listening) {
        changes.emplace_back(it->first, wanted);
      }
      if (!wanted && !it->second.listening) {
        it = channels_.erase(it);
      } else {
        ++it;
      }
    }
  }
  bool ok = true;
  for (const auto& [channel, listen] : changes) {
    if (!connection_->Listen(channel, listen).ok()) {
      ok = false;
      break;
    }
    absl::MutexLock lock(&mu_);
    auto it = channels_.find(channel);
    if (it != channels_.end()) it->second.listening = listen;
  }
  absl::MutexLock lock(&mu_);
  ++syncs_;
  synced_.SignalAll();
  return ok;
}

void PgListener::Dispatch(const std::string& channel) {
  std::vector<std::function<void()>> callbacks;
  {
    absl::MutexLock lock(&mu_);
    auto it = channels_.find(channel);
    if (it == channels_.end()) return;
    for (const auto& [key, callback] : it->second.callbacks) {
      callbacks.push_back(callback);
    }
  }
  for (const auto& callback : callbacks) callback();
}

void PgListener::Restart() {
  if (!connection_->Reconnect()) {
    poll(nullptr, 0, kPollMillis * 10);
    return;
  }
  absl::MutexLock lock(&mu_);
  for (auto& [name, channel] : channels_) channel.listening = false;
}

void PgListener::Loop() {
  while (!stop_.load()) {
    if (!SyncChannels() || connection_->Socket() < 0) {
      Restart();
      continue;
    }
    pollfd fd = {connection_->Socket(), POLLIN, 0};
    // Read even after a timeout: a LISTEN's reply may have carried
    // notifications that libpq queued without the socket staying readable.
    poll(&fd, 1, kPollMillis);
    absl::StatusOr<std::vector<std::string>> channels =
        connection_->ReadNotifications();
    if (!channels.ok()) {
      Restart();
      continue;
    }
    for (const std::string& channel : *channels) Dispatch(channel);
  }
}

}  // namespace roboemu::server
