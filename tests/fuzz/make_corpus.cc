// Writes the seed corpus of the fuzz targets into DIR/<target>/: small valid
// inputs made with the real code (every preset, the standard emulators,
// serialized models, CSV the CLI writes) and near-valid ones one step from
// valid (an unknown name, a field out of range, a NaN, a wrong width, a bad
// checksum). Run it again after a format change:
//   roboemu_fuzz_make_corpus tests/fuzz/corpus
// It never deletes: reproducers kept beside the seeds survive.
#include <google/protobuf/unknown_field_set.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_replace.h"
#include "client/csv.h"
#include "core/base/random.h"
#include "core/emulator/emulator_spec.h"
#include "core/emulator/presets.h"
#include "roboemu/v1/emulators.pb.h"
#include "roboemu/v1/trainer.pb.h"
#include "tests/fuzz/fixed_models.h"

namespace {

namespace v1 = ::roboemu::v1;
namespace fs = std::filesystem;

class CorpusWriter {
 public:
  explicit CorpusWriter(fs::path dir) : dir_(std::move(dir)) {
    fs::create_directories(dir_);
  }
  void Write(const std::string& name, const std::string& bytes) {
    std::ofstream out(dir_ / name, std::ios::binary | std::ios::trunc);
    out << bytes;
    if (!out) {
      std::fprintf(stderr, "cannot write %s\n", (dir_ / name).c_str());
      ok_ = false;
    }
    ++count_;
  }
  // A proto seed, optionally behind the selector byte some targets read.
  void Write(const std::string& name, const google::protobuf::Message& message,
             int selector = -1) {
    std::string bytes = message.SerializeAsString();
    if (selector >= 0) bytes.insert(bytes.begin(), static_cast<char>(selector));
    Write(name, bytes);
  }
  bool ok() const { return ok_; }
  int count() const { return count_; }

