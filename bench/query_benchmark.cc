// Query latency and throughput of roboemu-server, measured from a separate
// client process over loopback: p50/p99 of one-row Query calls
// and rows per second of batched calls, in the nested (Row) and the packed
// layout. It trains a tiny model through the
// server first. Without --server it starts the roboemu-server binary itself
// on a free port with a temporary store and stops it (SIGTERM) at the end.
// With --training-jobs N the calls are timed while N long jobs train on the
// same server (stopped at the end): what training costs a querying client.
//
// With --in-flight N the packed batches are also sent by N threads at once
// over the one channel: the throughput of a client that keeps N calls in
// flight rather than waiting for each answer. --streams calls of
// QueryStream with --stream-rows rows each give the streamed rate.
//
//   roboemu_query_benchmark [--server ADDR] [--calls 5000] [--batches 50]
//                           [--batch-rows 1000] [--hidden 40]
//                           [--training-jobs 0] [--in-flight 1]
//                           [--streams 5] [--stream-rows 100000]
#include <grpcpp/grpcpp.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "client/embedded_server.h"
#include "core/base/process_tuning.h"
#include "core/base/random.h"
#include "roboemu/v1/emulators.grpc.pb.h"
#include "roboemu/v1/trainer.grpc.pb.h"

namespace {

namespace v1 = ::roboemu::v1;
using Clock = std::chrono::steady_clock;

struct Options {
  std::string server;  // empty: start our own
  std::string server_binary = ROBOEMU_SERVER_BINARY;
  int warmup = 500;
  int calls = 5000;
  int batches = 50;
  int batch_rows = 1000;
  int hidden = 40;
  int training_jobs = 0;
  int in_flight = 1;
  int streams = 5;
  int stream_rows = 100000;
};

double Percentile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  const size_t i = std::min(v.size() - 1, static_cast<size_t>(q * v.size()));
  return v[i];
}

void AddRandomPose(roboemu::Rng& rng, v1::QueryRequest* request) {
  // en1's pose region (docs/model.md §6): x in [0, 6), y in [0, 4.5), any
  // heading.
  v1::Row* row = request->add_inputs();
  row->add_values(roboemu::Uniform(rng, 0, 6));
  row->add_values(roboemu::Uniform(rng, 0, 4.5));
  row->add_values(roboemu::Uniform(rng, -3.14159, 3.14159));
}

