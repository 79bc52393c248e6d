#include "common/protocol/message_codec.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "common/core/sha256.hpp"
#include "common/core/byte_codec.hpp"
#include "common/protocol/frame_decoder.hpp"

namespace strider::protocol {
namespace {

using Bytes = std::vector<std::uint8_t>;

const std::string kHash = sha256_hex("<model name='compy'/>");

template <class M>
Bytes body_of(const M& m) {
  Bytes f;
  encode_frame(m, f);
  return Bytes(f.begin() + kHeaderBytes, f.end());
}

// Encodes, frames, decodes through FrameDecoder and both decode paths.
template <class M>
M round_trip(const M& m) {
  Bytes f;
  encode_frame(m, f);
  FrameDecoder decoder;
  EXPECT_EQ(decoder.feed(f), f.size());
  const auto view = decoder.frame();
  EXPECT_TRUE(view.has_value());
  if (!view) {
    return M{};
  }
  EXPECT_EQ(view->type, M::kType);
  const auto any = decode_message(*view);
  EXPECT_TRUE(any.ok()) << (any.ok() ? "" : to_string(any.errors()));
  if (any.ok()) {
    EXPECT_EQ(message_type(any.value()), M::kType);
  }
  const auto typed = decode<M>(view->body);
  EXPECT_TRUE(typed.ok()) << (typed.ok() ? "" : to_string(typed.errors()));
  return typed.ok() ? typed.value() : M{};
}

template <class M>
std::string errors_of(const Bytes& body) {
  const auto r = decode<M>(body);
  return r.ok() ? "ok" : to_string(r.errors());
}

Hello sample_hello() {
  return Hello{{1, 2}, "lab-node-07", 16, "gcc 12.2.0; glibc 2.36 libm; ODE 0.16.2 double"};
}

WorkLease sample_lease() {
  WorkLease m{0x0123456789ABCDEFull, 30000, kHash, {}};
  for (std::uint64_t i = 0; i < 3; ++i) {
    LeaseItem item{1000 + i, {}};
    for (int g = 0; g < 61; ++g) item.genome.push_back(0.01 * g - 0.3 * double(i) + 1e-300);
    m.items.push_back(item);
  }
  return m;
}

ResultItem sample_result(std::uint64_t id) {
  return ResultItem{id, EvaluationStatus::kOk, 12.5, true, 3.25, 4.75, 0.61, 2.9, 1234.5, -17.25, 3.5, ""};
}

ResultBatch sample_batch() {
  ResultBatch m{77, kHash, {sample_result(41), sample_result(42)}};
  m.items.push_back(ResultItem{43, EvaluationStatus::kDiverged, 0, false, 0, 0, 0, 0, 0, 0, 0,
                               "ODE step diverged at t = 1.25 s"});
  return m;
}

TEST(MessageCodec, EveryMessageRoundTrips) {
  EXPECT_EQ(round_trip(sample_hello()), sample_hello());
  Challenge c{1, {}};
  for (std::size_t i = 0; i < kNonceBytes; ++i) c.server_nonce[i] = static_cast<std::uint8_t>(3 * i);
  EXPECT_EQ(round_trip(c), c);
  AuthResponse a{};
  a.client_nonce.fill(0x5A);
  a.mac.fill(0xC3);
  EXPECT_EQ(round_trip(a), a);
  EXPECT_EQ(round_trip(AuthResult{true, ""}), (AuthResult{true, ""}));
  EXPECT_EQ(round_trip(AuthResult{false, "unknown client id"}), (AuthResult{false, "unknown client id"}));
  EXPECT_EQ(round_trip(WorkRequest{64}), WorkRequest{64});
  EXPECT_EQ(round_trip(sample_lease()), sample_lease());
  EXPECT_EQ(round_trip(NoWork{2500}), NoWork{2500});
  EXPECT_EQ(round_trip(Heartbeat{{1, 2, 0xFFFFFFFFFFFFFFFFull}}), (Heartbeat{{1, 2, 0xFFFFFFFFFFFFFFFFull}}));
  EXPECT_EQ(round_trip(Heartbeat{}), Heartbeat{});
  EXPECT_EQ(round_trip(sample_batch()), sample_batch());
  EXPECT_EQ(round_trip(ResultAck{77, {41, 42}}), (ResultAck{77, {41, 42}}));
  EXPECT_EQ(round_trip(ResultReject{77, "lease 77 expired and was re-issued"}),
            (ResultReject{77, "lease 77 expired and was re-issued"}));
  EXPECT_EQ(round_trip(ModelRequest{kHash}), ModelRequest{kHash});
  const ModelData md{kHash, "<model name='compy'/>"};
  EXPECT_EQ(round_trip(md), md);
  EXPECT_EQ(round_trip(Error{ErrorCode::kUnknownModel, "no model with hash " + kHash}),
            (Error{ErrorCode::kUnknownModel, "no model with hash " + kHash}));
  EXPECT_EQ(round_trip(Goodbye{}), Goodbye{});
}

TEST(MessageCodec, ValuesKeepEveryBit) {
  WorkLease m = sample_lease();
  m.items[0].genome = {-0.0, std::numeric_limits<double>::denorm_min(), std::numeric_limits<double>::max(),
                       -std::numeric_limits<double>::lowest(), 0.1 + 0.2};
  const WorkLease back = round_trip(m);
  ASSERT_EQ(back.items[0].genome.size(), 5u);
  for (std::size_t i = 0; i < 5; ++i)
    EXPECT_EQ(std::bit_cast<std::uint64_t>(back.items[0].genome[i]), std::bit_cast<std::uint64_t>(m.items[0].genome[i]));
}

TEST(MessageCodec, HelloIsAlwaysFramedAsHandshakeVersion) {
  Bytes f;
  encode_frame(sample_hello(), f, 9);
  EXPECT_EQ(f[4] | f[5] << 8, kHandshakeVersion);
  Bytes g;
  encode_frame(Goodbye{}, g, 9);
  EXPECT_EQ(g[4] | g[5] << 8, 9);
}

TEST(MessageCodec, WireLayoutOfWorkRequest) {
  EXPECT_EQ(body_of(WorkRequest{0x01020304}), (Bytes{4, 3, 2, 1}));
}

TEST(MessageCodec, NanFitnessRejectedNamingIndividual) {
  ResultBatch m = sample_batch();
  m.items[1].fitness = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(errors_of<ResultBatch>(body_of(m)),
            "<input>: ResultBatch attribute 'items[1].fitness': fitness of individual 42 is NaN\n");
}

TEST(MessageCodec, InfiniteValuesRejectedAllReported) {
  ResultBatch m = sample_batch();
  m.items[0].fitness = std::numeric_limits<double>::infinity();
  m.items[2].fitness = -std::numeric_limits<double>::infinity();
  m.items[2].speed_m_s = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(errors_of<ResultBatch>(body_of(m)),
            "<input>: ResultBatch attribute 'items[0].fitness': fitness of individual 41 is +infinity\n"
            "<input>: ResultBatch attribute 'items[2].fitness': fitness of individual 43 is -infinity\n"
            "<input>: ResultBatch attribute 'items[2].speed_m_s': speed_m_s of individual 43 is NaN\n");
}

TEST(MessageCodec, ResultStatusAndErrorTextAgree) {
  ResultBatch m = sample_batch();
  m.items[0].error_text = "warning";
  m.items[2].error_text = "";
  EXPECT_EQ(errors_of<ResultBatch>(body_of(m)),
            "<input>: ResultBatch attribute 'items[0].error_text': must be empty when individual 41 was evaluated ok\n"
            "<input>: ResultBatch attribute 'items[2].error_text': a failed evaluation of individual 43 must say why\n");
  Bytes b = body_of(sample_batch());
  b[8 + 32 + 4 + 8] = 9;  // first item's status byte
  EXPECT_EQ(errors_of<ResultBatch>(b),
            "<input>: ResultBatch attribute 'items[0].status': unknown evaluation status 9 for individual 41\n");
  b[8 + 32 + 4 + 8] = 0;
  b[8 + 32 + 4 + 8 + 1 + 8] = 2;  // first item's fell flag
  EXPECT_EQ(errors_of<ResultBatch>(b), "<input>: ResultBatch attribute 'items[0].fell': flag must be 0 or 1, got 2\n");
}

TEST(MessageCodec, GenomeLimits) {
  WorkLease m = sample_lease();
  m.items[1].genome.assign(kMaxGenomeGenes + 1, 0.5);
  EXPECT_EQ(errors_of<WorkLease>(body_of(m)),
            "<input>: WorkLease attribute 'items[1].genome': count 4097 exceeds the limit of 4096\n");
  m.items[1].genome.assign(kMaxGenomeGenes, 0.5);
  EXPECT_EQ(errors_of<WorkLease>(body_of(m)), "ok");
  m.items[1].genome[7] = std::nan("");
  EXPECT_EQ(errors_of<WorkLease>(body_of(m)),
            "<input>: WorkLease attribute 'items[1].genome': gene 7 of individual 1001 is NaN\n");
  m.items[1].genome.clear();
  EXPECT_EQ(errors_of<WorkLease>(body_of(m)),
            "<input>: WorkLease attribute 'items[1].genome': genome of individual 1001 is empty\n");
}

TEST(MessageCodec, CountNotBackedByBytesIsRefusedBeforeAllocating) {
  Bytes b;
  ByteWriter w(b);
  w.u64(1);
  w.u32(1000);
  for (int i = 0; i < 32; ++i) w.u8(0);
  w.u32(4096);  // 4096 items claimed, none present
  EXPECT_EQ(errors_of<WorkLease>(b),
            "<input>: WorkLease attribute 'items': body truncated: 4096 elements need at least 49152 bytes, 0 left\n");
  Bytes c = b;
  c[c.size() - 2] = 0x20;  // 0x00201000 items
  EXPECT_EQ(errors_of<WorkLease>(c), "<input>: WorkLease attribute 'items': count 2101248 exceeds the limit of 4096\n");
}

TEST(MessageCodec, LeaseMustHoldWork) {
  WorkLease m = sample_lease();
  m.items.clear();
  m.deadline_ms = 0;
  EXPECT_EQ(errors_of<WorkLease>(body_of(m)),
            "<input>: WorkLease attribute 'deadline_ms': deadline must be at least 1 ms\n"
            "<input>: WorkLease attribute 'items': a lease must hold at least one genome\n");
}

TEST(MessageCodec, TrailingBytesRejected) {
  Bytes b = body_of(WorkRequest{4});
  b.push_back(0);
  EXPECT_EQ(errors_of<WorkRequest>(b), "<input>: WorkRequest attribute 'body': 1 trailing byte after the last field\n");
  EXPECT_EQ(errors_of<Goodbye>(Bytes{1, 2, 3}), "<input>: Goodbye attribute 'body': 3 trailing bytes after the last field\n");
  Bytes lease = body_of(sample_lease());
  lease.push_back(0);
  EXPECT_EQ(errors_of<WorkLease>(lease), "<input>: WorkLease attribute 'body': 1 trailing byte after the last field\n");
}

TEST(MessageCodec, TruncatedBodyRejected) {
  EXPECT_EQ(errors_of<WorkRequest>(Bytes{1, 0}),
            "<input>: WorkRequest attribute 'max_genomes': body truncated: field needs 4 bytes, 2 left\n");
  Bytes lease = body_of(sample_lease());
  lease.pop_back();
  EXPECT_EQ(errors_of<WorkLease>(lease),
            "<input>: WorkLease attribute 'items[2].genome': body truncated: 61 elements need at least 488 bytes, 487 left\n");
  EXPECT_EQ(errors_of<Challenge>(Bytes{1, 0, 5}),
            "<input>: Challenge attribute 'server_nonce': body truncated: field needs 32 bytes, 1 left\n");
  // Every strict prefix of every message fails to decode.
  const Bytes batch = body_of(sample_batch());
  for (std::size_t n = 0; n < batch.size(); ++n)
    ASSERT_FALSE(decode<ResultBatch>(std::span<const std::uint8_t>(batch).first(n)).ok()) << n;
}

TEST(MessageCodec, HelloValidation) {
  Hello h = sample_hello();
  h.client_id = std::string(65, 'a');
  EXPECT_EQ(errors_of<Hello>(body_of(h)),
            "<input>: Hello attribute 'client_id': string of 65 bytes exceeds the limit of 64\n");
  h = sample_hello();
  h.supported_versions = {};
  h.client_id = "node 7";
  h.thread_count = 0;
  h.build_fingerprint = "gcc\n12";
  EXPECT_EQ(errors_of<Hello>(body_of(h)),
            "<input>: Hello attribute 'supported_versions': must list at least one version\n"
            "<input>: Hello attribute 'client_id': may contain only letters, digits and . _ : -\n"
            "<input>: Hello attribute 'thread_count': thread count 0 is outside 1..4096\n"
            "<input>: Hello attribute 'build_fingerprint': may contain only printable ASCII\n");
  h = sample_hello();
  h.supported_versions = {1, 0};
  h.client_id = "";
  h.build_fingerprint = "";
  EXPECT_EQ(errors_of<Hello>(body_of(h)),
            "<input>: Hello attribute 'supported_versions[1]': version 0 does not exist\n"
            "<input>: Hello attribute 'client_id': must not be empty\n"
            "<input>: Hello attribute 'build_fingerprint': must not be empty\n");
  h = sample_hello();
  h.supported_versions.assign(17, 1);
  EXPECT_EQ(errors_of<Hello>(body_of(h)),
            "<input>: Hello attribute 'supported_versions': count 17 exceeds the limit of 16\n");
}

TEST(MessageCodec, AuthResultReasonRules) {
  EXPECT_EQ(errors_of<AuthResult>(body_of(AuthResult{false, ""})),
            "<input>: AuthResult attribute 'reason': a refusal must give its reason\n");
  EXPECT_EQ(errors_of<AuthResult>(body_of(AuthResult{true, "welcome"})),
            "<input>: AuthResult attribute 'reason': must be empty when authentication succeeded\n");
}

TEST(MessageCodec, TextMustBeUtf8AndBounded) {
  EXPECT_EQ(errors_of<Error>(body_of(Error{ErrorCode::kInternal, "bad \xC3\x28 byte"})),
            "<input>: Error attribute 'text': text is not valid UTF-8\n");
  EXPECT_EQ(errors_of<Error>(body_of(Error{ErrorCode::kInternal, "d\xC3\xA9j\xC3\xA0 vu \xE2\x9C\x93"})), "ok");
  EXPECT_EQ(errors_of<ResultReject>(body_of(ResultReject{1, std::string(kMaxTextBytes + 1, 'x')})),
            "<input>: ResultReject attribute 'reason': string of 4097 bytes exceeds the limit of 4096\n");
  EXPECT_EQ(errors_of<ResultReject>(body_of(ResultReject{1, ""})),
            "<input>: ResultReject attribute 'reason': must not be empty\n");
}

TEST(MessageCodec, UnknownErrorCode) {
  Bytes b = body_of(Error{ErrorCode::kInternal, "x"});
  b[0] = 99;
  EXPECT_EQ(errors_of<Error>(b), "<input>: Error attribute 'code': unknown error code 99\n");
}

TEST(MessageCodec, ModelDataHashIsVerified) {
  const ModelData md{kHash, "<model name='rex'/>"};
  EXPECT_EQ(errors_of<ModelData>(body_of(md)),
            "<input>: ModelData attribute 'xml': SHA-256 of the model text is " + sha256_hex("<model name='rex'/>") +
                ", not the hash sent " + kHash + "\n");
}

TEST(MessageCodec, WorkRequestRange) {
  EXPECT_EQ(errors_of<WorkRequest>(body_of(WorkRequest{0})),
            "<input>: WorkRequest attribute 'max_genomes': 0 is outside 1..4096\n");
  EXPECT_EQ(errors_of<WorkRequest>(body_of(WorkRequest{4097})),
            "<input>: WorkRequest attribute 'max_genomes': 4097 is outside 1..4096\n");
}

TEST(MessageCodec, DiagnosticsAreCapped) {
  ResultBatch m{1, kHash, {}};
  for (std::uint64_t i = 0; i < 100; ++i) {
    m.items.push_back(sample_result(i));
    m.items.back().fitness = std::nan("");
  }
  const auto r = decode<ResultBatch>(body_of(m));
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.errors().size(), 16u);
}

TEST(MessageCodec, BodyOfAnotherTypeIsRejected) {
  const Bytes body = body_of(WorkRequest{0x01020304});
  const FrameView view{kProtocolVersion, MessageType::kHello, body};
  const auto r = decode_message(view);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.errors().at(0).str(),
            "<input>: Hello attribute 'supported_versions': count 16909060 exceeds the limit of 16");
}

TEST(MessageCodec, EncoderAppendsAndReusesBuffer) {
  Bytes out;
  encode_frame(WorkRequest{1}, out);
  encode_frame(Goodbye{}, out);
  EXPECT_EQ(out.size(), kHeaderBytes + 4 + kHeaderBytes);
  encode_message(Message(NoWork{5}), out);
  EXPECT_EQ(out.size(), 3 * kHeaderBytes + 8);
}

}  // namespace
}  // namespace strider::protocol
