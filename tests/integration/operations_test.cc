// Operations and reliability against the real binaries:
// resume after kill -9, kill -9 while jobs finish and publish models, bad
// store paths at start-up, and `roboemu status`.
#include <grpcpp/client_context.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <memory>
#include <regex>
#include <set>
#include <string>
#include <vector>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/time/clock.h"
#include "client/human_units.h"
#include "core/base/random.h"
#include "core/emulator/trained_emulator.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "roboemu/v1/emulators.grpc.pb.h"
#include "roboemu/v1/trainer.grpc.pb.h"
#include "server/sqlite_job_store.h"
#include "tests/testing/cli_runner.h"
#include "tests/testing/grpc_matchers.h"
#include "tests/testing/rpc_requests.h"
#include "tests/testing/server_process.h"
#include "tests/testing/status_matchers.h"
#include "tests/testing/temp_dir.h"
#include "tests/testing/trainer_calls.h"

namespace roboemu::testing {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;
using ::testing::SizeIs;

// Sum of the sizes of the files that exist.
int64_t FileBytes(const std::vector<std::string>& files) {
  int64_t total = 0;
  for (const std::string& file : files) {
    std::error_code error;
    const std::uintmax_t size = std::filesystem::file_size(file, error);
    if (!error) total += static_cast<int64_t>(size);
  }
  return total;
}

server::SqliteJobStore::Options StoreAt(const std::string& path) {
  server::SqliteJobStore::Options options;
  options.path = path;
  return options;
}

bool Finished(v1::JobState state) {
  return state == v1::JOB_STATE_SUCCEEDED || state == v1::JOB_STATE_STOPPED ||
         state == v1::JOB_STATE_FAILED || state == v1::JOB_STATE_INTERRUPTED;
}

// An en1v4 job (3-H-34 sensors emulator, batch gradient descent); one
// report per cycle unless it runs "forever".
v1::StartJobRequest SensorsJob(int64_t cycles, uint64_t seed, int patterns,
                               int64_t checkpoint_every = 0) {
  v1::StartJobRequest request;
  request.set_preset("en1v4");
  v1::TrainingOptions* options = request.mutable_options();
  options->set_hidden_units(10);
  options->set_training_patterns(patterns);
  options->set_test_patterns(100);
  options->set_max_cycles(cycles);
  options->set_report_every(cycles > 100000 ? 1000 : 1);
  options->set_seed(seed);
  if (checkpoint_every > 0) options->set_checkpoint_every(checkpoint_every);
  return request;
}

class OperationsTest : public ::testing::Test {
 protected:
  void StartServer(std::vector<std::string> flags) {
    flags_ = flags;
    auto process =
        ServerProcess::Start(ROBOEMU_SERVER_BINARY, db(), dir_.path(), flags_);
    ASSERT_THAT(process, IsOk());
    process_ = *std::move(process);
    address_ = absl::StrCat("127.0.0.1:", process_->port());
    trainer_ = v1::Trainer::NewStub(process_->channel());
    emulators_ = v1::Emulators::NewStub(process_->channel());
  }

  // SIGKILL (no shutdown path runs), reap, start again on the same store.
  void KillAndRestart() {
    trainer_.reset();
    emulators_.reset();
    ASSERT_EQ(kill(process_->pid(), SIGKILL), 0);
    process_.reset();  // reaps it
    ASSERT_NO_FATAL_FAILURE(StartServer(flags_));
  }

  std::string db() const { return dir_.File("roboemu.db"); }

  // `roboemu ARGS --server ADDR --timeout 10`.
  CliResult Cli(std::vector<std::string> args) {
    args.insert(args.end(), {"--server", address_, "--timeout", "10"});
    CliOptions options;
    options.timeout = absl::Seconds(30);
    return RunCli(args, options);
  }

  std::string Start(const v1::StartJobRequest& request) {
    return StartJob(trainer_.get(), request);
  }

  v1::Job Get(const std::string& id) { return GetJob(trainer_.get(), id); }

  // Polls GetJob every 10 ms until `done` or the deadline.
  v1::Job WaitUntil(const std::string& id,
                    const std::function<bool(const v1::Job&)>& done,
                    absl::Duration timeout = absl::Seconds(60)) {
    return testing::WaitUntil(trainer_.get(), id, done, timeout);
  }

  v1::Job WaitFinished(const std::string& id) {
    return WaitUntil(id, [](const v1::Job& j) { return Finished(j.state()); });
  }