int Run(const Options& options) {
  // Without --server, our own (the CLI's embedded server: a temporary
  // store, its log in a file so that the table stays readable).
  std::unique_ptr<roboemu::client::EmbeddedServer> own;
  std::string address = options.server;
  if (address.empty()) {
    absl::StatusOr<std::unique_ptr<roboemu::client::EmbeddedServer>> started =
        roboemu::client::EmbeddedServer::Start(
            options.server_binary,
            std::max(1, static_cast<int>(std::thread::hardware_concurrency())));
    if (!started.ok()) {
      std::cerr << "cannot start " << options.server_binary << ": "
                << started.status() << "\n";
      return 1;
    }
    own = *std::move(started);
    address = own->address();
  }
  auto channel =
      grpc::CreateChannel(address, grpc::InsecureChannelCredentials());
  if (!channel->WaitForConnected(std::chrono::system_clock::now() +
                                 std::chrono::seconds(10))) {
    std::cerr << "cannot reach server at " << address << "\n";
    return 1;
  }
  auto trainer = v1::Trainer::NewStub(channel);
  auto emulators = v1::Emulators::NewStub(channel);

  auto start_job = [&](const v1::StartJobRequest& request) -> std::string {
    grpc::ClientContext context;
    v1::StartJobResponse started;
    const grpc::Status s = trainer->StartJob(&context, request, &started);
    if (!s.ok()) {
      std::cerr << "StartJob: " << s.error_message() << "\n";
      std::exit(1);
    }
    return started.job_id();
  };
  // A small en1 model: its size, not its accuracy, sets the query cost.
  v1::StartJobRequest start;
  start.set_preset("en1v4");
  start.set_display_name("query_benchmark");
  start.mutable_options()->set_hidden_units(options.hidden);
  start.mutable_options()->set_training_patterns(200);
  start.mutable_options()->set_test_patterns(100);
  start.mutable_options()->set_max_cycles(20);
  const std::string model_job = start_job(start);
  std::string model_id;
  {
    grpc::ClientContext context;
    v1::WatchJobRequest watch;
    watch.set_job_id(model_job);
    auto reader = trainer->WatchJob(&context, watch);
    v1::WatchJobResponse event;
    while (reader->Read(&event)) {
      if (event.has_final_job()) model_id = event.final_job().model_id();
    }
    const grpc::Status s = reader->Finish();
    if (!s.ok() || model_id.empty()) {
      std::cerr << "training failed: " << s.error_message() << "\n";
      return 1;
    }
  }

  // Long jobs (en1v10, as the load benchmark's) that keep the cores busy
  // while the calls are timed; each has trained before the timing starts.
  std::vector<std::string> training;
  for (int i = 0; i < options.training_jobs; ++i) {
    v1::StartJobRequest job;
    job.set_preset("en1v10");
    job.mutable_options()->set_seed(i + 1);
    job.mutable_options()->set_max_cycles(5'000'000);
    job.mutable_options()->set_report_every(100);
    training.push_back(start_job(job));
  }
  for (const std::string& id : training) {
    for (int64_t cycles = 0; cycles < 500;) {
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
      grpc::ClientContext context;
      v1::GetJobRequest get;
      get.set_job_id(id);
      v1::Job job;
      const grpc::Status s = trainer->GetJob(&context, get, &job);
      if (!s.ok() || job.state() != v1::JOB_STATE_RUNNING) {
        std::cerr << "job " << id << " is not training: " << s.error_message()
                  << "\n";
        return 1;
      }
      cycles = job.cycles();
    }
  }

  roboemu::Rng rng(12345);
  // The answer's message is reused from call to call, as a client asking
  // batch after batch would: its repeated fields keep their capacity.
  auto query = [&](const v1::QueryRequest& request,
                   v1::QueryResponse& response) {
    response.Clear();
    grpc::ClientContext context;
    context.set_deadline(std::chrono::system_clock::now() +
                         std::chrono::seconds(30));
    const grpc::Status s = emulators->Query(&context, request, &response);
    // 34 outputs a row (en1).
    const int answered = request.inputs_size() > 0
                             ? response.outputs_size()
                             : response.packed_outputs_size() / 34;
    if (!s.ok() || answered != request.inputs_size() + request.row_count()) {
      std::cerr << "Query: " << s.error_message() << "\n";
      std::exit(1);
    }
  };

  // One-row latency.
  std::vector<v1::QueryRequest> singles(options.warmup + options.calls);
  for (v1::QueryRequest& r : singles) {
    r.set_model_id(model_id);
    AddRandomPose(rng, &r);
  }
  v1::QueryResponse answer;
  for (int i = 0; i < options.warmup; ++i) query(singles[i], answer);
  std::vector<double> micros;
  micros.reserve(options.calls);
  const Clock::time_point single_start = Clock::now();
  for (int i = 0; i < options.calls; ++i) {
    const Clock::time_point t0 = Clock::now();
    query(singles[options.warmup + i], answer);
    micros.push_back(
        std::chrono::duration<double, std::micro>(Clock::now() - t0).count());
  }
  const double single_seconds =
      std::chrono::duration<double>(Clock::now() - single_start).count();

  // Batch throughput, nested and packed: the same rows.
  std::vector<v1::QueryRequest> batches(options.batches + 2);
  std::vector<v1::QueryRequest> packed(batches.size());
  for (size_t i = 0; i < batches.size(); ++i) {
    batches[i].set_model_id(model_id);
    for (int k = 0; k < options.batch_rows; ++k) {
      AddRandomPose(rng, &batches[i]);
    }
    packed[i].set_model_id(model_id);
    packed[i].set_row_count(options.batch_rows);
    for (const v1::Row& row : batches[i].inputs()) {
      for (double v : row.values()) packed[i].add_packed(v);
    }
  }
  // Milliseconds of each timed call, after two warm-up calls.
  auto time_batches = [&](const std::vector<v1::QueryRequest>& requests,
                          double* seconds) {
    query(requests[0], answer);
    query(requests[1], answer);
    std::vector<double> ms;
    const Clock::time_point start = Clock::now();
    for (size_t i = 2; i < requests.size(); ++i) {
      const Clock::time_point t0 = Clock::now();
      query(requests[i], answer);
      ms.push_back(
          std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
    }
    *seconds = std::chrono::duration<double>(Clock::now() - start).count();
    return ms;
  };
  double batch_seconds = 0.0, packed_seconds = 0.0;
  const std::vector<double> batch_ms = time_batches(batches, &batch_seconds);
  const std::vector<double> packed_ms = time_batches(packed, &packed_seconds);
  // The same packed calls from in_flight threads at once, each its share.
  double concurrent_seconds = 0.0;
  if (options.in_flight > 1) {
    std::vector<std::thread> senders;
    const Clock::time_point start = Clock::now();
    for (int t = 0; t < options.in_flight; ++t) {
      senders.emplace_back([&, t] {
        v1::QueryResponse own_answer;
        for (size_t i = 2 + t; i < packed.size(); i += options.in_flight) {
          query(packed[i], own_answer);
        }
      });
    }
    for (std::thread& sender : senders) sender.join();
    concurrent_seconds =
        std::chrono::duration<double>(Clock::now() - start).count();
  }

  // Large queries streamed back in chunks, one call at a time.
  v1::QueryRequest streamed;
  streamed.set_model_id(model_id);
  streamed.set_row_count(options.stream_rows);
  // The first batch's poses over and over: the rate, not the values, counts.
  const google::protobuf::RepeatedField<double>& poses = packed[0].packed();
  for (int i = 0; i < options.stream_rows; ++i) {
    const int row = i % options.batch_rows;
    for (int c = 0; c < 3; ++c) streamed.add_packed(poses[3 * row + c]);
  }
  std::vector<double> stream_ms;
  double stream_seconds = 0.0;
  for (int call = 0; call < options.streams; ++call) {
    const Clock::time_point t0 = Clock::now();
    grpc::ClientContext context;
    context.set_deadline(std::chrono::system_clock::now() +
                         std::chrono::seconds(300));
    std::unique_ptr<grpc::ClientReader<v1::QueryChunk>> reader =
        emulators->QueryStream(&context, streamed);
    v1::QueryChunk chunk;
    int64_t answered = 0;
    while (reader->Read(&chunk)) answered += chunk.row_count();
    const grpc::Status s = reader->Finish();
    if (!s.ok() || answered != options.stream_rows) {
      std::cerr << "QueryStream: " << s.error_message() << "\n";
      return 1;
    }
    stream_ms.push_back(
        std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
    stream_seconds += stream_ms.back() / 1e3;
  }

  std::printf(
      "roboemu query benchmark: server %s, model %s (3-%d-34), "
      "loopback, one client, %d jobs training\n",
      address.c_str(), model_id.c_str(), options.hidden, options.training_jobs);
  std::printf("%-28s %10s %10s %10s %14s\n", "case", "p50", "p99", "mean",
              "throughput");
  std::printf("%-28s %8.1fus %8.1fus %8.1fus %10.0f q/s\n",
              absl::StrFormat("Query 1 row x %d", options.calls).c_str(),
              Percentile(micros, 0.50), Percentile(micros, 0.99),
              single_seconds * 1e6 / options.calls,
              options.calls / single_seconds);
  auto print_batches = [&](const char* layout, const std::vector<double>& ms,
                           double seconds) {
    std::printf(
        "%-28s %8.2fms %8.2fms %8.2fms %10.0f rows/s\n",
        absl::StrFormat("Query %d rows x %d %s", options.batch_rows,
                        options.batches, layout)
            .c_str(),
        Percentile(ms, 0.50), Percentile(ms, 0.99),
        seconds * 1e3 / options.batches,
        static_cast<double>(options.batch_rows) * options.batches / seconds);
  };
  print_batches("rows", batch_ms, batch_seconds);
  print_batches("packed", packed_ms, packed_seconds);
  if (options.in_flight > 1) {
    std::printf(
        "%-28s %32s %10.0f rows/s\n",
        absl::StrFormat("  packed, %d in flight", options.in_flight).c_str(),
        "",
        static_cast<double>(options.batch_rows) * options.batches /
            concurrent_seconds);
  }
  std::printf("%-28s %8.2fms %8.2fms %8.2fms %10.0f rows/s\n",
              absl::StrFormat("QueryStream %d rows x %d", options.stream_rows,
                              options.streams)
                  .c_str(),
              Percentile(stream_ms, 0.50), Percentile(stream_ms, 0.99),
              stream_seconds * 1e3 / options.streams,
              static_cast<double>(options.stream_rows) * options.streams /
                  stream_seconds);
  for (const std::string& id : training) {
    grpc::ClientContext context;
    v1::StopJobRequest stop;
    stop.set_job_id(id);
    v1::Job stopped;
    const grpc::Status s = trainer->StopJob(&context, stop, &stopped);
    if (!s.ok()) {
      std::cerr << "StopJob " << id << ": " << s.error_message() << "\n";
    }
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  roboemu::TuneProcess();  // as the CLI and the server run
  Options options;
  CLI::App app{"roboemu Query latency and throughput over loopback"};
  app.add_option("--server", options.server,
                 "a running server (default: start roboemu-server)");
  app.add_option("--server-binary", options.server_binary,
                 "roboemu-server to start")
      ->capture_default_str();
  app.add_option("--warmup", options.warmup, "untimed one-row calls")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  app.add_option("--calls", options.calls, "timed one-row calls")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  app.add_option("--training-jobs", options.training_jobs,
                 "long jobs training while the calls are timed")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  app.add_option("--batches", options.batches, "timed batch calls")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  app.add_option("--batch-rows", options.batch_rows, "rows per batch")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  app.add_option("--in-flight", options.in_flight,
                 "packed calls sent at once for a throughput run too")
      ->capture_default_str()
      ->check(CLI::Range(1, 64));
  app.add_option("--streams", options.streams, "timed QueryStream calls")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  app.add_option("--stream-rows", options.stream_rows,
                 "rows per QueryStream call")
      ->capture_default_str()
      ->check(CLI::Range(1, 10000000));
  app.add_option("--hidden", options.hidden, "hidden units of the model")
      ->capture_default_str()
      ->check(CLI::Range(1, 4096));
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : 2;
  }
  return Run(options);
}
