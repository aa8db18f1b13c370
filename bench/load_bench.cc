// One client process of the load run (bench/run_load_bench.sh): for
// --seconds, --threads threads issue a mix of Query calls (1 row and 100
// rows, on --model) and WatchJob streams (open, read --watch-points curve
// points, close) on the --watch jobs, against a running roboemu-server. Each
// call's latency and status are recorded; at the end one JSON line goes to
// stdout: per RPC kind the calls, calls per second, p50/p99 and errors, and a
// log-scale latency histogram so several processes' lines merge exactly
// (to the histogram's 1 % resolution).
//
//   roboemu_load_bench --server ADDR --model ID --watch JOB[,JOB]
//       [--seconds 30] [--threads 2] [--seed 1] [--watch-points 5]
#include <grpcpp/grpcpp.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <iostream>
#include <map>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "absl/strings/str_split.h"
#include "core/base/random.h"
#include "roboemu/v1/emulators.grpc.pb.h"
#include "roboemu/v1/trainer.grpc.pb.h"

namespace {

namespace v1 = ::roboemu::v1;
using Clock = std::chrono::steady_clock;

struct Options {
  std::string server;
  std::string model;
  std::vector<std::string> watch_jobs;
  double seconds = 30;
  int threads = 2;
  uint64_t seed = 1;
  int watch_points = 5;
  // Relative weights of the three kinds of call in the mix.
  int weight_query_1 = 6;
  int weight_query_100 = 3;
  int weight_watch = 1;
};

// The kinds of call, in report order.
enum Kind { kQuery1 = 0, kQuery100 = 1, kWatch = 2, kNumKinds = 3 };
constexpr std::array<const char*, kNumKinds> kKindNames = {
    "Query 1 row", "Query 100 rows", "WatchJob"};

// Latency histogram buckets: bucket b holds [kGrowth^b, kGrowth^(b+1)) us.
constexpr double kGrowth = 1.01;
int Bucket(double micros) {
  return micros < 1.0 ? 0
                      : static_cast<int>(std::log(micros) / std::log(kGrowth));
}

// One thread's record; merged after the threads are joined.
struct Record {
  std::array<std::vector<double>, kNumKinds> micros;
  std::array<int64_t, kNumKinds> errors{};
  std::vector<std::string> error_samples;  // the first few, for the report

  void Error(Kind kind, const std::string& what) {
    ++errors[kind];
    if (error_samples.size() < 5) {
      error_samples.push_back(absl::StrCat(kKindNames[kind], ": ", what));
    }
  }
};

// The pose region of the model (spec ranges), one range per input.
struct InputRange {
  double lo = -1.0;
  double hi = 1.0;
};

class LoadClient {
 public:
  LoadClient(const Options& options, std::shared_ptr<grpc::Channel> channel,
             std::vector<InputRange> inputs)
      : options_(options),
        emulators_(v1::Emulators::NewStub(channel)),
        trainer_(v1::Trainer::NewStub(channel)),
        inputs_(std::move(inputs)) {}

  // Runs one thread's calls until `end`.
  Record Run(int thread, Clock::time_point end) const {
    Record record;
    roboemu::Rng rng(options_.seed * 1000003 + thread);
    const int total = options_.weight_query_1 + options_.weight_query_100 +
                      options_.weight_watch;
    for (int64_t n = 0; Clock::now() < end; ++n) {
      const int pick = static_cast<int>(roboemu::Uniform(rng, 0, total));
      if (pick < options_.weight_query_1) {
        Query(rng, kQuery1, 1, &record);
      } else if (pick < options_.weight_query_1 + options_.weight_query_100) {
        Query(rng, kQuery100, 100, &record);
      } else {
        Watch(options_.watch_jobs[n % options_.watch_jobs.size()], &record);
      }
    }
    return record;
  }

 private:
  static std::chrono::system_clock::time_point Deadline() {
    return std::chrono::system_clock::now() + std::chrono::seconds(30);
  }

