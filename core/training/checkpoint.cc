#include "core/training/checkpoint.h"

#include <cstdint>
#include <cstring>
#include <sstream>
#include <utility>
#include <vector>

#include "absl/strings/str_format.h"
#include "core/base/checksum.h"
#include "core/base/status_macros.h"

namespace roboemu {
namespace {

constexpr absl::string_view kMagic = "roboemu-ckpt";
// Magic, version, payload length before the payload; checksum after it.
constexpr size_t kHeaderBytes = kMagic.size() + 4 + 8;
constexpr size_t kTrailerBytes = 8;

// The run's identity: every option that changes the sequence of weights,
// by name, and the source's sizes. The seed is stored apart (a u64 may not
// fit a double).
std::vector<std::pair<std::string, double>> IdentityFields(
    const TrainingOptions& o, int num_inputs, int num_outputs) {
  return {
      {"source.num_inputs", num_inputs},
      {"source.num_outputs", num_outputs},
      {"training.algorithm", static_cast<double>(o.algorithm)},
      {"training.precision", static_cast<double>(o.precision)},
      {"training.hidden_units", o.hidden_units},
      {"training.hidden_layers", o.hidden_layers},
      {"training.training_patterns", o.training_patterns},
      {"training.test_patterns", o.test_patterns},
      {"training.hidden_init_scale", o.hidden_init_scale},
      {"training.output_init_range", o.output_init_range},
      {"training.learning_rate_hidden", o.learning_rate_hidden},
      {"training.learning_rate_output", o.learning_rate_output},
      {"training.adaptive_rates", o.adaptive_rates ? 1.0 : 0.0},
      {"training.rate_increase", o.rate_increase},
      {"training.rate_decrease", o.rate_decrease},
      {"training.reverse_bad_steps", o.reverse_bad_steps ? 1.0 : 0.0},
      {"training.momentum", o.momentum},
      {"training.weight_noise", o.weight_noise ? 1.0 : 0.0},
      {"training.stall_cycles", o.stall_cycles},
      {"training.stall_relative_improvement", o.stall_relative_improvement},
      {"training.noise_scale", o.noise_scale},
      {"training.adam_learning_rate", o.adam_learning_rate},
      {"training.adam_beta1", o.adam_beta1},
      {"training.adam_beta2", o.adam_beta2},
      {"training.adam_epsilon", o.adam_epsilon},
      {"training.adam_decay", o.adam_decay},
      {"training.adam_decay_cycles", o.adam_decay_cycles},
      {"training.adam_min_learning_rate", o.adam_min_learning_rate},
      {"training.adam_minibatches", o.adam_minibatches},
      {"training.rprop_initial_step", o.rprop_initial_step},
      {"training.rprop_increase", o.rprop_increase},
      {"training.rprop_decrease", o.rprop_decrease},
      {"training.rprop_min_step", o.rprop_min_step},
      {"training.rprop_max_step", o.rprop_max_step},
      {"training.lm_initial_damping", o.lm_initial_damping},
      {"training.lm_damping_increase", o.lm_damping_increase},
      {"training.lm_damping_decrease", o.lm_damping_decrease},
      {"training.lm_max_damping", o.lm_max_damping},
      // The chunking fixes the order of every sum, hence the rounding.
      {"training.chunk_size", o.chunk_size},
  };
}

class Writer {
 public:
  void U8(uint8_t v) { out_.push_back(static_cast<char>(v)); }
  void U32(uint32_t v) { Raw(v, 4); }
  void U64(uint64_t v) { Raw(v, 8); }
  void I64(int64_t v) { U64(static_cast<uint64_t>(v)); }
  void F64(double v) {
    uint64_t bits;
    std::memcpy(&bits, &v, sizeof bits);
    U64(bits);
  }
  void Str(absl::string_view s) {
    U64(s.size());
    out_.append(s.data(), s.size());
  }
  void Vec(const VectorXd& v) {
    U64(static_cast<uint64_t>(v.size()));
    for (Eigen::Index i = 0; i < v.size(); ++i) F64(v(i));
  }
  std::string Take() { return std::move(out_); }

 private:
  void Raw(uint64_t v, int bytes) {
    for (int i = 0; i < bytes; ++i) U8(static_cast<uint8_t>(v >> (8 * i)));
  }
  std::string out_;
};

// The unsigned integer in `bytes`, least significant byte first.
uint64_t LittleEndian(absl::string_view bytes) {
  uint64_t x = 0;
  for (size_t i = 0; i < bytes.size(); ++i) {
    x |= static_cast<uint64_t>(static_cast<unsigned char>(bytes[i])) << (8 * i);
  }
  return x;
}

// Reads the payload; every read past its end is DataLoss.
class Reader {
 public:
  explicit Reader(absl::string_view in) : in_(in) {}

