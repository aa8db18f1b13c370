// The portable text form of TrainedEmulator (Serialize, Parse): version 4
// as written now, the committed texts of versions 1 to 3, the metadata
// block, and the worked example of docs/model-format.md.
#include <cmath>
#include <cstdint>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_split.h"
#include "absl/strings/string_view.h"
#include "core/base/geometry.h"
#include "core/base/random.h"
#include "core/emulator/encoding.h"
#include "core/emulator/test_emulators.h"
#include "core/emulator/trained_emulator.h"
#include "core/nn/network.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace roboemu {
namespace {

using test_emulators::MakeEncoding;
using test_emulators::RandomEmulator;
using test_emulators::TinyNetwork;
using test_emulators::TinySpec;
using ::testing::ElementsAreArray;
using ::testing::HasSubstr;
using ::testing::Not;

// FNV-1a 64's offset bases: the published one (version 4) and the one
// versions 1 to 3 used; the prime is the published 1099511628211.
constexpr uint64_t kStandardBasis = 14695981039346656037ULL;
constexpr uint64_t kLegacyBasis = 1469598103934665603ULL;

uint64_t Fnv1a64(absl::string_view bytes, uint64_t basis) {
  uint64_t h = basis;
  for (unsigned char c : bytes) {
    h ^= c;
    h *= 1099511628211ULL;
  }
  return h;
}

// `body` (every byte before a checksum line) with a checksum line from
// `basis`.
std::string WithChecksum(absl::string_view body, uint64_t basis) {
  return absl::StrFormat("%schecksum %016x\n", body, Fnv1a64(body, basis));
}

// Everything before the checksum line.
absl::string_view Body(absl::string_view text) {
  return text.substr(0, text.rfind("checksum "));
}

// The lines of `text` between its header and its checksum line, without
// those that start with one of `dropped`.
std::vector<std::string> BodyLines(
    absl::string_view text, const std::vector<absl::string_view>& dropped) {
  std::vector<std::string> lines;
  const std::vector<absl::string_view> all = absl::StrSplit(Body(text), '\n');
  for (size_t i = 1; i + 1 < all.size(); ++i) {
    bool keep = true;
    for (absl::string_view prefix : dropped)
      keep &= !absl::StartsWith(all[i], prefix);
    if (keep) lines.emplace_back(all[i]);
  }
  return lines;
}

// A file of the source tree (ROBOEMU_SOURCE_DIR is set by the build), as
// bytes; an unreadable file fails the test that reads it.
std::string ReadSourceFile(absl::string_view path) {
  const std::string full = absl::StrCat(ROBOEMU_SOURCE_DIR, "/", path);
  std::ifstream in(full, std::ios::binary);
  std::stringstream bytes;
  bytes << in.rdbuf();
  EXPECT_TRUE(in.good()) << "cannot read " << full;
  return bytes.str();
}

// Texts written by earlier builds, committed as they were.
std::string ReadTestdata(absl::string_view name) {
  return ReadSourceFile(absl::StrCat("core/emulator/testdata/", name));
}

// The worked example of docs/model-format.md (its first fenced block that
// starts with a header line), byte for byte; its checksum was computed there
// with the published FNV-1a parameters.
std::string DocumentedExample() {
  const std::string doc = ReadSourceFile("docs/model-format.md");
  const size_t start = doc.find("```\nroboemu-emulator ");
  if (start == std::string::npos) return "";
  const size_t begin = start + 4;
  return doc.substr(begin, doc.find("```", begin) - begin);
}

TEST(TrainedEmulatorTextTest, SerializeParseRoundTripIsExact) {
  // dyn1 with ackermann steering and awkward values.
  EmulatorSpec spec = *StandardEmulatorSpec("dyn1");
  spec.dynamics.steering = SteeringModel::kAckermann;
  spec.dynamics.wheelbase = 1.0 / 3.0;
  spec.dynamics.max_steer = 0.1;
  NetworkWeights n;
  n.num_inputs = 3;
  n.hidden_units = 5;
  n.num_outputs = 3;
  n.weights.resize(5 * 3 + 5 + 3 * 5 + 3);
  Rng rng(9);
  for (Eigen::Index i = 0; i < n.weights.size(); ++i) {
    n.weights[i] = StandardNormal(rng) * 1e-3 / 7.0;
  }
  auto e = *TrainedEmulator::Create(spec, n);
  const std::string text = e->Serialize();
  EXPECT_EQ(text.rfind("roboemu-emulator 4\n", 0), 0u);
  auto back = TrainedEmulator::Parse(text);
  ASSERT_TRUE(back.ok()) << back.status();
  EXPECT_EQ((*back)->Serialize(), text);
  EXPECT_EQ((*back)->network().weights, n.weights);
  EXPECT_EQ((*back)->spec().dynamics.wheelbase, 1.0 / 3.0);
  EXPECT_EQ((*back)->spec().dynamics.steering, SteeringModel::kAckermann);
  MatrixXd in(3, 3);
  in << 1, -1, 0.05,  //
      0, 1, 0.0,      //
      1, 1, 0.1;
  MatrixXd a, b;
  ASSERT_TRUE(e->Query(in, &a, nullptr).ok());
  ASSERT_TRUE((*back)->Query(in, &b, nullptr).ok());
  EXPECT_EQ(a, b);

  // A sensors emulator: walls, name with quotes.
  auto t = *TrainedEmulator::Create(TinySpec(), TinyNetwork());
  auto t2 = TrainedEmulator::Parse(t->Serialize());
  ASSERT_TRUE(t2.ok()) << t2.status();
  EXPECT_EQ((*t2)->spec().name, "tiny \"one\"");
  EXPECT_EQ((*t2)->spec().environment.walls.size(), 1u);
  EXPECT_EQ((*t2)->Serialize(), t->Serialize());
}

TEST(TrainedEmulatorTextTest, ParseRejectsCorruptText) {
  auto e = *TrainedEmulator::Create(TinySpec(), TinyNetwork());
  const std::string text = e->Serialize();
  EXPECT_EQ(TrainedEmulator::Parse("").status().code(),
            absl::StatusCode::kDataLoss);
  EXPECT_EQ(
      TrainedEmulator::Parse(text.substr(0, text.size() / 2)).status().code(),
      absl::StatusCode::kDataLoss);
  // One changed digit in a weight.
  std::string flipped = text;
  const size_t pos = flipped.find("weights ");
  ASSERT_NE(pos, std::string::npos);
  const size_t digit = flipped.find_first_of("123456789", pos + 12);
  flipped[digit] = flipped[digit] == '1' ? '2' : '1';
  EXPECT_EQ(TrainedEmulator::Parse(flipped).status().code(),
            absl::StatusCode::kDataLoss);
  // Garbage.
  EXPECT_FALSE(
      TrainedEmulator::Parse("hello\nchecksum 0000000000000000\n").ok());
}

// The texts in core/emulator/testdata/, as earlier builds wrote them:
// version1.txt: TinySpec() and TinyNetwork() by the build before version 2
// (git 359106b), the version 1 of every model stored then; version2.txt:
// TinySpec() per sensor with cos/sin beams and a 4-2x2-1 network, by the
// build before version 4 (git 2298624); version3.txt: the same with wall
// flags and a 5-2-1 network.
std::string StoredText(int version) {
  return ReadTestdata(absl::StrCat("version", version, ".txt"));
}

TEST(TrainedEmulatorTextTest, ParsesStoredVersion1Text) {
  auto e = TrainedEmulator::Parse(StoredText(1));
  ASSERT_TRUE(e.ok()) << e.status();
  EXPECT_TRUE(IsSeedEncoding((*e)->encoding()));
  EXPECT_EQ((*e)->network().hidden_layers, 1);
  EXPECT_EQ((*e)->network().weights, TinyNetwork().weights);
  EXPECT_EQ((*e)->spec().name, "tiny \"one\"");
  EXPECT_EQ((*e)->metadata(), "");
  // Written again it is version 4: the same lines, those version 1 left
  // out (the encoding and the depth), and a new header and checksum.
  const std::string again = (*e)->Serialize();
  EXPECT_EQ(again.rfind("roboemu-emulator 4\n", 0), 0u);
  EXPECT_THAT(BodyLines(again, {"encoding.", "network.hidden_layers "}),
              ElementsAreArray(BodyLines(StoredText(1), {})));
  EXPECT_EQ(
      again,
      TrainedEmulator::Create(TinySpec(), TinyNetwork()).value()->Serialize());
}

// Weight i of the stored version 2 and 3 texts.
double StoredWeight(int i) { return (i % 7 - 3) * 0.125 + i / 64.0; }

TEST(TrainedEmulatorTextTest, ParsesStoredVersion2And3Texts) {
  struct Case {
    std::string text;
    bool wall_flags;
    int inputs, layers, weights;
    std::vector<absl::string_view> added;  // the lines version 4 adds
  };
  const Case cases[] = {
      {StoredText(2),
       false,
       4,
       2,
       19,
       {"encoding.wall_flags ", "encoding.obstacle_flags "}},
      {StoredText(3), true, 5, 1, 15, {}},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(absl::string_view(c.text).substr(0, 18));
    auto e = TrainedEmulator::Parse(c.text);
    ASSERT_TRUE(e.ok()) << e.status();
    EmulatorEncoding expected =
        MakeEncoding(EmulatorForm::kPerSensor, true, false);
    expected.wall_flags = c.wall_flags;
    EXPECT_EQ((*e)->encoding(), expected);
    EXPECT_EQ((*e)->network().num_inputs, c.inputs);
    EXPECT_EQ((*e)->network().hidden_layers, c.layers);
    ASSERT_EQ((*e)->network().weights.size(), c.weights);
    for (int i = 0; i < c.weights; ++i) {
      EXPECT_EQ((*e)->network().weights[i], StoredWeight(i)) << i;
    }
    const std::string again = (*e)->Serialize();
    EXPECT_EQ(again.rfind("roboemu-emulator 4\n", 0), 0u);
    EXPECT_THAT(BodyLines(again, c.added),
                ElementsAreArray(BodyLines(c.text, {})));
    auto back = TrainedEmulator::Parse(again);
    ASSERT_TRUE(back.ok()) << back.status();
    MatrixXd in(2, 3);
    in << 4.5, 3.0, kPi / 2,  //
        1.0, 0.5, -2.0;
    MatrixXd a, b;
    ASSERT_TRUE((*e)->Query(in, &a, nullptr).ok());
    ASSERT_TRUE((*back)->Query(in, &b, nullptr).ok());
    EXPECT_EQ(a, b);
  }
}

// Version 4 checksums start from the published basis, versions 1 to 3 from
// theirs; a text checked with the other version's basis is corrupt.
TEST(TrainedEmulatorTextTest, ChecksumBasisFollowsTheVersion) {
  const std::string v4 =
      TrainedEmulator::Create(TinySpec(), TinyNetwork()).value()->Serialize();
  EXPECT_EQ(v4, WithChecksum(Body(v4), kStandardBasis));
  EXPECT_EQ(StoredText(1), WithChecksum(Body(StoredText(1)), kLegacyBasis));
  EXPECT_EQ(StoredText(3), WithChecksum(Body(StoredText(3)), kLegacyBasis));
  for (const std::string& wrong :
       {WithChecksum(Body(v4), kLegacyBasis),
        WithChecksum(Body(StoredText(1)), kStandardBasis)}) {
    const absl::Status s = TrainedEmulator::Parse(wrong).status();
    EXPECT_EQ(s.code(), absl::StatusCode::kDataLoss);
    EXPECT_THAT(std::string(s.message()), HasSubstr("checksum mismatch"));
  }
  // A version this build does not know.
  std::string v5 = std::string(Body(v4));
  v5.replace(0, 18, "roboemu-emulator 5");
  EXPECT_THAT(
      std::string(TrainedEmulator::Parse(WithChecksum(v5, kStandardBasis))
                      .status()
                      .message()),
      HasSubstr("unsupported version 5"));
}

TEST(TrainedEmulatorTextTest, EncodedDeepRoundTripKeepsEncodingAndDepth) {
  for (EmulatorForm form :
       {EmulatorForm::kPerSensor, EmulatorForm::kPerSensorSplit}) {
    SCOPED_TRACE(EmulatorFormName(form));
    auto e = RandomEmulator("en4", MakeEncoding(form, true, true), 2);
    ASSERT_NE(e, nullptr);
    const std::string text = e->Serialize();
    EXPECT_EQ(text.rfind("roboemu-emulator 4\n", 0), 0u);
    EXPECT_THAT(text, HasSubstr(absl::StrCat("\nencoding.form ",
                                             EmulatorFormName(form), "\n")));
    EXPECT_THAT(text, HasSubstr("\nnetwork.hidden_layers 2\n"));
    auto back = TrainedEmulator::Parse(text);
    ASSERT_TRUE(back.ok()) << back.status();
    EXPECT_EQ((*back)->encoding(), e->encoding());
    EXPECT_EQ((*back)->network().hidden_layers, 2);
    EXPECT_EQ((*back)->network().weights, e->network().weights);
    EXPECT_EQ((*back)->Serialize(), text);
    MatrixXd in(1, 6);
    in << 1.0, 2.0, 0.3, 3.0, 1.0, -1.0;
    MatrixXd a, b;
    ASSERT_TRUE(e->Query(in, &a, nullptr).ok());
    ASSERT_TRUE((*back)->Query(in, &b, nullptr).ok());
    EXPECT_EQ(a, b);
    // A flag that does not fit the emulator is a well-formed but invalid text.
    std::string body = text.substr(0, text.rfind("checksum "));
    const std::string from = "encoding.straight_flag 0\n";
    body.replace(body.find(from), from.size(), "encoding.straight_flag 1\n");
    const absl::Status s =
        TrainedEmulator::Parse(WithChecksum(body, kStandardBasis)).status();
    EXPECT_EQ(s.code(), absl::StatusCode::kInvalidArgument) << s;
    EXPECT_THAT(std::string(s.message()), HasSubstr("encoding.straight_flag"));
  }
}

// The text keeps wall and obstacle flags and gives back the same bits.
TEST(TrainedEmulatorTextTest, FlagsRoundTripExactly) {
  EmulatorEncoding flagged = MakeEncoding(EmulatorForm::kPerSensor, true, true);
  flagged.wall_flags = true;
  flagged.obstacle_flags = true;
  auto e = RandomEmulator("en4", flagged, 2);
  ASSERT_NE(e, nullptr);
  const std::string text = e->Serialize();
  EXPECT_EQ(text.rfind("roboemu-emulator 4\n", 0), 0u);
  EXPECT_THAT(text, HasSubstr("\nencoding.straight_flag 0\n"
                              "encoding.wall_flags 1\n"
                              "encoding.obstacle_flags 1\n"));
  auto back = TrainedEmulator::Parse(text);
  ASSERT_TRUE(back.ok()) << back.status();
  EXPECT_EQ((*back)->encoding(), flagged);
  EXPECT_EQ((*back)->Serialize(), text);
  MatrixXd in(2, 6);
  in << 1.0, 2.0, 0.3, 3.0, 1.0, -1.0,  //
      0.4, 0.2, -2.9, 1.0, 0.1, 2.0;
  MatrixXd a, b;
  ASSERT_TRUE(e->Query(in, &a, nullptr).ok());
  ASSERT_TRUE((*back)->Query(in, &b, nullptr).ok());
  EXPECT_EQ(a, b);
  // Without flags the text is version 4 too, the flags written as 0.
  flagged.wall_flags = flagged.obstacle_flags = false;
  const std::string unflagged = RandomEmulator("en4", flagged, 2)->Serialize();
  EXPECT_EQ(unflagged.rfind("roboemu-emulator 4\n", 0), 0u);
  EXPECT_THAT(unflagged, HasSubstr("\nencoding.wall_flags 0\n"
                                   "encoding.obstacle_flags 0\n"));
}

// The metadata block carries any UTF-8 string through the text unchanged,
// newlines and text that looks like other lines included.
TEST(TrainedEmulatorTextTest, MetadataRoundTripsExactly) {
  const std::string metadata =
      "{\"preset\":\"best_en1\"}\nweights 3\nchecksum 0000000000000000\n"
      "caf\xc3\xa9 \xf0\x9f\x98\x80";
  auto plain = TrainedEmulator::Create(TinySpec(), TinyNetwork()).value();
  auto e = plain->WithMetadata(metadata);
  ASSERT_TRUE(e.ok()) << e.status();
  EXPECT_EQ((*e)->metadata(), metadata);
  EXPECT_EQ(plain->metadata(), "");
  const std::string text = (*e)->Serialize();
  const std::string plain_text = plain->Serialize();
  // The block sits between the weights and the checksum.
  EXPECT_EQ(Body(text), absl::StrCat(Body(plain_text), "metadata ",
                                     metadata.size(), "\n", metadata, "\n"));
  auto back = TrainedEmulator::Parse(text);
  ASSERT_TRUE(back.ok()) << back.status();
  EXPECT_EQ((*back)->metadata(), metadata);
  EXPECT_EQ((*back)->network().weights, TinyNetwork().weights);
  EXPECT_EQ((*back)->Serialize(), text);
  // Created with it directly, the same text; without it, no block.
  EXPECT_EQ(TrainedEmulator::Create(TinySpec(), EmulatorEncoding{},
                                    TinyNetwork(), metadata)
                .value()
                ->Serialize(),
            text);
  EXPECT_EQ((*back)->WithMetadata("").value()->Serialize(), plain_text);
  EXPECT_THAT(plain_text, Not(HasSubstr("\nmetadata ")));
}

TEST(TrainedEmulatorTextTest, MetadataMustBeValidUtf8) {
  auto plain = TrainedEmulator::Create(TinySpec(), TinyNetwork()).value();
  for (const std::string& bad :
       {std::string("\xff"), std::string("ok \xc3"),
        std::string("\xc0\x80"),          // overlong NUL
        std::string("\xe0\x9f\xbf"),      // overlong U+07FF
        std::string("\xed\xa0\x80"),      // a surrogate
        std::string("\xf4\x90\x80\x80"),  // above U+10FFFF
        std::string("\x80"),
        std::string(TrainedEmulator::kMaxMetadataBytes + 1, 'a')}) {
    const absl::Status s = plain->WithMetadata(bad).status();
    EXPECT_EQ(s.code(), absl::StatusCode::kInvalidArgument) << bad.size();
    EXPECT_EQ(s.message().rfind("metadata: ", 0), 0u) << s;
  }
  EXPECT_TRUE(
      plain->WithMetadata("\xf4\x8f\xbf\xbf \xe2\x82\xac \xc2\xa9").ok());
  // In a text with a valid checksum: well-formed, so invalid, not corrupt.
  const std::string text =
      absl::StrCat(Body(plain->Serialize()), "metadata 2\n\xc3\x28\n");
  const absl::Status s =
      TrainedEmulator::Parse(WithChecksum(text, kStandardBasis)).status();
  EXPECT_EQ(s.code(), absl::StatusCode::kInvalidArgument) << s;
  EXPECT_THAT(std::string(s.message()),
              HasSubstr("metadata: must be valid UTF-8"));
}

// The block's length must be exact, and only version 4 has one.
TEST(TrainedEmulatorTextTest, MetadataBlockIsLengthPrefixed) {
  auto plain = TrainedEmulator::Create(TinySpec(), TinyNetwork()).value();
  const std::string body(Body(plain->Serialize()));
  for (const std::string& bad :
       {absl::StrCat(body, "metadata 5\nabc\n"),  // too long a length
        absl::StrCat(body, "metadata 2\nabc\n"),  // too short
        absl::StrCat(body, "metadata -1\n\n"),
        absl::StrCat(body, "metadata x\nabc\n"),
        absl::StrCat(body, "metadata 3\nabc\nmore\n"),
        absl::StrCat(Body(StoredText(1)), "metadata 3\nabc\n")}) {
    const uint64_t basis = absl::StartsWith(bad, "roboemu-emulator 1")
                               ? kLegacyBasis
                               : kStandardBasis;
    EXPECT_EQ(TrainedEmulator::Parse(WithChecksum(bad, basis)).status().code(),
              absl::StatusCode::kDataLoss)
        << bad.substr(body.size());
  }
  auto e = TrainedEmulator::Parse(
      WithChecksum(absl::StrCat(body, "metadata 3\nabc\n"), kStandardBasis));
  ASSERT_TRUE(e.ok()) << e.status();
  EXPECT_EQ((*e)->metadata(), "abc");
}

TEST(TrainedEmulatorTextTest, LoadsTheFormatDocumentsExample) {
  auto e = TrainedEmulator::Parse(DocumentedExample());
  ASSERT_TRUE(e.ok()) << e.status();
  EXPECT_EQ((*e)->spec().name, "example");
  EXPECT_EQ((*e)->network().weights, TinyNetwork().weights);
  EXPECT_EQ((*e)->metadata(),
            "{\"displayName\":\"caf\xc3\xa9 example\",\"trainRmsPct\":1.5}");
  // This build writes the same bytes.
  EXPECT_EQ((*e)->Serialize(), DocumentedExample());
  // The example's query: scaled inputs (0.5, 0.5, 0.5), as in
  // QueryMatchesHandComputedNetwork.
  MatrixXd in(1, 3);
  in << 4.5, 3.0, kPi / 2;
  MatrixXd out;
  ASSERT_TRUE((*e)->Query(in, &out, nullptr).ok());
  const double h0 = std::tanh(0.25 - 0.125 + 0.5 + 0.05);
  const double h1 = std::tanh(0.05 + 0.1 - 0.15 - 0.1);
  EXPECT_NEAR(out(0, 0), 3.0 * (0.7 * h0 - 1.2 * h1 + 0.3), 1e-14);
}

}  // namespace
}  // namespace roboemu