  void Query(roboemu::Rng& rng, Kind kind, int rows, Record* record) const {
    v1::QueryRequest request;
    request.set_model_id(options_.model);
    for (int r = 0; r < rows; ++r) {
      v1::Row* row = request.add_inputs();
      for (const InputRange& range : inputs_) {
        row->add_values(roboemu::Uniform(rng, range.lo, range.hi));
      }
    }
    v1::QueryResponse response;
    grpc::ClientContext context;
    context.set_deadline(Deadline());
    const Clock::time_point t0 = Clock::now();
    const grpc::Status status = emulators_->Query(&context, request, &response);
    const double micros = MicrosSince(t0);
    if (!status.ok()) {
      record->Error(
          kind, absl::StrCat(status.error_code(), " ", status.error_message()));
    } else if (response.outputs_size() != rows) {
      record->Error(kind, absl::StrCat(response.outputs_size(),
                                       " output rows for ", rows));
    } else {
      record->micros[kind].push_back(micros);
    }
  }

  // Opens a watch from cycle 0, reads watch_points curve points (or up to
  // the job's final event), then closes it by cancelling.
  void Watch(const std::string& job, Record* record) const {
    v1::WatchJobRequest request;
    request.set_job_id(job);
    grpc::ClientContext context;
    context.set_deadline(Deadline());
    const Clock::time_point t0 = Clock::now();
    std::unique_ptr<grpc::ClientReader<v1::WatchJobResponse>> reader =
        trainer_->WatchJob(&context, request);
    v1::WatchJobResponse event;
    int points = 0;
    bool ended = false;
    int64_t last_cycle = -1;
    bool in_order = true;
    while (points < options_.watch_points && reader->Read(&event)) {
      if (event.has_final_job()) {
        ended = true;
        break;
      }
      in_order = in_order && event.point().cycle() > last_cycle;
      last_cycle = event.point().cycle();
      ++points;
    }
    const double micros = MicrosSince(t0);
    if (!ended) context.TryCancel();
    const grpc::Status status = reader->Finish();
    // CANCELLED is how this client closes a stream early.
    const bool cancelled_by_us =
        !ended && status.error_code() == grpc::StatusCode::CANCELLED;
    if (!status.ok() && !cancelled_by_us) {
      record->Error(kWatch, absl::StrCat(status.error_code(), " ",
                                         status.error_message()));
    } else if (!in_order) {
      record->Error(kWatch, "curve points out of order");
    } else if (points < options_.watch_points && !ended) {
      record->Error(kWatch, absl::StrCat("stream ended after ", points,
                                         " points without the final job"));
    } else {
      record->micros[kWatch].push_back(micros);
    }
  }

  static double MicrosSince(Clock::time_point t0) {
    return std::chrono::duration<double, std::micro>(Clock::now() - t0).count();
  }