  absl::Status U8(uint8_t* v) { return Int(1, v); }
  absl::Status U32(uint32_t* v) { return Int(4, v); }
  absl::Status U64(uint64_t* v) { return Int(8, v); }
  absl::Status I64(int64_t* v) { return Int(8, v); }
  absl::Status F64(double* v) {
    uint64_t bits;
    RETURN_IF_ERROR(U64(&bits));
    std::memcpy(v, &bits, sizeof bits);
    return absl::OkStatus();
  }
  absl::Status Str(std::string* s) {
    uint64_t n;
    RETURN_IF_ERROR(U64(&n));
    if (n > in_.size()) return Truncated();
    s->assign(in_.data(), n);
    in_.remove_prefix(n);
    return absl::OkStatus();
  }
  // A vector of exactly `size` doubles.
  absl::Status Vec(int size, VectorXd* v) {
    uint64_t n;
    RETURN_IF_ERROR(U64(&n));
    if (n != static_cast<uint64_t>(size)) {
      return absl::DataLossError(absl::StrFormat(
          "resume_from: checkpoint vector of %d values, expected %d", n, size));
    }
    if (n * 8 > in_.size()) return Truncated();
    v->resize(size);
    for (int i = 0; i < size; ++i) RETURN_IF_ERROR(F64(&(*v)(i)));
    return absl::OkStatus();
  }
  bool empty() const { return in_.empty(); }