  // Starts `request`, SIGKILLs the server once the job is past cycle
  // `every` and starts the server again; the job, INTERRUPTED, goes to
  // *interrupted. The curve up to a checkpoint is flushed before it and the
  // checkpoint is stored before the next report, so cycles > every means
  // one is stored.
  void StartAndKillAfterACheckpoint(const v1::StartJobRequest& request,
                                    int64_t every, v1::Job* interrupted) {
    const std::string id = Start(request);
    const v1::Job before = WaitUntil(id, [every](const v1::Job& j) {
      return j.cycles() > every || Finished(j.state());
    });
    ASSERT_EQ(before.state(), v1::JOB_STATE_RUNNING)
        << "the job must still be training at the kill: make it longer";
    ASSERT_NO_FATAL_FAILURE(KillAndRestart());
    *interrupted = Get(id);
    ASSERT_EQ(interrupted->state(), v1::JOB_STATE_INTERRUPTED)
        << interrupted->ShortDebugString();
  }

  // Runs `request` again, uninterrupted, beside the resumed job `id`; both
  // must succeed.
  void FinishBesideAReference(const std::string& id,
                              const v1::StartJobRequest& request,
                              v1::Job* resumed, v1::Job* reference) {
    const std::string reference_id = Start(request);
    *resumed = WaitFinished(id);
    *reference = WaitFinished(reference_id);
    ASSERT_EQ(resumed->state(), v1::JOB_STATE_SUCCEEDED)
        << resumed->ShortDebugString();
    ASSERT_EQ(reference->state(), v1::JOB_STATE_SUCCEEDED)
        << reference->ShortDebugString();
  }

  std::vector<v1::Job> ListJobs() {
    grpc::ClientContext context;
    v1::ListJobsRequest request;
    request.set_page_size(1000);
    v1::ListJobsResponse response;
    EXPECT_THAT(Rpc(trainer_->ListJobs(&context, request, &response)), IsOk());
    EXPECT_TRUE(response.next_page_token().empty());
    return {response.jobs().begin(), response.jobs().end()};
  }

  std::vector<v1::Model> ListModels() {
    grpc::ClientContext context;
    v1::ListModelsRequest request;
    request.set_page_size(1000);
    v1::ListModelsResponse response;
    EXPECT_THAT(Rpc(emulators_->ListModels(&context, request, &response)),
                IsOk());
    EXPECT_TRUE(response.next_page_token().empty());
    return {response.models().begin(), response.models().end()};
  }

  // `text` (an exported model) written again without its metadata block;
  // empty if it does not parse.
  static std::string WithoutMetadata(const std::string& text) {
    auto emulator = TrainedEmulator::Parse(text);
    if (!emulator.ok()) return "";
    return (*emulator)->WithMetadata("").value()->Serialize();
  }

  std::string Export(const std::string& model_id) {
    return testing::ExportModel(emulators_.get(), model_id);
  }

  // `rows` random poses of en1's region, with the Jacobian.
  absl::StatusOr<v1::QueryResponse> Query(const std::string& model_id,
                                          int rows) {
    Rng rng(11);
    v1::QueryRequest request;
    request.set_model_id(model_id);
    request.set_want_jacobian(true);
    for (int i = 0; i < rows; ++i) {
      v1::Row* row = request.add_inputs();
      row->add_values(Uniform(rng, 0.0, 6.0));
      row->add_values(Uniform(rng, 0.0, 4.5));
      row->add_values(Uniform(rng, -3.0, 3.0));
    }
    grpc::ClientContext context;
    v1::QueryResponse response;
    absl::Status status = Rpc(emulators_->Query(&context, request, &response));
    if (!status.ok()) return status;
    return response;
  }

  // The whole curve of a finished job (the shared Watch from cycle 0).
  std::vector<v1::CurvePoint> Curve(const std::string& id) {
    v1::Job final_job;
    return testing::Watch(trainer_.get(), id, 0, &final_job, absl::Seconds(30));
  }