  const Options& options_;
  std::unique_ptr<v1::Emulators::Stub> emulators_;
  std::unique_ptr<v1::Trainer::Stub> trainer_;
  const std::vector<InputRange> inputs_;
};

double Percentile(std::vector<double>& sorted, double q) {
  if (sorted.empty()) return 0.0;
  const size_t i =
      std::min(sorted.size() - 1, static_cast<size_t>(q * sorted.size()));
  return sorted[i];
}

// Returns the JSON line of the merged records.
std::string Report(const Options& options, double seconds,
                   std::vector<Record>& records) {
  std::vector<std::string> kinds;
  int64_t total_errors = 0;
  std::vector<std::string> samples;
  for (int k = 0; k < kNumKinds; ++k) {
    std::vector<double> micros;
    int64_t errors = 0;
    for (Record& r : records) {
      micros.insert(micros.end(), r.micros[k].begin(), r.micros[k].end());
      errors += r.errors[k];
    }
    total_errors += errors;
    std::sort(micros.begin(), micros.end());
    std::map<int, int64_t> histogram;
    for (double m : micros) ++histogram[Bucket(m)];
    std::vector<std::string> buckets;
    for (const auto& [bucket, count] : histogram) {
      buckets.push_back(absl::StrCat("\"", bucket, "\":", count));
    }
    const int64_t calls = static_cast<int64_t>(micros.size()) + errors;
    kinds.push_back(absl::StrCat(
        "\"", kKindNames[k], "\":{\"calls\":", calls, ",\"ok\":", micros.size(),
        ",\"errors\":", errors, ",\"calls_per_second\":", calls / seconds,
        ",\"p50_us\":", Percentile(micros, 0.50),
        ",\"p99_us\":", Percentile(micros, 0.99), ",\"histogram\":{",
        absl::StrJoin(buckets, ","), "}}"));
  }
  for (const Record& r : records) {
    for (const std::string& s : r.error_samples) {
      if (samples.size() < 5) samples.push_back(s);
    }
  }
  std::vector<std::string> quoted;
  for (std::string s : samples) {
    // Keep the line valid JSON whatever the server said.
    std::string clean;
    for (char c : s) {
      if (c == '"' || c == '\\') clean += '\\';
      clean += (static_cast<unsigned char>(c) < 0x20) ? ' ' : c;
    }
    quoted.push_back(absl::StrCat("\"", clean, "\""));
  }
  return absl::StrCat(
      "{\"seed\":", options.seed, ",\"threads\":", options.threads,
      ",\"seconds\":", seconds, ",\"histogram_growth\":", kGrowth,
      ",\"kinds\":{", absl::StrJoin(kinds, ","), "},\"errors\":", total_errors,
      ",\"error_samples\":[", absl::StrJoin(quoted, ","), "]}");
}

// Returns the model's per-input ranges from its spec (pose, then obstacle
// pose), or an error message.
std::string InputRanges(v1::Emulators::Stub& emulators,
                        const std::string& model,
                        std::vector<InputRange>* ranges) {
  v1::GetModelRequest request;
  request.set_model_id(model);
  v1::Model response;
  grpc::ClientContext context;
  context.set_deadline(std::chrono::system_clock::now() +
                       std::chrono::seconds(10));
  const grpc::Status status = emulators.GetModel(&context, request, &response);
  if (!status.ok()) return absl::StrCat("GetModel: ", status.error_message());
  const v1::EmulatorSpec& spec = response.spec();
  const std::vector<v1::Range> pose = {
      spec.x(),          spec.y(),          spec.theta(),
      spec.obstacle_x(), spec.obstacle_y(), spec.obstacle_theta()};
  for (int i = 0; i < response.num_inputs(); ++i) {
    InputRange range;
    if (response.kind() == v1::EMULATOR_KIND_SENSORS &&
        i < static_cast<int>(pose.size()) && pose[i].hi() > pose[i].lo()) {
      range = {pose[i].lo(), pose[i].hi()};
    }
    ranges->push_back(range);
  }
  return ranges->empty() ? "the model has no inputs" : "";
}

int Run(const Options& options) {
  auto channel =
      grpc::CreateChannel(options.server, grpc::InsecureChannelCredentials());
  if (!channel->WaitForConnected(std::chrono::system_clock::now() +
                                 std::chrono::seconds(10))) {
    std::cerr << "load_bench: cannot reach " << options.server << "\n";
    return 1;
  }
  std::vector<InputRange> ranges;
  {
    auto emulators = v1::Emulators::NewStub(channel);
    const std::string error = InputRanges(*emulators, options.model, &ranges);
    if (!error.empty()) {
      std::cerr << "load_bench: " << error << "\n";
      return 1;
    }
  }
  const LoadClient client(options, channel, std::move(ranges));
  std::vector<Record> records(options.threads);
  const Clock::time_point start = Clock::now();
  const Clock::time_point end =
      start +
      std::chrono::microseconds(static_cast<int64_t>(options.seconds * 1e6));
  std::vector<std::thread> threads;
  for (int t = 0; t < options.threads; ++t) {
    threads.emplace_back(
        [&client, &records, t, end] { records[t] = client.Run(t, end); });
  }
  for (std::thread& t : threads) t.join();
  const double seconds =
      std::chrono::duration<double>(Clock::now() - start).count();
  std::printf("%s\n", Report(options, seconds, records).c_str());
  for (const Record& r : records) {
    for (int64_t e : r.errors) {
      if (e > 0) return 1;
    }
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  Options options;
  std::string watch;
  CLI::App app{"one client process of the roboemu load run"};
  app.add_option("--server", options.server, "host:port of roboemu-server")
      ->required();
  app.add_option("--model", options.model, "model to query")->required();
  app.add_option("--watch", watch, "job ids to watch, comma-separated")
      ->required();
  app.add_option("--seconds", options.seconds, "duration")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  app.add_option("--threads", options.threads, "client threads")
      ->capture_default_str()
      ->check(CLI::Range(1, 256));
  app.add_option("--seed", options.seed, "seed of the inputs and the mix")
      ->capture_default_str();
  app.add_option("--watch-points", options.watch_points,
                 "curve points read per watch")
      ->capture_default_str()
      ->check(CLI::Range(1, 100000));
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : 2;
  }
  options.watch_jobs = absl::StrSplit(watch, ',', absl::SkipEmpty());
  if (options.watch_jobs.empty()) {
    std::cerr << "load_bench: --watch needs at least one job id\n";
    return 2;
  }
  return Run(options);
}
