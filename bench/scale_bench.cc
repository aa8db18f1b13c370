// The client of bench/run_scale_bench.sh, one process with one gRPC
// channel per replica (a process per call would take the CPU from the
// replicas it measures). Two subcommands:
//
// `run`: submits --jobs small jobs round-robin to --servers, then lists
// them every 0.25 s until all have ended; prints the seconds from the first
// submission to the latest end_time the store records.
//
// `watch`: starts one job on --train, follows it with WatchJob on --train
// and on --other at once, finds which replica trains it (ServerStatus
// running_jobs), and per point takes latency = arrival on the other
// replica's stream minus arrival on the trainer's, whose follower the
// runner wakes as it writes. Prints one JSON line: points, flushes (bursts
// of arrivals on the trainer's stream), p50/p95/p99/max latency in ms, and
// the age of a point at arrival on the other replica (arrival minus the
// job's start_time plus the point's elapsed_seconds), which adds the curve
// flush interval.
//
//   roboemu_scale_bench run --servers ADDR[,ADDR] [--jobs 40]
//       [--cycles 2000] [--report-every 10]
//   roboemu_scale_bench watch --train ADDR --other ADDR
//       [--cycles 60000] [--report-every 5]
#include <grpcpp/grpcpp.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <iostream>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "absl/strings/str_cat.h"
#include "api/job_states.h"
#include "roboemu/v1/trainer.grpc.pb.h"

