#pragma once
// The messages of the distributed-evaluation protocol, as plain structs.
// Wire layouts (field order and types) are in docs/protocol.md; encoding and
// validation are in message_codec.hpp. Every count and string length on the
// wire is a u32; strings are UTF-8 without terminator; model hashes are the
// 32 raw bytes of a SHA-256, held here as 64 lowercase hex digits like
// CompiledModel::content_hash.
#include <cstdint>
#include <string>
#include <variant>
#include <vector>

#include "common/core/reported_metrics.hpp"
#include "common/protocol/auth.hpp"
#include "common/protocol/frame.hpp"

namespace strider::protocol {

// Limits enforced at decode, all far above honest use.
inline constexpr std::uint32_t kMaxSupportedVersions = 16;
inline constexpr std::uint32_t kMaxClientIdBytes = 64;
inline constexpr std::uint32_t kMaxFingerprintBytes = 512;
inline constexpr std::uint32_t kMaxThreadCount = 4096;
inline constexpr std::uint32_t kMaxTextBytes = 4096;     // reasons, error texts
inline constexpr std::uint32_t kMaxLeaseItems = 4096;    // genomes per lease / results per batch
inline constexpr std::uint32_t kMaxGenomeGenes = 4096;   // a 12-muscle model has ~61
inline constexpr std::uint32_t kMaxHeartbeatLeases = 4096;
inline constexpr std::uint32_t kMaxModelXmlBytes = kMaxBodyBytes - 64;

// Client -> server, first message, always framed as kHandshakeVersion.
struct Hello {
  static constexpr MessageType kType = MessageType::kHello;
  std::vector<std::uint16_t> supported_versions;  // 1..16 entries, each >= 1
  // Stable identity, covered by the auth MAC: 1..64 bytes of [A-Za-z0-9._:-].
  std::string client_id;
  std::uint32_t thread_count = 1;  // evaluation threads, 1..kMaxThreadCount
  // Compiler, libm, ODE version, flags: results are bit-reproducible only
  // between identical builds. 1..512 bytes of printable ASCII.
  std::string build_fingerprint;
  bool operator==(const Hello&) const = default;
};

// Server -> client: the chosen version and a fresh nonce.
struct Challenge {
  static constexpr MessageType kType = MessageType::kChallenge;
  std::uint16_t protocol_version = kProtocolVersion;  // the highest common one, >= 1
  Nonce server_nonce{};
  bool operator==(const Challenge&) const = default;
};

// Client -> server: mac = HMAC-SHA256(token, server_nonce || client_nonce || client_id).
struct AuthResponse {
  static constexpr MessageType kType = MessageType::kAuthResponse;
  Nonce client_nonce{};
  Mac mac{};
  bool operator==(const AuthResponse&) const = default;
};

// Server -> client. A refusal is final: the server closes the connection.
struct AuthResult {
  static constexpr MessageType kType = MessageType::kAuthResult;
  bool ok = false;
  std::string reason;  // empty when ok; 1..kMaxTextBytes of UTF-8 when refused
  bool operator==(const AuthResult&) const = default;
};

// Client -> server: "give me up to max_genomes genomes".
struct WorkRequest {
  static constexpr MessageType kType = MessageType::kWorkRequest;
  std::uint32_t max_genomes = 1;  // 1..kMaxLeaseItems
  bool operator==(const WorkRequest&) const = default;
};

struct LeaseItem {
  std::uint64_t individual_id = 0;
  std::vector<double> genome;  // 1..kMaxGenomeGenes finite values
  bool operator==(const LeaseItem&) const = default;
};

// Server -> client: genomes to evaluate on one model, due within deadline_ms.
struct WorkLease {
  static constexpr MessageType kType = MessageType::kWorkLease;
  std::uint64_t lease_id = 0;
  // Milliseconds from receipt within which results (or heartbeats) must
  // arrive; relative, so the two machines' clocks need not agree. >= 1.
  std::uint32_t deadline_ms = 0;
  std::string model_hash;        // 64 lowercase hex digits
  std::vector<LeaseItem> items;  // 1..kMaxLeaseItems
  bool operator==(const WorkLease&) const = default;
};

// Server -> client: nothing to do now; ask again after retry_after_ms.
struct NoWork {
  static constexpr MessageType kType = MessageType::kNoWork;
  std::uint32_t retry_after_ms = 0;
  bool operator==(const NoWork&) const = default;
};

// Client -> server: these leases are still being worked on (extends them).
struct Heartbeat {
  static constexpr MessageType kType = MessageType::kHeartbeat;
  std::vector<std::uint64_t> lease_ids;  // 0..kMaxHeartbeatLeases
  bool operator==(const Heartbeat&) const = default;
};

enum class EvaluationStatus : std::uint8_t {
  kOk = 0,        // simulated to the end or to a fall; metrics are meaningful
  kDiverged = 1,  // the simulation blew up (a counted outcome, not a fault)
  kError = 2,     // the client could not evaluate (bad genome, internal error)
};

struct ResultItem {
  std::uint64_t individual_id = 0;
  EvaluationStatus status = EvaluationStatus::kOk;
  double fitness = 0;  // always finite; the server decides what a failed evaluation scores
  bool fell = false;
  // The reported metrics (common/core/reported_metrics.hpp), all finite;
  // fall_time_s is the simulated duration when !fell.
#define STRIDER_METRIC_FIELD(name) double name = 0;
  STRIDER_REPORTED_METRICS(STRIDER_METRIC_FIELD)
#undef STRIDER_METRIC_FIELD
  std::string error_text;  // empty when ok; 1..kMaxTextBytes of UTF-8 otherwise
  bool operator==(const ResultItem&) const = default;
};

// Client -> server: results for (part of) one lease. Every number is finite.
struct ResultBatch {
  static constexpr MessageType kType = MessageType::kResultBatch;
  std::uint64_t lease_id = 0;
  std::string model_hash;         // 64 lowercase hex digits, the lease's model
  std::vector<ResultItem> items;  // 1..kMaxLeaseItems
  bool operator==(const ResultBatch&) const = default;
};

// Server -> client: these results are durable (committed); forget them.
struct ResultAck {
  static constexpr MessageType kType = MessageType::kResultAck;
  std::uint64_t lease_id = 0;
  std::vector<std::uint64_t> individual_ids;  // 0..kMaxLeaseItems
  bool operator==(const ResultAck&) const = default;
};

// Server -> client: this batch will never be accepted (unknown lease, wrong
// model, invalid result); the client drops it and does not resend.
struct ResultReject {
  static constexpr MessageType kType = MessageType::kResultReject;
  std::uint64_t lease_id = 0;
  std::string reason;  // 1..kMaxTextBytes of UTF-8
  bool operator==(const ResultReject&) const = default;
};

// Client -> server: send me the model with this hash.
struct ModelRequest {
  static constexpr MessageType kType = MessageType::kModelRequest;
  std::string model_hash;  // 64 lowercase hex digits
  bool operator==(const ModelRequest&) const = default;
};

// Server -> client: the model text. The decoder checks SHA-256(xml) ==
// model_hash, so a client never simulates a model other than the one named.
struct ModelData {
  static constexpr MessageType kType = MessageType::kModelData;
  std::string model_hash;  // 64 lowercase hex digits
  std::string xml;         // UTF-8, up to kMaxModelXmlBytes
  bool operator==(const ModelData&) const = default;
};

enum class ErrorCode : std::uint16_t {
  kProtocolError = 1,       // malformed frame or message, or one out of sequence
  kUnsupportedVersion = 2,  // no common protocol version
  kUnauthenticated = 3,     // work asked for before authentication
  kUnknownModel = 4,        // ModelRequest for a hash the server does not have
  kOverloaded = 5,          // try again later
  kShuttingDown = 6,
  kInternal = 7,
};

// Either side: a fatal error; the sender closes the connection after it.
struct Error {
  static constexpr MessageType kType = MessageType::kError;
  ErrorCode code = ErrorCode::kProtocolError;
  std::string text;  // 1..kMaxTextBytes of UTF-8
  bool operator==(const Error&) const = default;
};

// Either side: orderly close; empty body.
struct Goodbye {
  static constexpr MessageType kType = MessageType::kGoodbye;
  bool operator==(const Goodbye&) const = default;
};

using Message = std::variant<Hello, Challenge, AuthResponse, AuthResult, WorkRequest, WorkLease,
                             NoWork, Heartbeat, ResultBatch, ResultAck, ResultReject, ModelRequest,
                             ModelData, Error, Goodbye>;

}  // namespace strider::protocol