 private:
  static absl::Status Truncated() {
    return absl::DataLossError("resume_from: checkpoint payload is truncated");
  }
  // The next `bytes` bytes, little-endian, as a T.
  template <typename T>
  absl::Status Int(int bytes, T* v) {
    if (in_.size() < static_cast<size_t>(bytes)) return Truncated();
    *v = static_cast<T>(LittleEndian(in_.substr(0, bytes)));
    in_.remove_prefix(bytes);
    return absl::OkStatus();
  }
  absl::string_view in_;
};

// Checks the identity part of the payload against this run's.
absl::Status CheckIdentity(Reader& in, const TrainingOptions& options,
                           int num_inputs, int num_outputs) {
  const auto expected = IdentityFields(options, num_inputs, num_outputs);
  uint32_t count;
  RETURN_IF_ERROR(in.U32(&count));
  if (count != expected.size()) {
    return absl::InvalidArgumentError(absl::StrFormat(
        "resume_from: checkpoint identifies its run by %d fields, this build "
        "by %d",
        count, expected.size()));
  }
  for (const auto& [name, value] : expected) {
    std::string stored_name;
    double stored;
    RETURN_IF_ERROR(in.Str(&stored_name));
    RETURN_IF_ERROR(in.F64(&stored));
    if (stored_name != name) {
      return absl::InvalidArgumentError(
          absl::StrFormat("resume_from: checkpoint has field %s where this "
                          "build expects %s",
                          stored_name, name));
    }
    if (!(stored == value)) {
      return absl::InvalidArgumentError(absl::StrFormat(
          "resume_from: checkpoint was taken with %s = %.17g, this run has "
          "%.17g",
          name, stored, value));
    }
  }
  uint64_t seed;
  RETURN_IF_ERROR(in.U64(&seed));
  if (seed != options.seed) {
    return absl::InvalidArgumentError(absl::StrFormat(
        "resume_from: checkpoint was taken with training.seed = %d, this run "
        "has %d",
        seed, options.seed));
  }
  return absl::OkStatus();
}

absl::Status ReadState(Reader& in, int n, TrainerState* s) {
  std::string rng_text;
  RETURN_IF_ERROR(in.Str(&rng_text));
  std::istringstream rng_in(rng_text);
  rng_in >> s->rng;
  if (rng_in.fail()) {
    return absl::DataLossError("resume_from: checkpoint Rng state is corrupt");
  }
  RETURN_IF_ERROR(in.I64(&s->cycle));
  RETURN_IF_ERROR(in.F64(&s->elapsed_seconds));
  RETURN_IF_ERROR(in.Vec(n, &s->weights));
  RETURN_IF_ERROR(in.F64(&s->error));
  RETURN_IF_ERROR(in.Vec(n, &s->gradient));
  RETURN_IF_ERROR(in.Vec(n, &s->best_weights));
  RETURN_IF_ERROR(in.F64(&s->best_error));
  GradientDescentState& gd = s->gd;
  RETURN_IF_ERROR(in.F64(&gd.rate_hidden));
  RETURN_IF_ERROR(in.F64(&gd.rate_output));
  RETURN_IF_ERROR(in.Vec(n, &gd.velocity));
  RETURN_IF_ERROR(in.F64(&gd.stall_reference_error));
  RETURN_IF_ERROR(in.I64(&gd.stall_start_cycle));
  uint8_t noise_pending;
  RETURN_IF_ERROR(in.U8(&noise_pending));
  gd.noise_pending = noise_pending != 0;
  RETURN_IF_ERROR(in.Vec(n, &s->rprop.step));
  RETURN_IF_ERROR(in.Vec(n, &s->rprop.previous_gradient));
  RETURN_IF_ERROR(in.Vec(n, &s->rprop.previous_update));
  RETURN_IF_ERROR(in.F64(&s->rprop.previous_error));
  RETURN_IF_ERROR(in.Vec(n, &s->adam.m));
  RETURN_IF_ERROR(in.Vec(n, &s->adam.v));
  RETURN_IF_ERROR(in.I64(&s->adam.t));
  RETURN_IF_ERROR(in.F64(&s->lm.damping));
  if (s->cycle < 0 || noise_pending > 1) {
    return absl::DataLossError("resume_from: checkpoint state is corrupt");
  }
  if (!in.empty()) {
    return absl::DataLossError(
        "resume_from: checkpoint payload has trailing bytes");
  }
  return absl::OkStatus();
}

}  // namespace

std::string EncodeCheckpoint(const TrainingOptions& options, int num_inputs,
                             int num_outputs, const TrainerState& s) {
  Writer payload;
  const auto identity = IdentityFields(options, num_inputs, num_outputs);
  payload.U32(static_cast<uint32_t>(identity.size()));
  for (const auto& [name, value] : identity) {
    payload.Str(name);
    payload.F64(value);
  }
  payload.U64(options.seed);
  std::ostringstream rng_out;
  rng_out << s.rng;
  payload.Str(rng_out.str());
  payload.I64(s.cycle);
  payload.F64(s.elapsed_seconds);
  payload.Vec(s.weights);
  payload.F64(s.error);
  payload.Vec(s.gradient);
  payload.Vec(s.best_weights);
  payload.F64(s.best_error);
  payload.F64(s.gd.rate_hidden);
  payload.F64(s.gd.rate_output);
  payload.Vec(s.gd.velocity);
  payload.F64(s.gd.stall_reference_error);
  payload.I64(s.gd.stall_start_cycle);
  payload.U8(s.gd.noise_pending ? 1 : 0);
  payload.Vec(s.rprop.step);
  payload.Vec(s.rprop.previous_gradient);
  payload.Vec(s.rprop.previous_update);
  payload.F64(s.rprop.previous_error);
  payload.Vec(s.adam.m);
  payload.Vec(s.adam.v);
  payload.I64(s.adam.t);
  payload.F64(s.lm.damping);
  const std::string body = payload.Take();

  Writer header;
  header.U32(kCheckpointVersion);
  header.U64(body.size());
  std::string out(kMagic);
  out += header.Take();
  out += body;
  Writer trailer;
  trailer.U64(Fnv1a64(out));
  out += trailer.Take();
  return out;
}

absl::Status DecodeCheckpoint(absl::string_view bytes,
                              const TrainingOptions& options, int num_inputs,
                              int num_outputs, int num_parameters,
                              TrainerState* state) {
  if (bytes.size() < kHeaderBytes + kTrailerBytes) {
    return absl::DataLossError(absl::StrFormat(
        "resume_from: checkpoint is truncated (%d bytes)", bytes.size()));
  }
  if (bytes.substr(0, kMagic.size()) != kMagic) {
    return absl::DataLossError("resume_from: not a roboemu checkpoint");
  }
  const uint64_t payload_size =
      LittleEndian(bytes.substr(kMagic.size() + 4, 8));
  if (payload_size != bytes.size() - kHeaderBytes - kTrailerBytes) {
    return absl::DataLossError(absl::StrFormat(
        "resume_from: checkpoint is truncated or padded (%d payload bytes "
        "declared, %d present)",
        payload_size, bytes.size() - kHeaderBytes - kTrailerBytes));
  }
  const absl::string_view checked = bytes.substr(0, bytes.size() - 8);
  if (Fnv1a64(checked) != LittleEndian(bytes.substr(bytes.size() - 8))) {
    return absl::DataLossError(
        "resume_from: checkpoint checksum mismatch (corrupt)");
  }
  const uint64_t version = LittleEndian(bytes.substr(kMagic.size(), 4));
  if (version != kCheckpointVersion) {
    return absl::InvalidArgumentError(absl::StrFormat(
        "resume_from: checkpoint format version %d is not supported (this "
        "build reads %d)",
        version, kCheckpointVersion));
  }
  Reader in(bytes.substr(kHeaderBytes, payload_size));
  RETURN_IF_ERROR(CheckIdentity(in, options, num_inputs, num_outputs));
  TrainerState decoded;
  RETURN_IF_ERROR(ReadState(in, num_parameters, &decoded));
  *state = std::move(decoded);
  return absl::OkStatus();
}

}  // namespace roboemu