namespace {

namespace v1 = ::roboemu::v1;
using Clock = std::chrono::system_clock;

// One en1v4 job of either subcommand: some tens of milliseconds of
// training per 2000 cycles on one thread.
struct JobShape {
  int64_t cycles = 2000;
  int64_t report_every = 10;
  int hidden = 10;
};

v1::StartJobRequest SmallJob(const JobShape& shape, uint64_t seed) {
  v1::StartJobRequest request;
  request.set_preset("en1v4");
  v1::TrainingOptions& training = *request.mutable_options();
  training.set_hidden_units(shape.hidden);
  training.set_training_patterns(200);
  training.set_test_patterns(100);
  training.set_max_cycles(shape.cycles);
  training.set_report_every(shape.report_every);
  training.set_max_threads(1);
  training.set_seed(seed);
  return request;
}

std::unique_ptr<v1::Trainer::Stub> Connect(const std::string& address) {
  return v1::Trainer::NewStub(
      grpc::CreateChannel(address, grpc::InsecureChannelCredentials()));
}

double Seconds(const google::protobuf::Timestamp& time) {
  return static_cast<double>(time.seconds()) + time.nanos() * 1e-9;
}

// Arrival times (seconds since the epoch) of one stream's points by cycle.
struct Arrivals {
  std::map<int64_t, double> by_cycle;
  std::map<int64_t, double> elapsed;  // the point's elapsed_seconds
  grpc::Status status;
};

// Seconds since the epoch, as the store's timestamps.
double Now() {
  return std::chrono::duration<double>(Clock::now().time_since_epoch()).count();
}

void Follow(v1::Trainer::Stub* stub, const std::string& job_id, Arrivals* out) {
  grpc::ClientContext context;
  v1::WatchJobRequest request;
  request.set_job_id(job_id);
  std::unique_ptr<grpc::ClientReader<v1::WatchJobResponse>> reader =
      stub->WatchJob(&context, request);
  v1::WatchJobResponse response;
  while (reader->Read(&response)) {
    if (!response.has_point()) continue;
    const double now = Now();
    out->by_cycle[response.point().cycle()] = now;
    out->elapsed[response.point().cycle()] = response.point().elapsed_seconds();
  }
  out->status = reader->Finish();
}

// Nearest rank: the smallest value with at least q of them at or below.
double Rank(const std::vector<double>& sorted, double q) {
  if (sorted.empty()) return NAN;
  const double rank = std::ceil(q * static_cast<double>(sorted.size()));
  return sorted[std::max<size_t>(1, static_cast<size_t>(rank)) - 1];
}

std::string Summary(std::vector<double> ms) {
  std::sort(ms.begin(), ms.end());
  return absl::StrCat("{\"p50_ms\":", Rank(ms, 0.50),
                      ",\"p95_ms\":", Rank(ms, 0.95),
                      ",\"p99_ms\":", Rank(ms, 0.99),
                      ",\"max_ms\":", ms.empty() ? NAN : ms.back(), "}");
}

// Which of the two servers runs the job: 0 (--train) or 1 (--other), -1 if
// neither did while it ran.
int FindTrainer(const std::vector<std::unique_ptr<v1::Trainer::Stub>>& stubs) {
  for (int tries = 0; tries < 2000; ++tries) {
    for (int i = 0; i < 2; ++i) {
      grpc::ClientContext context;
      v1::ServerStatusResponse status;
      if (stubs[i]->ServerStatus(&context, {}, &status).ok() &&
          status.running_jobs() > 0) {
        return i;
      }
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return -1;
}

int Submit(const std::vector<std::string>& servers, int jobs,
           const JobShape& shape) {
  std::vector<std::unique_ptr<v1::Trainer::Stub>> stubs;
  for (const std::string& address : servers) stubs.push_back(Connect(address));
  const double start = Now();
  std::set<std::string> ids;
  for (int i = 0; i < jobs; ++i) {
    grpc::ClientContext context;
    v1::StartJobResponse started;
    grpc::Status status = stubs[i % stubs.size()]->StartJob(
        &context, SmallJob(shape, i + 1), &started);
    if (!status.ok()) {
      std::cerr << "StartJob: " << status.error_message() << "\n";
      return 1;
    }
    ids.insert(started.job_id());
  }
  while (true) {
    grpc::ClientContext context;
    v1::ListJobsRequest request;
    request.set_page_size(1000);
    v1::ListJobsResponse listed;
    grpc::Status status = stubs[0]->ListJobs(&context, request, &listed);
    if (!status.ok()) {
      std::cerr << "ListJobs: " << status.error_message() << "\n";
      return 1;
    }
    int ended = 0;
    double last_end = 0.0;
    for (const v1::Job& job : listed.jobs()) {
      if (ids.count(job.id()) == 0 || !roboemu::api::IsTerminal(job.state())) {
        continue;
      }
      ++ended;
      last_end = std::max(last_end, Seconds(job.end_time()));
    }
    if (ended == jobs) {
      std::printf("%.3f\n", last_end - start);
      return 0;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(250));
  }
}

int Watch(const std::string& train, const std::string& other,
          const JobShape& shape) {
  std::vector<std::unique_ptr<v1::Trainer::Stub>> stubs;
  stubs.push_back(Connect(train));
  stubs.push_back(Connect(other));
  v1::StartJobRequest request = SmallJob(shape, 1);
  request.set_display_name("watch-latency");
  v1::StartJobResponse started;
  {
    grpc::ClientContext context;
    grpc::Status status = stubs[0]->StartJob(&context, request, &started);
    if (!status.ok()) {
      std::cerr << "StartJob: " << status.error_message() << "\n";
      return 1;
    }
  }
  std::vector<Arrivals> arrivals(2);
  std::vector<std::thread> followers;
  for (int i = 0; i < 2; ++i) {
    followers.emplace_back(Follow, stubs[i].get(), started.job_id(),
                           &arrivals[i]);
  }
  const int trainer = FindTrainer(stubs);
  for (std::thread& follower : followers) follower.join();
  for (const Arrivals& stream : arrivals) {
    if (!stream.status.ok()) {
      std::cerr << "WatchJob: " << stream.status.error_message() << "\n";
      return 1;
    }
  }
  if (trainer < 0) {
    std::cerr << "no replica reported the job running\n";
    return 1;
  }
  v1::Job job;
  {
    grpc::ClientContext context;
    v1::GetJobRequest get;
    get.set_job_id(started.job_id());
    if (!stubs[0]->GetJob(&context, get, &job).ok()) return 1;
  }
  const double start = Seconds(job.start_time());
  const Arrivals& near = arrivals[trainer];
  const Arrivals& far = arrivals[1 - trainer];
  std::vector<double> latency, age;
  // A flush's points arrive back to back: a new flush is an arrival more
  // than 2 ms after the previous one.
  int flushes = 0;
  double previous = -1.0;
  for (const auto& [cycle, at] : far.by_cycle) {
    auto it = near.by_cycle.find(cycle);
    if (it == near.by_cycle.end()) continue;
    latency.push_back((at - it->second) * 1e3);
    age.push_back((at - start - far.elapsed.at(cycle)) * 1e3);
    if (it->second - previous > 2e-3) ++flushes;
    previous = it->second;
  }
  std::cout << "{\"job\":\"" << started.job_id() << "\",\"trainer\":\""
            << (trainer == 0 ? "train" : "other")
            << "\",\"points\":" << latency.size() << ",\"flushes\":" << flushes
            << ",\"latency\":" << Summary(latency)
            << ",\"age_at_other\":" << Summary(age) << "}\n";
  return latency.empty() ? 1 : 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"the client of the scale-out bench"};
  app.require_subcommand(1);
  JobShape run_shape, watch_shape;
  watch_shape.cycles = 60000;
  watch_shape.report_every = 5;
  auto shape_flags = [](CLI::App* command, JobShape* shape) {
    command->add_option("--cycles", shape->cycles, "each job's max_cycles");
    command->add_option("--report-every", shape->report_every,
                        "cycles between curve points");
    command->add_option("--hidden", shape->hidden, "hidden units");
  };
  std::vector<std::string> servers;
  int jobs = 40;
  CLI::App* run = app.add_subcommand("run", "run small jobs, time them");
  run->add_option("--servers", servers, "replicas, comma-separated")
      ->required()
      ->delimiter(',');
  run->add_option("--jobs", jobs, "jobs to run");
  shape_flags(run, &run_shape);
  std::string train, other;
  CLI::App* watch =
      app.add_subcommand("watch", "curve point latency across replicas");
  watch->add_option("--train", train, "replica the job is submitted to")
      ->required();
  watch->add_option("--other", other, "the other replica")->required();
  shape_flags(watch, &watch_shape);
  CLI11_PARSE(app, argc, argv);
  if (run->parsed()) return Submit(servers, jobs, run_shape);
  return Watch(train, other, watch_shape);
}
