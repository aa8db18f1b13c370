// FANN peer of bench/training_benchmark.cc: one batch training cycle.
//
// The same network as ours (docs/model.md §6): I inputs, H tanh hidden units
// (FANN_SIGMOID_SYMMETRIC with steepness 1, which is exactly tanh), O linear
// outputs, a bias neuron on both layers; trained with FANN_TRAIN_BATCH, one
// fann_train_epoch() per cycle (forward, backward and slope accumulation over
// all N patterns, then one weight update). FANN 2.2 is single-threaded.
//
// Built twice from this file: against floatfann (fann_type = float) and, with
// ROBOEMU_FANN_DOUBLE, against doublefann (fann_type = double).
//
// Usage: fann_peer_<precision> [--shapes=3-40-34,...] [--patterns=400,...]
//                              [--min_time=0.5] [--warmup=1]
//                              [--repetitions=1]
// Prints one JSON object per configuration on stdout.
#ifdef ROBOEMU_FANN_DOUBLE
#include <doublefann.h>
#else
#include <floatfann.h>
#endif

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

namespace {

#ifdef ROBOEMU_FANN_DOUBLE
constexpr char kPrecision[] = "double";
#else
constexpr char kPrecision[] = "float";
#endif

struct Shape {
  int inputs;
  int hidden;
  int outputs;
  std::string name;
};

std::vector<std::string> Split(const std::string& s, char sep) {
  std::vector<std::string> parts;
  size_t start = 0;
  while (start <= s.size()) {
    size_t end = s.find(sep, start);
    if (end == std::string::npos) end = s.size();
    if (end > start) parts.push_back(s.substr(start, end - start));
    start = end + 1;
  }
  return parts;
}

bool ParseShape(const std::string& s, Shape* shape) {
  std::vector<std::string> parts = Split(s, '-');
  if (parts.size() != 3) return false;
  shape->inputs = std::atoi(parts[0].c_str());
  shape->hidden = std::atoi(parts[1].c_str());
  shape->outputs = std::atoi(parts[2].c_str());
  shape->name = s;
  return shape->inputs > 0 && shape->hidden > 0 && shape->outputs > 0;
}

// A tiny deterministic generator (SplitMix64), values in [-1, 1] like the
// scaled patterns of docs/model.md §6; the values do not affect FANN's speed.
class Values {
 public:
  explicit Values(uint64_t seed) : state_(seed) {}
  double Next() {
    uint64_t z = (state_ += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    z ^= z >> 31;
    return 2.0 * static_cast<double>(z >> 11) / 9007199254740992.0 - 1.0;
  }

 private:
  uint64_t state_;
};

// Returns the median over `repetitions` timings of the mean seconds per
// cycle, and the number of timed cycles.
double TimeCycles(const Shape& shape, int n, double min_time, int warmup,
                  int repetitions, int64_t* cycles) {
  fann* ann =
      fann_create_standard(3, shape.inputs, shape.hidden, shape.outputs);
  fann_set_activation_function_hidden(ann, FANN_SIGMOID_SYMMETRIC);
  fann_set_activation_steepness_hidden(ann, 1.0);
  fann_set_activation_function_output(ann, FANN_LINEAR);
  fann_set_activation_steepness_output(ann, 1.0);
  fann_set_training_algorithm(ann, FANN_TRAIN_BATCH);
  fann_set_learning_rate(ann, 0.01f);
  fann_set_train_error_function(ann, FANN_ERRORFUNC_LINEAR);
  fann_randomize_weights(ann, -0.1, 0.1);

  fann_train_data* data = fann_create_train(n, shape.inputs, shape.outputs);
  Values values(1);
  for (int p = 0; p < n; ++p) {
    for (int i = 0; i < shape.inputs; ++i) {
      data->input[p][i] = static_cast<fann_type>(values.Next());
    }
    for (int o = 0; o < shape.outputs; ++o) {
      data->output[p][o] = static_cast<fann_type>(values.Next());
    }
  }

  float mse = 0.0f;
  for (int i = 0; i < warmup; ++i) mse += fann_train_epoch(ann, data);
  using Clock = std::chrono::steady_clock;
  std::vector<double> means;
  int64_t total = 0;
  for (int r = 0; r < repetitions; ++r) {
    const Clock::time_point start = Clock::now();
    double elapsed = 0.0;
    int64_t count = 0;
    while (elapsed < min_time) {
      mse += fann_train_epoch(ann, data);
      ++count;
      elapsed = std::chrono::duration<double>(Clock::now() - start).count();
    }
    means.push_back(elapsed / static_cast<double>(count));
    total += count;
  }
  std::sort(means.begin(), means.end());
  // Keeps the result alive and flags a diverged run.
  if (!(mse == mse)) std::fprintf(stderr, "fann_peer: MSE is NaN\n");
  fann_destroy_train(data);
  fann_destroy(ann);
  *cycles = total;
  return means[means.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  std::string shapes = "3-40-34,6-40-34,3-20-3";
  std::string patterns = "400,4000,40000";
  double min_time = 0.5;
  int warmup = 1;
  int repetitions = 1;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    const size_t eq = arg.find('=');
    const std::string key = arg.substr(0, eq);
    const std::string value = eq == std::string::npos ? "" : arg.substr(eq + 1);
    if (key == "--shapes") {
      shapes = value;
    } else if (key == "--patterns") {
      patterns = value;
    } else if (key == "--min_time") {
      min_time = std::atof(value.c_str());
    } else if (key == "--repetitions") {
      repetitions = std::max(1, std::atoi(value.c_str()));
    } else if (key == "--warmup") {
      warmup = std::atoi(value.c_str());
    } else {
      std::fprintf(stderr, "fann_peer: unknown flag %s\n", arg.c_str());
      return 2;
    }
  }
  for (const std::string& shape_name : Split(shapes, ',')) {
    Shape shape;
    if (!ParseShape(shape_name, &shape)) {
      std::fprintf(stderr, "fann_peer: --shapes: bad shape %s\n",
                   shape_name.c_str());
      return 2;
    }
    for (const std::string& n_text : Split(patterns, ',')) {
      const int n = std::atoi(n_text.c_str());
      if (n <= 0) {
        std::fprintf(stderr, "fann_peer: --patterns: bad count %s\n",
                     n_text.c_str());
        return 2;
      }
      int64_t cycles = 0;
      const double seconds =
          TimeCycles(shape, n, min_time, warmup, repetitions, &cycles);
      std::printf(
          "{\"kind\": \"result\", \"impl\": \"fann\", \"variant\": "
          "\"train_epoch_batch\", \"shape\": \"%s\", \"n\": %d, "
          "\"threads\": 1, \"precision\": \"%s\", \"seconds_per_cycle\": "
          "%.9g, \"iterations\": %lld}\n",
          shape.name.c_str(), n, kPrecision, seconds,
          static_cast<long long>(cycles));
      std::fflush(stdout);
    }
  }
  return 0;
}