 private:
  fs::path dir_;
  bool ok_ = true;
  int count_ = 0;
};

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Options small enough that a fuzz run never waits on them.
void SmallOptions(v1::TrainingOptions* options) {
  options->set_hidden_units(3);
  options->set_training_patterns(20);
  options->set_test_patterns(10);
  options->set_max_cycles(2);
}

void StartJobSeeds(CorpusWriter& out) {
  for (const roboemu::Preset& preset : roboemu::AllPresets()) {
    v1::StartJobRequest request;
    request.set_preset(preset.name);
    out.Write("preset_" + preset.name, request);
  }
  for (const std::string& name : roboemu::StandardEmulatorNames()) {
    v1::StartJobRequest request;
    request.set_standard_emulator(name);
    SmallOptions(request.mutable_options());
    out.Write("standard_" + name, request);
  }
  v1::StartJobRequest base;
  base.set_preset("en1v4");
  SmallOptions(base.mutable_options());
  base.set_display_name("fuzz seed");

  auto variant = [&](const std::string& name, auto change) {
    v1::StartJobRequest request = base;
    change(request);
    out.Write(name, request);
  };
  variant("algorithms_adam", [](v1::StartJobRequest& r) {
    r.mutable_options()->set_algorithm(v1::ALGORITHM_ADAM);
    r.mutable_options()->set_adam_learning_rate(0.01);
    r.mutable_options()->set_precision(v1::PRECISION_DOUBLE);
  });
  variant("algorithms_rprop", [](v1::StartJobRequest& r) {
    r.mutable_options()->set_algorithm(v1::ALGORITHM_RPROP);
  });
  variant("algorithms_lm", [](v1::StartJobRequest& r) {
    r.mutable_options()->set_algorithm(v1::ALGORITHM_LEVENBERG_MARQUARDT);
  });
  variant("custom_l_shape_obstacles", [](v1::StartJobRequest& r) {
    v1::EmulatorSpec* spec = r.mutable_custom_emulator();
    spec->set_base("en3");
    spec->mutable_environment()->set_name("l_shape");
    spec->mutable_environment()->set_wall_thickness(0.3);
    spec->set_num_obstacles(2);
    spec->mutable_vehicle()->set_sensor_range(5.0);
  });
  variant("custom_walls", [](v1::StartJobRequest& r) {
    v1::EmulatorSpec* spec = r.mutable_custom_emulator();
    spec->set_name("two walls");
    v1::Wall* a = spec->mutable_environment()->add_walls();
    a->mutable_normal()->set_y(1.0);
    a->set_offset(0.0);
    v1::Wall* b = spec->mutable_environment()->add_walls();
    b->mutable_normal()->set_x(-1.0);
    b->set_offset(-7.0);
    spec->mutable_x()->set_lo(0.5);
    spec->mutable_x()->set_hi(5.0);
  });
  variant("custom_dynamics", [](v1::StartJobRequest& r) {
    r.clear_preset();
    v1::EmulatorSpec* spec = r.mutable_custom_emulator();
    spec->set_base("dyn1");
    spec->mutable_dynamics()->set_steering(v1::STEERING_MODEL_ACKERMANN);
    spec->mutable_dynamics()->set_wheelbase(1.2);
    spec->set_zero_angle_probability(0.25);
  });
  variant("encoding_flags", [](v1::StartJobRequest& r) {
    r.set_preset("en4v1");
    r.mutable_options()->set_algorithm(v1::ALGORITHM_ADAM);
    r.mutable_options()->set_hidden_layers(2);
    v1::EmulatorEncoding* e = r.mutable_options()->mutable_encoding();
    e->set_form(v1::EMULATOR_FORM_PER_SENSOR);
    e->set_heading_cos_sin(true);
    e->set_relative_obstacles(true);
    e->set_wall_flags(true);
    e->set_obstacle_flags(true);
  });
  // Near-valid: one field wrong each.
  variant("bad_preset", [](v1::StartJobRequest& r) { r.set_preset("en9v9"); });
  variant("bad_no_emulator", [](v1::StartJobRequest& r) { r.clear_preset(); });
  variant("bad_standard",
          [](v1::StartJobRequest& r) { r.set_standard_emulator("en7"); });
  variant("bad_hidden_zero", [](v1::StartJobRequest& r) {
    r.mutable_options()->set_hidden_units(0);
  });
  variant("bad_hidden_over_limit", [](v1::StartJobRequest& r) {
    r.mutable_options()->set_hidden_units(100000);
  });
  variant("bad_patterns_over_limit", [](v1::StartJobRequest& r) {
    r.mutable_options()->set_training_patterns(2000000000);
  });
  variant("bad_nan_rate", [](v1::StartJobRequest& r) {
    r.mutable_options()->set_learning_rate_hidden(kNaN);
  });
  variant("bad_algorithm_enum", [](v1::StartJobRequest& r) {
    r.mutable_options()->set_algorithm(static_cast<v1::Algorithm>(99));
  });
  variant("bad_wall_normal", [](v1::StartJobRequest& r) {
    v1::Wall* w =
        r.mutable_custom_emulator()->mutable_environment()->add_walls();
    w->mutable_normal()->set_x(0.6);
    w->mutable_normal()->set_y(0.6);
  });
  variant("bad_obstacles", [](v1::StartJobRequest& r) {
    r.mutable_custom_emulator()->set_num_obstacles(17);
  });
  variant("bad_range", [](v1::StartJobRequest& r) {
    r.mutable_custom_emulator()->mutable_y()->set_lo(3.0);
    r.mutable_custom_emulator()->mutable_y()->set_hi(1.0);
  });
  variant("bad_environment_name", [](v1::StartJobRequest& r) {
    r.mutable_custom_emulator()->mutable_environment()->set_name("maze");
  });
  variant("bad_max_cycles", [](v1::StartJobRequest& r) {
    r.mutable_options()->set_max_cycles(-1);
  });
  variant("bad_dynamics_steer", [](v1::StartJobRequest& r) {
    r.mutable_custom_emulator()->set_base("dyn1");
    r.mutable_custom_emulator()->mutable_dynamics()->set_max_steer(-1.0);
  });
  out.Write("empty", std::string());
}

// A query row inside the model's input region, from a fixed seed.
void AddRow(roboemu::Rng& rng, int width, v1::QueryRequest* request) {
  v1::Row* row = request->add_inputs();
  for (int c = 0; c < width; ++c) row->add_values(roboemu::Uniform(rng, 0, 4));
}

// The selector byte of query_fuzzer: 0 en1 (3 inputs), 1 en3 (6), 2 dyn1
// (3), 3 the request's own model_id.
void QuerySeeds(CorpusWriter& out) {
  roboemu::Rng rng(7);
  const struct {
    const char* name;
    int selector;
    int width;
  } models[] = {{"en1", 0, 3}, {"en3", 1, 6}, {"dyn1", 2, 3}};
  for (const auto& m : models) {
    for (int rows : {1, 3, 100}) {
      for (bool jacobian : {false, true}) {
        v1::QueryRequest request;
        for (int r = 0; r < rows; ++r) AddRow(rng, m.width, &request);
        request.set_want_jacobian(jacobian);
        out.Write(absl::StrCat(m.name, "_rows", rows, jacobian ? "_jac" : ""),
                  request, m.selector);
      }
    }
    v1::QueryRequest none;
    out.Write(absl::StrCat(m.name, "_no_rows"), none, m.selector);
    v1::QueryRequest narrow;
    AddRow(rng, m.width - 1, &narrow);
    out.Write(absl::StrCat(m.name, "_bad_width"), narrow, m.selector);
    v1::QueryRequest nan;
    AddRow(rng, m.width, &nan);
    nan.mutable_inputs(0)->set_values(0, kNaN);
    out.Write(absl::StrCat(m.name, "_bad_nan"), nan, m.selector);
    v1::QueryRequest huge;
    AddRow(rng, m.width, &huge);
    huge.mutable_inputs(0)->set_values(m.width - 1, 1e300);
    out.Write(absl::StrCat(m.name, "_huge_value"), huge, m.selector);
  }
  v1::QueryRequest unknown;
  unknown.set_model_id("model-does-not-exist");
  AddRow(rng, 3, &unknown);
  out.Write("bad_unknown_model", unknown, 3);
  v1::QueryRequest empty_id;
  AddRow(rng, 3, &empty_id);
  out.Write("bad_empty_model_id", empty_id, 3);
}

bool EmulatorTextSeeds(CorpusWriter& out) {
  std::string en1;
  for (const std::string& name : roboemu::StandardEmulatorNames()) {
    for (int hidden : {1, 3}) {
      absl::StatusOr<std::shared_ptr<const roboemu::TrainedEmulator>> emulator =
          roboemu::fuzz::FixedEmulator(name, hidden);
      if (!emulator.ok()) {
        std::fprintf(stderr, "%s\n", emulator.status().ToString().c_str());
        return false;
      }
      const std::string text = (*emulator)->Serialize();
      if (name == "en1" && hidden == 1) en1 = text;
      out.Write(absl::StrCat(name, "_h", hidden), text);
    }
  }
  // Encoded inputs, two hidden layers, with and without flags.
  roboemu::EmulatorEncoding encoding;
  encoding.form = roboemu::EmulatorForm::kPerSensor;
  encoding.heading_cos_sin = true;
  encoding.relative_obstacles = true;
  for (bool flags : {false, true}) {
    encoding.wall_flags = encoding.obstacle_flags = flags;
    absl::StatusOr<std::shared_ptr<const roboemu::TrainedEmulator>> emulator =
        roboemu::fuzz::FixedEmulator("en4", 3, encoding, 2);
    if (!emulator.ok()) {
      std::fprintf(stderr, "%s\n", emulator.status().ToString().c_str());
      return false;
    }
    out.Write(flags ? "en4_per_sensor_flags" : "en4_per_sensor",
              (*emulator)->Serialize());
  }
  // Near-valid (the target also re-checksums each input, so the edited
  // ones reach the field parsers).
  out.Write("bad_truncated", en1.substr(0, en1.size() / 2));
  std::string flipped = en1;
  flipped[flipped.size() / 3] ^= 1;
  out.Write("bad_checksum", flipped);
  out.Write(
      "bad_version",
      absl::StrReplaceAll(en1, {{"roboemu-emulator 4", "roboemu-emulator 9"}}));
  out.Write("bad_kind",
            absl::StrReplaceAll(en1, {{"kind sensors", "kind cars"}}));
  out.Write("bad_weights_count",
            absl::StrReplaceAll(en1, {{"\nweights ", "\nweights 9"}}));
  out.Write("bad_hidden_units",
            absl::StrReplaceAll(en1, {{"network.hidden_units 1",
                                       "network.hidden_units 2000000000"}}));
  out.Write("bad_name_escape",
            absl::StrReplaceAll(en1, {{"\nname ", "\nname \\x"}}));
  out.Write("no_checksum", en1.substr(0, en1.rfind("checksum ")));
  return true;
}

// csv_fuzzer's selector byte: 0 x,y,theta; 1 go,turn,angle; 2 the six
// obstacle columns; 3 the input's own first line.
void CsvSeeds(CorpusWriter& out) {
  auto csv = [&](const std::string& name, int selector,
                 const std::string& text) {
    out.Write(name, std::string(1, static_cast<char>(selector)) + text);
  };
  roboemu::MatrixXd poses(3, 3);
  poses << 1.5, 2, 0.3, 0.1, 4.4, -3.14159, 5.999, 0, 1e-300;
  csv("poses_formatted", 0,
      roboemu::client::FormatNumericCsv({"x", "y", "theta"}, poses));
  csv("poses_crlf_blank", 0,
      "x, y ,theta\r\n\r\n1,2,3\r\n  \n-0,0x1p-3,1e5\r\n");
  csv("controls", 1, "go,turn,angle\n1,1,0.3\n-1,0,0\n1,-1,-0.7\n");
  csv("obstacles", 2,
      "x,y,theta,obstacle_x,obstacle_y,obstacle_theta\n1.5,2,0.3,4,2.5,1.2\n");
  csv("header_only", 0, "x,y,theta\n");
  csv("own_header", 3, "a,b\n1,2\n3.5,-4e-7\n");
  csv("own_header_spaces", 3, " p , q ,r\n0,0,0\n");
  csv("bad_number", 0, "x,y,theta\n1,2x,3\n");
  csv("bad_inf", 0, "x,y,theta\n1,inf,3\n");
  csv("bad_nan", 1, "go,turn,angle\nnan,0,0\n");
  csv("bad_columns", 0, "x,y,theta\n1,2\n");
  csv("bad_header", 0, "x,theta,y\n1,2,3\n");
  csv("bad_empty_field", 0, "x,y,theta\n1,,3\n");
  csv("bad_overflow", 0, "x,y,theta\n1e400,0,0\n");
  csv("empty", 0, "");
}

// The start_job seeds, and requests whose strings and sizes sit at and just
// past the limits of what a client may store.
void ListingSeeds(CorpusWriter& out) {
  StartJobSeeds(out);
  auto small = [] {
    v1::StartJobRequest request;
    request.set_preset("en1v4");
    SmallOptions(request.mutable_options());
    return request;
  };
  v1::StartJobRequest request = small();
  request.set_display_name(std::string(256, 'n'));
  out.Write("display_name_at_limit", request);
  request.set_display_name(std::string(257, 'n'));
  out.Write("bad_display_name_over_limit", request);
  request.set_display_name("two\nlines");
  out.Write("bad_display_name_newline", request);
  request = small();
  request.GetReflection()->MutableUnknownFields(&request)->AddLengthDelimited(
      1000, std::string(60000, 'u'));
  out.Write("unknown_fields_60k", request);
  request.GetReflection()->MutableUnknownFields(&request)->AddLengthDelimited(
      1001, std::string(10000, 'u'));
  out.Write("bad_unknown_fields_70k", request);
  request = small();
  request.clear_preset();
  v1::EmulatorSpec* spec = request.mutable_custom_emulator();
  spec->set_name(std::string(64, 's'));
  for (int i = 0; i < 64; ++i) {
    v1::Wall* wall = spec->mutable_environment()->add_walls();
    wall->mutable_normal()->set_y(1.0);
    wall->set_offset(0.5 + i);
  }
  out.Write("custom_walls_at_limit", request);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s CORPUS_DIR\n", argv[0]);
    return 2;
  }
  const fs::path root = argv[1];
  CorpusWriter start_job(root / "start_job");
  CorpusWriter query(root / "query");
  CorpusWriter emulator_text(root / "emulator_text");
  CorpusWriter csv(root / "csv");
  CorpusWriter listing(root / "listing");
  StartJobSeeds(start_job);
  ListingSeeds(listing);
  QuerySeeds(query);
  const bool texts = EmulatorTextSeeds(emulator_text);
  CsvSeeds(csv);
  std::printf(
      "wrote %d start_job, %d query, %d emulator_text, %d csv, %d listing "
      "seeds\n",
      start_job.count(), query.count(), emulator_text.count(), csv.count(),
      listing.count());
  return texts && start_job.ok() && query.ok() && emulator_text.ok() &&
                 csv.ok() && listing.ok()
             ? 0
             : 1;
}