  TempDir dir_;
  std::vector<std::string> flags_;
  std::unique_ptr<ServerProcess> process_;
  std::string address_;
  std::unique_ptr<v1::Trainer::Stub> trainer_;
  std::unique_ptr<v1::Emulators::Stub> emulators_;
};

// Bit-for-bit equality of two query responses (values and Jacobians).
void ExpectSameBits(const v1::QueryResponse& a, const v1::QueryResponse& b) {
  ASSERT_EQ(a.outputs_size(), b.outputs_size());
  ASSERT_EQ(a.jacobians_size(), b.jacobians_size());
  int differing = 0;
  auto compare = [&](const v1::Row& x, const v1::Row& y) {
    ASSERT_EQ(x.values_size(), y.values_size());
    for (int i = 0; i < x.values_size(); ++i) {
      const double u = x.values(i), v = y.values(i);
      if (std::memcmp(&u, &v, sizeof(double)) != 0) ++differing;
    }
  };
  for (int r = 0; r < a.outputs_size(); ++r) {
    compare(a.outputs(r), b.outputs(r));
    compare(a.jacobians(r), b.jacobians(r));
  }
  EXPECT_EQ(differing, 0) << "values differing in their bits";
}

// One curve point per cycle, no gap or repeat at a resume, and the same
// figures (rms_pct, and a controller's cost and rates) as the reference's.
void ExpectSameCurves(const std::vector<v1::CurvePoint>& curve,
                      const std::vector<v1::CurvePoint>& reference,
                      int64_t points) {
  ASSERT_THAT(curve, SizeIs(points));
  ASSERT_THAT(reference, SizeIs(points));
  int mismatches = 0;
  for (int64_t i = 0; i < points; ++i) {
    const v1::CurvePoint& a = curve[i];
    const v1::CurvePoint& b = reference[i];
    if (a.cycle() != i + 1 || a.train_rms_pct() != b.train_rms_pct() ||
        a.test_rms_pct() != b.test_rms_pct() || a.cost() != b.cost() ||
        a.success_rate() != b.success_rate() ||
        a.collision_rate() != b.collision_rate()) {
      if (++mismatches <= 3) {
        ADD_FAILURE() << "curve point " << i << ": " << a.ShortDebugString()
                      << " vs " << b.ShortDebugString();
      }
    }
  }
  EXPECT_EQ(mismatches, 0);
}

// A job killed with the server after a checkpoint, resumed with
// `roboemu resume`, ends with the weights of a run never interrupted.
TEST_F(OperationsTest, ResumeAfterKillNineGivesTheUninterruptedWeights) {
  ASSERT_NO_FATAL_FAILURE(StartServer({"--threads=2", "--max_running_jobs=2"}));
  // About a second of training here; a checkpoint every 5 %, so the kill
  // (at the first report after the first checkpoint) comes early.
  constexpr int64_t kCycles = 6000;
  constexpr int64_t kEvery = 300;
  const v1::StartJobRequest request = SensorsJob(kCycles, 5, 1000, kEvery);
  v1::Job interrupted;
  ASSERT_NO_FATAL_FAILURE(
      StartAndKillAfterACheckpoint(request, kEvery, &interrupted));
  const std::string& id = interrupted.id();
  EXPECT_GT(interrupted.cycles(), kEvery);
  EXPECT_LT(interrupted.cycles(), kCycles);

  const CliResult resume = Cli({"resume", id, "--json"});
  ASSERT_TRUE(resume.exited && resume.exit_code == 0) << resume.Describe();
  EXPECT_THAT(resume.out, HasSubstr(id));
  // The resumed job restarts from its last checkpoint: a multiple of kEvery,
  // at most the cycles stored before the kill.
  std::smatch cycles;
  ASSERT_TRUE(std::regex_search(resume.out, cycles,
                                std::regex("\"cycles\":\\s*\"?(\\d+)")))
      << resume.out;
  const int64_t from = std::stoll(cycles[1]);
  EXPECT_EQ(from % kEvery, 0) << from;
  EXPECT_GE(from, kEvery);
  EXPECT_LE(from, interrupted.cycles());

  v1::Job resumed, reference;
  ASSERT_NO_FATAL_FAILURE(
      FinishBesideAReference(id, request, &resumed, &reference));
  EXPECT_EQ(resumed.cycles(), kCycles);
  EXPECT_EQ(resumed.stop_reason(), v1::STOP_REASON_MAX_CYCLES);
  EXPECT_EQ(resumed.train_rms_pct(), reference.train_rms_pct());
  EXPECT_EQ(resumed.test_rms_pct(), reference.test_rms_pct());
  ASSERT_NE(resumed.model_id(), reference.model_id());

  // The exported text has every weight as a hex float: equal text, equal
  // bits (but for the metadata block: the wall times differ).
  const std::string resumed_text = Export(resumed.model_id());
  EXPECT_FALSE(resumed_text.empty());
  EXPECT_EQ(WithoutMetadata(resumed_text),
            WithoutMetadata(Export(reference.model_id())));
  absl::StatusOr<v1::QueryResponse> a = Query(resumed.model_id(), 500);
  absl::StatusOr<v1::QueryResponse> b = Query(reference.model_id(), 500);
  ASSERT_THAT(a, IsOk());
  ASSERT_THAT(b, IsOk());
  ASSERT_THAT(a->outputs(), SizeIs(500));
  ExpectSameBits(*a, *b);

  // One curve point per cycle, no gap or repeat at the resume, and the
  // same errors as the uninterrupted run's.
  const std::vector<v1::CurvePoint> curve = Curve(id);
  const std::vector<v1::CurvePoint> reference_curve = Curve(reference.id());
  ExpectSameCurves(curve, reference_curve, kCycles);
}

// A controller job killed with the server after a checkpoint and resumed
// ends with the controller, and the curve, of a run never interrupted.
TEST_F(OperationsTest, ResumedControllerJobGivesTheUninterruptedController) {
  ASSERT_NO_FATAL_FAILURE(StartServer({"--threads=2", "--max_running_jobs=2"}));
  constexpr int kSteps = 400;
  constexpr int kEvery = 40;
  v1::StartJobRequest request = SmallControllerJob(kSteps);
  v1::ControllerJob* job = request.mutable_controller();
  job->set_hidden_units(8);
  job->set_scenes_per_batch(4);
  job->mutable_stages(0)->set_rollout_steps(20);
  job->set_checkpoint_every(kEvery);
  v1::Job interrupted;
  ASSERT_NO_FATAL_FAILURE(
      StartAndKillAfterACheckpoint(request, kEvery, &interrupted));
  const std::string& id = interrupted.id();
  const CliResult resume = Cli({"resume", id, "--json"});
  ASSERT_TRUE(resume.exited && resume.exit_code == 0) << resume.Describe();

  v1::Job resumed, reference;
  ASSERT_NO_FATAL_FAILURE(
      FinishBesideAReference(id, request, &resumed, &reference));
  EXPECT_EQ(resumed.cycles(), kSteps);
  // The controller text holds every weight as a hex float.
  const std::string text = Export(resumed.model_id());
  EXPECT_THAT(text, ::testing::StartsWith("roboemu-controller 1\n"));
  EXPECT_EQ(text, Export(reference.model_id()));

  const std::vector<v1::CurvePoint> curve = Curve(id);
  const std::vector<v1::CurvePoint> reference_curve = Curve(reference.id());
  ExpectSameCurves(curve, reference_curve, kSteps);
}

// Kill -9 at several moments while short jobs finish (curve,
// checkpoint and model writes): after each restart the store is intact,
// every job is in a valid state, every SUCCEEDED job's model is there and
// answers, and nothing seen SUCCEEDED before a kill is lost.
TEST_F(OperationsTest, KillNineWhileJobsFinishLosesNothingCommitted) {
  ASSERT_NO_FATAL_FAILURE(StartServer({"--threads=2", "--max_running_jobs=3"}));
  // Kill moments after the jobs' start, spread over their finishing times.
  const std::vector<int> kDelaysMs = {0, 15, 40, 80, 130, 200, 300};
  // job id -> its request's max_cycles, for every StartJob that succeeded.
  std::map<std::string, int64_t> started;
  // job id -> the SUCCEEDED job as first seen.
  std::map<std::string, v1::Job> succeeded;
  int kills_with_unfinished = 0;
  for (size_t round = 0; round < kDelaysMs.size(); ++round) {
    SCOPED_TRACE(absl::StrCat("round ", round, ", kill after ",
                              kDelaysMs[round], " ms"));
    const int64_t cycles[] = {5, 30, 120, 400};
    for (int j = 0; j < 4; ++j) {
      const uint64_t seed = 100 * round + j + 1;
      const std::string id = Start(
          SensorsJob(cycles[j], seed, 400, j % 2 == 1 ? cycles[j] / 5 : 0));
      ASSERT_FALSE(id.empty());
      started[id] = cycles[j];
    }
    // The kill moment is the point of the test, not a synchronisation.
    absl::SleepFor(absl::Milliseconds(kDelaysMs[round]));
    for (const v1::Job& job : ListJobs()) {
      if (job.state() == v1::JOB_STATE_SUCCEEDED)
        succeeded.emplace(job.id(), job);
      if (!Finished(job.state())) ++kills_with_unfinished;
    }
    trainer_.reset();
    emulators_.reset();
    ASSERT_EQ(kill(process_->pid(), SIGKILL), 0);
    process_.reset();

    // The file itself, before any server touches it again.
    {
      absl::StatusOr<std::unique_ptr<server::SqliteJobStore>> store =
          server::SqliteJobStore::Open(StoreAt(db()));
      ASSERT_THAT(store, IsOk());
      EXPECT_THAT((*store)->CheckIntegrity(), IsOk());
    }
    ASSERT_NO_FATAL_FAILURE(StartServer(flags_));
    // Jobs queued at the kill lose nothing: the new server runs them. Let
    // them end before the store is checked.
    for (const auto& [id, max_cycles] : started) WaitFinished(id);

    const std::vector<v1::Job> jobs = ListJobs();
    std::map<std::string, v1::Job> by_id;
    for (const v1::Job& job : jobs) by_id[job.id()] = job;
    EXPECT_EQ(by_id.size(), started.size());
    for (const auto& [id, max_cycles] : started) {
      auto it = by_id.find(id);
      if (it == by_id.end()) {
        ADD_FAILURE() << "job " << id << " accepted but lost";
        continue;
      }
      const v1::Job& job = it->second;
      switch (job.state()) {
        case v1::JOB_STATE_SUCCEEDED: {
          EXPECT_EQ(job.cycles(), max_cycles) << job.ShortDebugString();
          EXPECT_FALSE(job.model_id().empty()) << job.ShortDebugString();
          absl::StatusOr<v1::QueryResponse> response = Query(job.model_id(), 3);
          ASSERT_THAT(response, IsOk()) << job.ShortDebugString();
          ASSERT_THAT(response->outputs(), SizeIs(3));
          for (const v1::Row& row : response->outputs()) {
            ASSERT_THAT(row.values(), SizeIs(34));
            for (double v : row.values()) EXPECT_TRUE(std::isfinite(v));
          }
          EXPECT_THAT(Export(job.model_id()), HasSubstr("roboemu-emulator 4"));
          break;
        }
        case v1::JOB_STATE_INTERRUPTED:
          // Killed before its model was committed (perhaps after its last
          // cycle was recorded): no model.
          EXPECT_TRUE(job.model_id().empty()) << job.ShortDebugString();
          EXPECT_LE(job.cycles(), max_cycles) << job.ShortDebugString();
          break;
        default:
          ADD_FAILURE() << "after a restart a job is SUCCEEDED or "
                           "INTERRUPTED: "
                        << job.ShortDebugString();
      }
    }
    for (const auto& [id, seen] : succeeded) {
      auto it = by_id.find(id);
      ASSERT_NE(it, by_id.end()) << "SUCCEEDED job " << id << " lost";
      EXPECT_EQ(it->second.state(), v1::JOB_STATE_SUCCEEDED) << id;
      EXPECT_EQ(it->second.model_id(), seen.model_id()) << id;
      EXPECT_EQ(it->second.train_rms_pct(), seen.train_rms_pct()) << id;
      EXPECT_EQ(it->second.cycles(), seen.cycles()) << id;
    }
    // Models and jobs match one to one: no orphan, no dangling id.
    std::set<std::string> model_ids;
    for (const v1::Model& model : ListModels()) {
      model_ids.insert(model.id());
      auto it = by_id.find(model.job_id());
      ASSERT_NE(it, by_id.end()) << "model " << model.id() << " of no job";
      EXPECT_EQ(it->second.model_id(), model.id());
    }
    for (const auto& [id, job] : by_id) {
      if (!job.model_id().empty()) {
        EXPECT_TRUE(model_ids.count(job.model_id()) > 0)
            << "job " << id << " names missing model " << job.model_id();
      }
    }
  }
  // The kills were during work, not only after it.
  EXPECT_GT(kills_with_unfinished, 0);
  std::fprintf(stderr,
               "%zu jobs, %zu succeeded across %zu kills; %d unfinished at "
               "a kill\n",
               started.size(), succeeded.size(), kDelaysMs.size(),
               kills_with_unfinished);
}

// A store that cannot be opened or written stops the server at
// start-up, quickly, with a message naming --db; no crash, no serving.
TEST_F(OperationsTest, BadStorePathFailsAtStartUp) {
  const bool root = geteuid() == 0;
  // An existing, valid store, for the cases that make it unwritable.
  {
    absl::StatusOr<std::unique_ptr<server::SqliteJobStore>> store =
        server::SqliteJobStore::Open(StoreAt(dir_.File("good.db")));
    ASSERT_THAT(store, IsOk());
  }
  std::ofstream(dir_.File("plain")) << "not a directory\n";
  std::ofstream(dir_.File("text.db")) << "hello, this is not SQLite\n";
  ASSERT_EQ(mkdir(dir_.File("a_dir").c_str(), 0755), 0);
  const std::string ro_dir = dir_.File("ro");
  ASSERT_EQ(mkdir(ro_dir.c_str(), 0755), 0);

  struct Case {
    std::string name;
    std::string db;
    int64_t max_file_bytes = -1;  // RLIMIT_FSIZE, -1 for none
  };
  std::vector<Case> cases = {
      {"parent is a regular file", dir_.File("plain/roboemu.db")},
      {"--db is a directory", dir_.File("a_dir")},
      {"not a database", dir_.File("text.db")},
      // Not a byte may be written: a full disk for a new store.
      {"full disk, new store", dir_.File("new_on_full.db"), 0},
      // An existing store that opens and reads fine but can write nothing
      // (its WAL and shared-memory files): the write probe's case.
      {"full disk, existing store", dir_.File("good.db"), 0},
  };
  if (root) {
    // chmod does not stop root; procfs refuses new files even to root.
    cases.push_back({"read-only directory (procfs)", "/proc/roboemu.db"});
  } else {
    const std::string ro_db = ro_dir + "/existing.db";
    ASSERT_EQ(
        std::system(
            absl::StrCat("cp ", dir_.File("good.db"), " ", ro_db).c_str()),
        0);
    ASSERT_EQ(chmod(ro_db.c_str(), 0444), 0);
    ASSERT_EQ(chmod(ro_dir.c_str(), 0555), 0);
    cases.push_back({"read-only directory, new store", ro_dir + "/new.db"});
    cases.push_back({"read-only file and directory", ro_db});
  }
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    const std::string port_file = dir_.File("port." + c.name.substr(0, 4));
    CliOptions options;
    options.timeout = absl::Seconds(10);
    options.max_file_bytes = c.max_file_bytes;
    const CliResult outcome = RunProcess(
        {ROBOEMU_SERVER_BINARY, "--listen=127.0.0.1:0",
         absl::StrCat("--port_file=", port_file), absl::StrCat("--db=", c.db)},
        options);
    EXPECT_FALSE(outcome.timed_out)
        << "still running after 10 s (serving?): " << outcome.Describe();
    EXPECT_TRUE(outcome.exited) << "crashed: " << outcome.Describe();
    EXPECT_NE(outcome.exit_code, 0) << outcome.Describe();
    EXPECT_LT(outcome.elapsed, absl::Seconds(5)) << outcome.Describe();
    EXPECT_THAT(outcome.err, HasSubstr("roboemu-server: "));
    EXPECT_THAT(outcome.err, HasSubstr(c.db)) << outcome.Describe();
    EXPECT_THAT(outcome.err, Not(HasSubstr("listening")));
    EXPECT_FALSE(std::filesystem::exists(port_file)) << outcome.Describe();
    std::fprintf(stderr, "[%s] exit %d: %s", c.name.c_str(), outcome.exit_code,
                 outcome.err.c_str());
  }
  // The failed start-ups left the valid store as it was.
  absl::StatusOr<std::unique_ptr<server::SqliteJobStore>> store =
      server::SqliteJobStore::Open(StoreAt(dir_.File("good.db")));
  ASSERT_THAT(store, IsOk());
  EXPECT_THAT((*store)->CheckIntegrity(), IsOk());
  chmod(ro_dir.c_str(), 0755);  // so TempDir can remove it
}

