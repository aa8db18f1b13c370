// Runs training jobs from the JobStore's queue: a bounded number at once
// per replica, every state change persisted to the store and fenced by the
// job's attempt, so replicas sharing a store run each job once.
#ifndef ROBOEMU_SERVER_JOB_MANAGER_H_
#define ROBOEMU_SERVER_JOB_MANAGER_H_

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "absl/base/thread_annotations.h"
#include "absl/container/flat_hash_map.h"
#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/synchronization/mutex.h"
#include "absl/time/time.h"
#include "core/base/thread_pool.h"
#include "core/emulator/emulator_spec.h"
#include "core/training/trainer.h"
#include "roboemu/v1/trainer.pb.h"
#include "server/curve_writer.h"
#include "server/id_generator.h"
#include "server/job_store.h"
#include "server/metrics.h"
#include "server/resolved_job.h"

namespace roboemu::server {

// Largest StartJobRequest accepted, serialized: the stored request is part
// of every view of its job, so this bounds a Job message.
inline constexpr size_t kMaxStartJobRequestBytes = 64 << 10;

// The training function a job runs: TrainEmulator on the job's spec,
// encoding and options in production (DefaultTrainFunction()), a fake in
// tests. `hooks` carries the progress and checkpoint callbacks, the stop flag
// and, for a resumed job, the checkpoint to continue from.
using TrainFunction = std::function<absl::StatusOr<TrainingResult>(
    const ResolvedJob& job, ThreadPool* pool, const TrainingHooks& hooks)>;

// Returns TrainEmulator for an emulator job, TrainControllerJob through the
// models of `models` for a controller job (default_train.cc).
TrainFunction DefaultTrainFunction(EmulatorLookup models);

// Job states: QUEUED -> RUNNING -> SUCCEEDED | STOPPED | FAILED; QUEUED ->
// STOPPED; RUNNING -> INTERRUPTED at Shutdown, and when found RUNNING in the
// store at Create (a previous process died); INTERRUPTED -> QUEUED by
// Resume, from the job's checkpoint or, without one, from cycle 0 with its
// curve reset. Queued jobs lose nothing to a shutdown: they stay QUEUED in
// the store and the next process runs them (in submission order). Jobs that
// end SUCCEEDED or STOPPED after running publish their best weights as a
// model in the same store transaction, which also drops the checkpoint; an
// INTERRUPTED job keeps its checkpoint and publishes none.
//
// Every job event (queued, started, checkpoint, resumed, finished, failed)
// is one structured stderr line (server/log.h).
//
// The queue is the store's: Submit stores a QUEUED job and each of the
// max_running_jobs runner threads claims the oldest queued job
// (JobStore::ClaimNextQueuedJob), whichever replica queued it. A heartbeat
// thread renews the lease of every job this replica runs, sees stop
// requests made on other replicas, records the replica as alive, and
// requeues the jobs whose lease expired (their replica died): they continue
// from their checkpoint, or from cycle 0 with their curve reset. A run whose
// lease was lost (its job requeued meanwhile) stops without writing; its
// writes are fenced anyway.
//
// With `shared_store` false (one process owns the store) the rules above
// for start-up and shutdown apply: RUNNING jobs found at Create are
// INTERRUPTED, and Shutdown interrupts the running ones. With
// `shared_store` true other replicas may be running those jobs: Create
// leaves the store as it is (only expired leases are taken over), and
// Shutdown hands its running jobs back to the queue (lease dropped), so
// another replica continues them. Either way queued jobs stay QUEUED.
//
// Runner threads are the manager's own; the compute pool is shared and not
// owned. Watchers never receive pushed data: they read the curve from the
// store by cursor and wait for the generation counter to change (a store
// subscription bumps it for writes by other replicas), so a slow watcher
// costs the trainer nothing.
//
// Thread-safe.
class JobManager {
 public:
  struct Options {
    // Jobs training at once (runner threads).
    int max_running_jobs = 2;
    // Jobs waiting to run; Submit fails with ResourceExhausted beyond this.
    int max_queued_jobs = 64;
    // Curve points are appended to the store in batches of at most this
    // many, and at least every curve_flush_interval.
    int curve_flush_points = 64;
    absl::Duration curve_flush_interval = absl::Milliseconds(100);
    // Limits on what a client controls, checked by Submit after presets
    // are applied (InvalidArgument naming the field and the limit).
    int max_hidden_units = 4096;
    // Each of training_patterns and test_patterns.
    int max_patterns_per_set = 1000000;
    // Jobs the store may hold, finished or not; Submit fails with
    // ResourceExhausted at this many (deleting jobs frees room).
    int64_t max_stored_jobs = 10000;
    // Curve points kept per job: Submit rejects a job whose max_cycles /
    // report_every exceeds it (InvalidArgument naming options.report_every)
    // and the runner stops persisting points beyond it.
    int64_t max_curve_points_per_job = 100000;
    // Counts the curve points stored; not owned, may be null.
    Counter* curve_points_written = nullptr;
    // This replica's name in the store (claims, heartbeats); empty picks
    // "replica-<random hex>".
    std::string replica_id;
    // Other processes share the store (see the class comment).
    bool shared_store = false;
    // A claimed job's lease, renewed every `heartbeat`; a replica silent for
    // `lease` loses its jobs to the others.
    absl::Duration lease = absl::Seconds(10);
    absl::Duration heartbeat = absl::Seconds(2);
    // How often idle runners look for jobs other replicas queued (jobs
    // queued here wake them at once).
    absl::Duration queue_poll = absl::Milliseconds(500);
  };