// Returns the text after "NAME " on the line that starts with NAME, or "".
std::string Field(const std::string& text, const std::string& name) {
  std::smatch match;
  if (!std::regex_search(text, match,
                         std::regex("(^|\n)" + name + " +([^\n]*)"))) {
    return "";
  }
  return match[2];
}

// `roboemu status` while one job trains and one waits, then
// once both are stopped and the store is quiet.
TEST_F(OperationsTest, StatusReportsVersionPoolJobsAndStore) {
  ASSERT_NO_FATAL_FAILURE(
      StartServer({"--threads=3", "--max_running_jobs=1", "--max_queued_jobs=4",
                   "--max_stored_jobs=50"}));
  const std::string running = Start(SensorsJob(100000000, 1, 400));
  const std::string queued = Start(SensorsJob(100000000, 2, 400));
  WaitUntil(running, [](const v1::Job& j) {
    return j.state() == v1::JOB_STATE_RUNNING && j.cycles() > 0;
  });
  ASSERT_EQ(Get(queued).state(), v1::JOB_STATE_QUEUED);

  const CliResult busy = Cli({"status"});
  ASSERT_TRUE(busy.exited && busy.exit_code == 0) << busy.Describe();
  std::fprintf(stderr, "%s", busy.out.c_str());
  EXPECT_EQ(Field(busy.out, "version"), ROBOEMU_EXPECTED_VERSION);
  EXPECT_TRUE(std::regex_match(
      Field(busy.out, "uptime"),
      std::regex("[0-9.hms]+ \\(since \\d{4}-\\d\\d-\\d\\dT[0-9:]+Z\\)")))
      << busy.out;
  std::smatch pool;
  const std::string pool_line = Field(busy.out, "pool");
  ASSERT_TRUE(std::regex_match(
      pool_line, pool,
      std::regex("3 threads, ([0-9.]+)% busy over the last [0-9.hms]+")))
      << busy.out;
  // One job trains on the pool: some of it is busy.
  EXPECT_GT(std::stod(pool[1]), 0.0);
  EXPECT_LE(std::stod(pool[1]), 100.0);
  EXPECT_EQ(Field(busy.out, "jobs"), "1 running (max 1), 1 queued (max 4)");
  // One process on an SQLite file: its replica is the whole cluster.
  const std::string replica = Field(busy.out, "replica");
  EXPECT_FALSE(replica.empty()) << busy.out;
  EXPECT_EQ(Field(busy.out, "cluster"),
            absl::StrCat("1 alive (", replica, "), 1 running, 1 queued"));
  std::smatch speed;
  const std::string speed_line = Field(busy.out, "speed");
  ASSERT_TRUE(
      std::regex_match(speed_line, speed, std::regex("(\\S+) cycles/s")))
      << busy.out;
  EXPECT_GT(std::stod(speed[1]), 0.0);
  std::smatch store;
  const std::string store_line = Field(busy.out, "store");
  ASSERT_TRUE(std::regex_match(
      store_line, store,
      std::regex("2 jobs \\(max 50\\), 0 models, [0-9.]+ (B|KiB|MiB)")))
      << busy.out;

  // Stop both; the running one publishes a model, the queued one none.
  for (const std::string& id : {queued, running}) {
    grpc::ClientContext context;
    v1::StopJobRequest request;
    request.set_job_id(id);
    v1::Job job;
    ASSERT_THAT(Rpc(trainer_->StopJob(&context, request, &job)), IsOk());
  }
  EXPECT_EQ(WaitFinished(running).state(), v1::JOB_STATE_STOPPED);
  EXPECT_EQ(WaitFinished(queued).state(), v1::JOB_STATE_STOPPED);

  const CliResult quiet_json = Cli({"status", "--json"});
  ASSERT_TRUE(quiet_json.exited && quiet_json.exit_code == 0)
      << quiet_json.Describe();
  const CliResult quiet = Cli({"status"});
  ASSERT_TRUE(quiet.exited && quiet.exit_code == 0) << quiet.Describe();
  // Nothing writes now: the store's size is its file and WAL on disk.
  const int64_t bytes = FileBytes({db(), db() + "-wal"});
  std::smatch json_bytes;
  ASSERT_TRUE(std::regex_search(quiet_json.out, json_bytes,
                                std::regex("\"store_bytes\":\\s*\"?(\\d+)")))
      << quiet_json.out;
  EXPECT_EQ(std::stoll(json_bytes[1]), bytes);
  EXPECT_EQ(Field(quiet.out, "jobs"), "0 running (max 1), 0 queued (max 4)");
  EXPECT_EQ(
      Field(quiet.out, "store"),
      absl::StrCat("2 jobs (max 50), 1 models, ", client::HumanBytes(bytes)));
  EXPECT_EQ(Field(quiet.out, "version"), ROBOEMU_EXPECTED_VERSION);
}

}  // namespace
}  // namespace roboemu::testing