  // What is running now, for ServerStatus.
  struct Activity {
    int running_jobs = 0;
    int queued_jobs = 0;
    // Summed over running jobs: cycles completed in this run divided by the
    // seconds since it started.
    double cycles_per_second = 0.0;
    // Per running job: its id and its share of cycles_per_second.
    std::vector<std::pair<std::string, double>> job_cycles_per_second;
  };

  // Without shared_store, marks the store's RUNNING jobs INTERRUPTED; then
  // starts the runners (which run the QUEUED ones, a FAILED record for one
  // whose request no longer resolves) and the heartbeat.
  // `store` and `pool` are not owned and must outlive the manager.
  static absl::StatusOr<std::unique_ptr<JobManager>> Create(
      const Options& options, JobStore* store, ThreadPool* pool,
      TrainFunction train);

  // Calls Shutdown(absl::Now()).
  ~JobManager();
  JobManager(const JobManager&) = delete;
  JobManager& operator=(const JobManager&) = delete;

  // Validates and queues a job; returns it QUEUED. InvalidArgument naming
  // the field (strings by api/text_fields.h; "request" beyond
  // kMaxStartJobRequestBytes), ResourceExhausted when the queue is full,
  // Unavailable after Shutdown.
  absl::StatusOr<JobRecord> Submit(const v1::StartJobRequest& request)
      ABSL_LOCKS_EXCLUDED(mu_);
  // Stops a job (see the state machine); returns its record after the
  // request: STOPPED if it was queued, still RUNNING if it was running (it
  // stops at its next cycle, or after the next heartbeat of the replica
  // running it), unchanged if finished. NotFound if unknown.
  absl::StatusOr<JobRecord> Stop(absl::string_view id) ABSL_LOCKS_EXCLUDED(mu_);
  // Requeues an INTERRUPTED job under the same id: it continues from its
  // checkpoint's cycle, whose later curve points are dropped, or without a
  // checkpoint starts again from cycle 0 with its curve and figures reset.
  // Returns it QUEUED. FailedPrecondition if the job is not INTERRUPTED,
  // NotFound if unknown, ResourceExhausted when the queue is full,
  // Unavailable after Shutdown.
  absl::StatusOr<JobRecord> Resume(absl::string_view id)
      ABSL_LOCKS_EXCLUDED(mu_);
  // Returns the stored job. NotFound if unknown.
  absl::StatusOr<JobRecord> Get(absl::string_view id) ABSL_LOCKS_EXCLUDED(mu_);
  // Deletes a finished job and its curve. FailedPrecondition while queued
  // or running, NotFound if unknown.
  absl::Status Delete(absl::string_view id) ABSL_LOCKS_EXCLUDED(mu_);
  absl::StatusOr<std::vector<JobRecord>> List(std::optional<v1::JobState> state,
                                              const ListCursor& after,
                                              int limit);
  // Returns stored curve points of a job with cycle >= from_cycle.
  absl::StatusOr<std::vector<CycleReport>> ReadCurve(absl::string_view id,
                                                     int64_t from_cycle,
                                                     int limit);

  // Running jobs are this replica's; queued jobs are the store's.
  Activity CurrentActivity() ABSL_LOCKS_EXCLUDED(mu_);
  const Options& options() const { return options_; }
  const std::string& replica_id() const { return replica_id_; }

  // Bumps generation() whenever another replica writes the job's curve or
  // finishes it, until the returned subscription is destroyed; null if the
  // store has no other writers.
  std::unique_ptr<JobStore::Subscription> FollowOtherReplicas(
      absl::string_view job_id);

  // Returns a counter that grows whenever a curve batch or a job state is
  // persisted.
  uint64_t generation() ABSL_LOCKS_EXCLUDED(mu_);
  // Blocks until generation() != seen, the end of Shutdown() or `timeout`;
  // returns generation().
  uint64_t WaitForUpdate(uint64_t seen, absl::Duration timeout)
      ABSL_LOCKS_EXCLUDED(mu_);

  // Returns true once Shutdown() has begun.
  bool shutting_down() ABSL_LOCKS_EXCLUDED(mu_);

  // Refuses new jobs and leaves the queued ones QUEUED in the store. A
  // running job with checkpoints (options.checkpoint_every) whose next
  // checkpoint is due within half the time to `deadline`, at the speed it
  // has run so far, runs on to that checkpoint; every other running job
  // stops at its next cycle, as do all at `deadline`. Jobs stopped so end
  // INTERRUPTED, resumable from their latest checkpoint (or cycle 0), or
  // with shared_store go back to the queue; a job already asked to stop
  // (Stop) ends STOPPED as usual. Joins the runners. Idempotent.
  void Shutdown(absl::Time deadline) ABSL_LOCKS_EXCLUDED(mu_);

 private:
  // InvalidArgument if `options` exceed options_.max_*.
  absl::Status CheckLimits(const TrainingOptions& options) const;

  struct ActiveJob {
    JobRecord record;
    ResolvedJob resolved;
    // A resumed job's checkpoint and its cycle; empty for a fresh run.
    std::string resume_from;
    int64_t resume_cycle = 0;
    std::atomic<bool> stop{false};
    // The heartbeat found the claim gone: the run must write nothing more.
    std::atomic<bool> lost{false};
    // The last reported cycle (written by the runner, read by
    // CurrentActivity without the runner taking mu_ every cycle).
    std::atomic<int64_t> progress_cycle{0};
    // Set at Shutdown: the checkpoint hook sets `stop` after saving the
    // next checkpoint.
    std::atomic<bool> stop_after_checkpoint{false};
    // Stopped by Shutdown (not by Stop): the run ends INTERRUPTED, or goes
    // back to the queue with shared_store.
    bool interrupted_by_shutdown = false;
    absl::Time run_start = absl::InfinitePast();  // when Run began
  };

  // Wakes a runner: a job was queued.
  void WakeRunnerLocked() ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu_);
  // The job a claim returned, with its resolved request and checkpoint.
  absl::StatusOr<std::shared_ptr<ActiveJob>> LoadJob(
      const JobRecord& record) const;
  // Claims and runs one job; false if there was none to claim.
  bool ClaimAndRun() ABSL_LOCKS_EXCLUDED(mu_);
  // Ends a claimed job that never started training, with `state` and
  // `error`.
  void EndUnstarted(const std::shared_ptr<ActiveJob>& job, v1::JobState state,
                    absl::string_view error) ABSL_LOCKS_EXCLUDED(mu_);
  // At Shutdown: asks `job`, running, to stop now or after its next
  // checkpoint if that is due before `budget` has passed.
  void StopForShutdownLocked(ActiveJob& job, absl::Time now,
                             absl::Duration budget)
      ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu_);
  // Marks the store's RUNNING jobs INTERRUPTED (a previous process's).
  absl::Status InterruptStoredRunningJobs();
  // Hands a claimed job back to the queue: its lease dropped and requeued.
  void Release(const JobRecord& record);
  void HeartbeatLoop() ABSL_LOCKS_EXCLUDED(mu_);
  // One heartbeat: renews the leases, records the replica, requeues
  // expired leases.
  void Beat() ABSL_LOCKS_EXCLUDED(mu_);

  JobManager(const Options& options, JobStore* store, ThreadPool* pool,
             TrainFunction train);
  void RunnerLoop() ABSL_LOCKS_EXCLUDED(mu_);
  // Trains `job`; `record` is this thread's copy of its record.
  void Run(const std::shared_ptr<ActiveJob>& job, JobRecord record)
      ABSL_LOCKS_EXCLUDED(mu_);
  // Stores `data` as the job's checkpoint of `cycle` and logs it; the
  // store's error (logged) if that fails.
  absl::Status SaveCheckpoint(absl::string_view job_id, int64_t attempt,
                              int64_t cycle, const std::string& data);
  // Persists the job's final record (and model) and retires it.
  void Finish(const std::shared_ptr<ActiveJob>& job, JobRecord record,
              const ModelRecord* model) ABSL_LOCKS_EXCLUDED(mu_);
  // Advance generation_ and wake the watchers.
  void Bump() ABSL_LOCKS_EXCLUDED(mu_);
  void BumpLocked() ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu_);
  absl::Time NextCreateTime() ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu_);

  // Constant after construction.
  const Options options_;
  const CurveWriter::Options curve_options_;
  JobStore* const store_;   // Not owned.
  ThreadPool* const pool_;  // Not owned.
  const TrainFunction train_;
  IdGenerator ids_;
  const std::string replica_id_;
  std::vector<std::thread> runners_;
  std::thread heartbeat_;

  // State below is protected by mu_.
  absl::Mutex mu_;
  absl::CondVar work_cv_;      // wakeups_ grew or shutting_down_ was set
  absl::CondVar update_cv_;    // generation_ grew
  absl::CondVar shutdown_cv_;  // shutting_down_ was set
  bool shutting_down_ ABSL_GUARDED_BY(mu_) = false;
  bool joined_ ABSL_GUARDED_BY(mu_) = false;
  uint64_t generation_ ABSL_GUARDED_BY(mu_) = 0;
  absl::Time last_create_time_ ABSL_GUARDED_BY(mu_) = absl::InfinitePast();
  // Jobs queued here since start: a runner that claimed nothing waits for
  // it to change (or for queue_poll).
  uint64_t wakeups_ ABSL_GUARDED_BY(mu_) = 0;
  // The jobs this replica runs.
  absl::flat_hash_map<std::string, std::shared_ptr<ActiveJob>> active_
      ABSL_GUARDED_BY(mu_);
};

}  // namespace roboemu::server

#endif  // ROBOEMU_SERVER_JOB_MANAGER_H_
