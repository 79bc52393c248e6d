#include "common/protocol/message_codec.hpp"

#include <cassert>
#include <cmath>
#include <string>
#include <type_traits>
#include <variant>

#include "common/core/reported_metrics.hpp"
#include "common/core/sha256.hpp"
#include "common/protocol/byte_reader.hpp"
#include "common/core/byte_codec.hpp"

namespace strider::protocol {
namespace {

constexpr std::size_t kHashBytes = 32;

// ---- shared field codecs -------------------------------------------------

int hex_value(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  return -1;  // upper case is not accepted: hashes are lowercase everywhere
}

void write_hash(ByteWriter& w, const std::string& hex) {
  assert(hex.size() == 2 * kHashBytes);
  std::uint8_t raw[kHashBytes] = {};
  for (std::size_t i = 0; i < kHashBytes && 2 * i + 1 < hex.size(); ++i) {
    const int hi = hex_value(hex[2 * i]);
    const int lo = hex_value(hex[2 * i + 1]);
    assert(hi >= 0 && lo >= 0);
    raw[i] = static_cast<std::uint8_t>(((hi < 0 ? 0 : hi) << 4) | (lo < 0 ? 0 : lo));
  }
  w.bytes(raw);
}

std::string read_hash(ByteReader& r, const Field& f) {
  std::uint8_t raw[kHashBytes] = {};
  r.bytes(f, raw);
  static constexpr char kDigits[] = "0123456789abcdef";
  std::string hex(2 * kHashBytes, '0');
  for (std::size_t i = 0; i < kHashBytes; ++i) {
    hex[2 * i] = kDigits[raw[i] >> 4];
    hex[2 * i + 1] = kDigits[raw[i] & 0xF];
  }
  return hex;
}

// Free text: UTF-8, non-empty unless allowed.
std::string read_text(ByteReader& r, const Field& f, std::uint32_t max_bytes, bool allow_empty) {
  std::string s = r.string(f, max_bytes);
  if (r.broken()) return s;
  if (s.empty() && !allow_empty) r.reject(f, "must not be empty");
  else if (!valid_utf8(s)) r.reject(f, "text is not valid UTF-8");
  return s;
}

std::string describe_non_finite(double v) {
  if (std::isnan(v)) return "NaN";
  return v > 0 ? "+infinity" : "-infinity";
}

template <class M>
Result<M> finish(ByteReader& r, M&& m) {
  r.finish();
  if (!r.ok()) return Result<M>(r.take_errors());
  return Result<M>(std::move(m));
}

// ---- per-message body codecs ---------------------------------------------

void write(ByteWriter& w, const Hello& m) {
  w.u32(static_cast<std::uint32_t>(m.supported_versions.size()));
  for (std::uint16_t v : m.supported_versions) w.u16(v);
  w.string(m.client_id);
  w.u32(m.thread_count);
  w.string(m.build_fingerprint);
}

bool client_id_char(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '.' ||
         c == '_' || c == ':' || c == '-';
}

Result<Hello> read_hello(ByteReader& r) {
  Hello m;
  const std::uint32_t n = r.count({"supported_versions"}, kMaxSupportedVersions, 2);
  if (!r.broken() && n == 0) r.reject({"supported_versions"}, "must list at least one version");
  for (std::uint32_t i = 0; i < n; ++i) {
    const std::uint16_t v = r.u16({"supported_versions", i});
    if (!r.broken() && v == 0) r.reject({"supported_versions", i}, "version 0 does not exist");
    m.supported_versions.push_back(v);
  }
  m.client_id = r.string({"client_id"}, kMaxClientIdBytes);
  if (!r.broken()) {
    if (m.client_id.empty()) {
      r.reject({"client_id"}, "must not be empty");
    } else {
      for (char c : m.client_id) {
        if (!client_id_char(c)) {
          r.reject({"client_id"}, "may contain only letters, digits and . _ : -");
          break;
        }
      }
    }
  }
  m.thread_count = r.u32({"thread_count"});
  if (!r.broken() && (m.thread_count == 0 || m.thread_count > kMaxThreadCount))
    r.reject({"thread_count"}, "thread count " + std::to_string(m.thread_count) +
                                   " is outside 1.." + std::to_string(kMaxThreadCount));
  m.build_fingerprint = r.string({"build_fingerprint"}, kMaxFingerprintBytes);
  if (!r.broken()) {
    if (m.build_fingerprint.empty()) {
      r.reject({"build_fingerprint"}, "must not be empty");
    } else {
      for (char c : m.build_fingerprint) {
        if (c < 0x20 || c > 0x7E) {
          r.reject({"build_fingerprint"}, "may contain only printable ASCII");
          break;
        }
      }
    }
  }
  return finish(r, std::move(m));
}

void write(ByteWriter& w, const Challenge& m) {
  w.u16(m.protocol_version);
  w.bytes(m.server_nonce);
}

Result<Challenge> read_challenge(ByteReader& r) {
  Challenge m;
  m.protocol_version = r.u16({"protocol_version"});
  if (!r.broken() && m.protocol_version == 0)
    r.reject({"protocol_version"}, "version 0 does not exist");
  r.bytes({"server_nonce"}, m.server_nonce);
  return finish(r, std::move(m));
}

void write(ByteWriter& w, const AuthResponse& m) {
  w.bytes(m.client_nonce);
  w.bytes(m.mac);
}

Result<AuthResponse> read_auth_response(ByteReader& r) {
  AuthResponse m;
  r.bytes({"client_nonce"}, m.client_nonce);
  r.bytes({"mac"}, m.mac);
  return finish(r, std::move(m));
}

void write(ByteWriter& w, const AuthResult& m) {
  w.boolean(m.ok);
  w.string(m.reason);
}

Result<AuthResult> read_auth_result(ByteReader& r) {
  AuthResult m;
  m.ok = r.boolean({"ok"});
  m.reason = read_text(r, {"reason"}, kMaxTextBytes, true);
  if (!r.broken()) {
    if (m.ok && !m.reason.empty()) r.reject({"reason"}, "must be empty when authentication succeeded");
    if (!m.ok && m.reason.empty()) r.reject({"reason"}, "a refusal must give its reason");
  }
  return finish(r, std::move(m));
}

void write(ByteWriter& w, const WorkRequest& m) { w.u32(m.max_genomes); }

Result<WorkRequest> read_work_request(ByteReader& r) {
  WorkRequest m;
  m.max_genomes = r.u32({"max_genomes"});
  if (!r.broken() && (m.max_genomes == 0 || m.max_genomes > kMaxLeaseItems))
    r.reject({"max_genomes"}, std::to_string(m.max_genomes) + " is outside 1.." +
                                  std::to_string(kMaxLeaseItems));
  return finish(r, std::move(m));
}

void write(ByteWriter& w, const WorkLease& m) {
  w.u64(m.lease_id);
  w.u32(m.deadline_ms);
  write_hash(w, m.model_hash);
  w.u32(static_cast<std::uint32_t>(m.items.size()));
  for (const LeaseItem& item : m.items) {
    w.u64(item.individual_id);
    w.f64_array(item.genome);
  }
}

Result<WorkLease> read_work_lease(ByteReader& r) {
  WorkLease m;
  m.lease_id = r.u64({"lease_id"});
  m.deadline_ms = r.u32({"deadline_ms"});
  if (!r.broken() && m.deadline_ms == 0) r.reject({"deadline_ms"}, "deadline must be at least 1 ms");
  m.model_hash = read_hash(r, {"model_hash"});
  // An item is at least its id and gene count: 12 bytes.
  const std::uint32_t n = r.count({"items"}, kMaxLeaseItems, 12);
  if (!r.broken() && n == 0) r.reject({"items"}, "a lease must hold at least one genome");
  m.items.resize(n);
  for (std::uint32_t i = 0; i < n && !r.broken(); ++i) {
    LeaseItem& item = m.items[i];
    item.individual_id = r.u64({"items", i, "individual_id"});
    r.f64_array({"items", i, "genome"}, kMaxGenomeGenes, item.genome);
    if (r.broken()) break;
    if (item.genome.empty())
      r.reject({"items", i, "genome"},
               "genome of individual " + std::to_string(item.individual_id) + " is empty");
    for (std::size_t g = 0; g < item.genome.size(); ++g) {
      if (!std::isfinite(item.genome[g])) {
        r.reject({"items", i, "genome"}, "gene " + std::to_string(g) + " of individual " +
                                             std::to_string(item.individual_id) + " is " +
                                             describe_non_finite(item.genome[g]));
        break;
      }
    }
  }
  return finish(r, std::move(m));
}

void write(ByteWriter& w, const NoWork& m) { w.u32(m.retry_after_ms); }

Result<NoWork> read_no_work(ByteReader& r) {
  NoWork m;
  m.retry_after_ms = r.u32({"retry_after_ms"});
  return finish(r, std::move(m));
}

void write(ByteWriter& w, const Heartbeat& m) { w.u64_array(m.lease_ids); }

Result<Heartbeat> read_heartbeat(ByteReader& r) {
  Heartbeat m;
  r.u64_array({"lease_ids"}, kMaxHeartbeatLeases, m.lease_ids);
  return finish(r, std::move(m));
}

void write(ByteWriter& w, const ResultBatch& m) {
  w.u64(m.lease_id);
  write_hash(w, m.model_hash);
  w.u32(static_cast<std::uint32_t>(m.items.size()));
  for (const ResultItem& it : m.items) {
    w.u64(it.individual_id);
    w.u8(static_cast<std::uint8_t>(it.status));
    w.f64(it.fitness);
    w.boolean(it.fell);
#define STRIDER_WRITE_METRIC(name) w.f64(it.name);
    STRIDER_REPORTED_METRICS(STRIDER_WRITE_METRIC)
#undef STRIDER_WRITE_METRIC
    w.string(it.error_text);
  }
}

Result<ResultBatch> read_result_batch(ByteReader& r) {
  ResultBatch m;
  m.lease_id = r.u64({"lease_id"});
  m.model_hash = read_hash(r, {"model_hash"});
  // id 8 + status 1 + fitness 8 + fell 1 + the metrics + text length 4.
  constexpr std::size_t kMinItemBytes = 8 + 1 + 8 + 1 + 8 * kReportedMetricCount + 4;
  const std::uint32_t n = r.count({"items"}, kMaxLeaseItems, kMinItemBytes);
  if (!r.broken() && n == 0) r.reject({"items"}, "a result batch must hold at least one result");
  m.items.resize(n);
  for (std::uint32_t i = 0; i < n && !r.broken(); ++i) {
    ResultItem& it = m.items[i];
    it.individual_id = r.u64({"items", i, "individual_id"});
    // Built only for a diagnostic: no allocation on the good path.
    const auto who = [&it] { return "individual " + std::to_string(it.individual_id); };
    const std::uint8_t status = r.u8({"items", i, "status"});
    if (!r.broken() && status > static_cast<std::uint8_t>(EvaluationStatus::kError))
      r.reject({"items", i, "status"}, "unknown evaluation status " + std::to_string(status) + " for " + who());
    it.status = static_cast<EvaluationStatus>(status);
    struct Metric {
      const char* name;
      double* value;
    };
    it.fitness = r.f64({"items", i, "fitness"});
    it.fell = r.boolean({"items", i, "fell"});
#define STRIDER_METRIC_ENTRY(name) {#name, &it.name},
    const Metric metrics[] = {{"fitness", &it.fitness}, STRIDER_REPORTED_METRICS(STRIDER_METRIC_ENTRY)};
#undef STRIDER_METRIC_ENTRY
    for (std::size_t k = 1; k < std::size(metrics); ++k) *metrics[k].value = r.f64({"items", i, metrics[k].name});
    if (r.broken()) break;
    for (const Metric& metric : metrics)
      if (!std::isfinite(*metric.value))
        r.reject({"items", i, metric.name},
                 std::string(metric.name) + " of " + who() + " is " + describe_non_finite(*metric.value));
    it.error_text = read_text(r, {"items", i, "error_text"}, kMaxTextBytes, true);
    if (r.broken()) break;
    if (status > static_cast<std::uint8_t>(EvaluationStatus::kError)) continue;
    if (it.status == EvaluationStatus::kOk && !it.error_text.empty())
      r.reject({"items", i, "error_text"}, "must be empty when " + who() + " was evaluated ok");
    if (it.status != EvaluationStatus::kOk && it.error_text.empty())
      r.reject({"items", i, "error_text"}, "a failed evaluation of " + who() + " must say why");
  }
  return finish(r, std::move(m));
}

void write(ByteWriter& w, const ResultAck& m) {
  w.u64(m.lease_id);
  w.u64_array(m.individual_ids);
}

Result<ResultAck> read_result_ack(ByteReader& r) {
  ResultAck m;
  m.lease_id = r.u64({"lease_id"});
  r.u64_array({"individual_ids"}, kMaxLeaseItems, m.individual_ids);
  return finish(r, std::move(m));
}

void write(ByteWriter& w, const ResultReject& m) {
  w.u64(m.lease_id);
  w.string(m.reason);
}

Result<ResultReject> read_result_reject(ByteReader& r) {
  ResultReject m;
  m.lease_id = r.u64({"lease_id"});
  m.reason = read_text(r, {"reason"}, kMaxTextBytes, false);
  return finish(r, std::move(m));
}

void write(ByteWriter& w, const ModelRequest& m) { write_hash(w, m.model_hash); }

Result<ModelRequest> read_model_request(ByteReader& r) {
  ModelRequest m;
  m.model_hash = read_hash(r, {"model_hash"});
  return finish(r, std::move(m));
}

void write(ByteWriter& w, const ModelData& m) {
  write_hash(w, m.model_hash);
  w.string(m.xml);
}

Result<ModelData> read_model_data(ByteReader& r) {
  ModelData m;
  m.model_hash = read_hash(r, {"model_hash"});
  m.xml = read_text(r, {"xml"}, kMaxModelXmlBytes, false);
  if (r.ok()) {
    const std::string actual = sha256_hex(m.xml);
    if (actual != m.model_hash)
      r.reject({"xml"}, "SHA-256 of the model text is " + actual + ", not the hash sent " + m.model_hash);
  }
  return finish(r, std::move(m));
}

void write(ByteWriter& w, const Error& m) {
  w.u16(static_cast<std::uint16_t>(m.code));
  w.string(m.text);
}

Result<Error> read_error(ByteReader& r) {
  Error m;
  const std::uint16_t code = r.u16({"code"});
  if (!r.broken() && (code < static_cast<std::uint16_t>(ErrorCode::kProtocolError) ||
                      code > static_cast<std::uint16_t>(ErrorCode::kInternal)))
    r.reject({"code"}, "unknown error code " + std::to_string(code));
  m.code = static_cast<ErrorCode>(code);
  m.text = read_text(r, {"text"}, kMaxTextBytes, false);
  return finish(r, std::move(m));
}

void write(ByteWriter&, const Goodbye&) {}

Result<Goodbye> read_goodbye(ByteReader& r) { return finish(r, Goodbye{}); }

// ---- dispatch ---------------------------------------------------------------

template <class M>
Result<M> read_body(ByteReader& r);
template <> Result<Hello> read_body<Hello>(ByteReader& r) { return read_hello(r); }
template <> Result<Challenge> read_body<Challenge>(ByteReader& r) { return read_challenge(r); }
template <> Result<AuthResponse> read_body<AuthResponse>(ByteReader& r) { return read_auth_response(r); }
template <> Result<AuthResult> read_body<AuthResult>(ByteReader& r) { return read_auth_result(r); }
template <> Result<WorkRequest> read_body<WorkRequest>(ByteReader& r) { return read_work_request(r); }
template <> Result<WorkLease> read_body<WorkLease>(ByteReader& r) { return read_work_lease(r); }
template <> Result<NoWork> read_body<NoWork>(ByteReader& r) { return read_no_work(r); }
template <> Result<Heartbeat> read_body<Heartbeat>(ByteReader& r) { return read_heartbeat(r); }
template <> Result<ResultBatch> read_body<ResultBatch>(ByteReader& r) { return read_result_batch(r); }
template <> Result<ResultAck> read_body<ResultAck>(ByteReader& r) { return read_result_ack(r); }
template <> Result<ResultReject> read_body<ResultReject>(ByteReader& r) { return read_result_reject(r); }
template <> Result<ModelRequest> read_body<ModelRequest>(ByteReader& r) { return read_model_request(r); }
template <> Result<ModelData> read_body<ModelData>(ByteReader& r) { return read_model_data(r); }
template <> Result<Error> read_body<Error>(ByteReader& r) { return read_error(r); }
template <> Result<Goodbye> read_body<Goodbye>(ByteReader& r) { return read_goodbye(r); }

template <class M>
Result<Message> decode_as(std::span<const std::uint8_t> body) {
  Result<M> m = decode<M>(body);
  if (!m.ok()) return Result<Message>(m.errors());
  return Result<Message>(Message(std::move(m).value()));
}

}  // namespace

template <class M>
void encode_frame(const M& message, std::vector<std::uint8_t>& out, std::uint16_t version) {
  if constexpr (std::is_same_v<M, Hello>) version = kHandshakeVersion;
  const std::size_t header = begin_frame(out);
  ByteWriter w(out);
  write(w, message);
  end_frame(out, header, M::kType, version);
}

template <class M>
Result<M> decode(std::span<const std::uint8_t> body) {
  ByteReader r(body, message_type_name(M::kType));
  return read_body<M>(r);
}

void encode_message(const Message& message, std::vector<std::uint8_t>& out, std::uint16_t version) {
  std::visit([&](const auto& m) { encode_frame(m, out, version); }, message);
}

MessageType message_type(const Message& message) {
  return std::visit([](const auto& m) { return std::decay_t<decltype(m)>::kType; }, message);
}

Result<Message> decode_message(const FrameView& frame) {
  switch (frame.type) {
    case MessageType::kHello: return decode_as<Hello>(frame.body);
    case MessageType::kChallenge: return decode_as<Challenge>(frame.body);
    case MessageType::kAuthResponse: return decode_as<AuthResponse>(frame.body);
    case MessageType::kAuthResult: return decode_as<AuthResult>(frame.body);
    case MessageType::kWorkRequest: return decode_as<WorkRequest>(frame.body);
    case MessageType::kWorkLease: return decode_as<WorkLease>(frame.body);
    case MessageType::kNoWork: return decode_as<NoWork>(frame.body);
    case MessageType::kHeartbeat: return decode_as<Heartbeat>(frame.body);
    case MessageType::kResultBatch: return decode_as<ResultBatch>(frame.body);
    case MessageType::kResultAck: return decode_as<ResultAck>(frame.body);
    case MessageType::kResultReject: return decode_as<ResultReject>(frame.body);
    case MessageType::kModelRequest: return decode_as<ModelRequest>(frame.body);
    case MessageType::kModelData: return decode_as<ModelData>(frame.body);
    case MessageType::kError: return decode_as<Error>(frame.body);
    case MessageType::kGoodbye: return decode_as<Goodbye>(frame.body);
  }
  Diagnostic d;
  d.element = "frame";
  d.attribute = "type";
  d.message = "unknown message type " + std::to_string(static_cast<std::uint16_t>(frame.type));
  return Result<Message>::failure(std::move(d));
}

#define STRIDER_PROTOCOL_INSTANTIATE(M)                                                   \
  template void encode_frame<M>(const M&, std::vector<std::uint8_t>&, std::uint16_t); \
  template Result<M> decode<M>(std::span<const std::uint8_t>);
STRIDER_PROTOCOL_INSTANTIATE(Hello)
STRIDER_PROTOCOL_INSTANTIATE(Challenge)
STRIDER_PROTOCOL_INSTANTIATE(AuthResponse)
STRIDER_PROTOCOL_INSTANTIATE(AuthResult)
STRIDER_PROTOCOL_INSTANTIATE(WorkRequest)
STRIDER_PROTOCOL_INSTANTIATE(WorkLease)
STRIDER_PROTOCOL_INSTANTIATE(NoWork)
STRIDER_PROTOCOL_INSTANTIATE(Heartbeat)
STRIDER_PROTOCOL_INSTANTIATE(ResultBatch)
STRIDER_PROTOCOL_INSTANTIATE(ResultAck)
STRIDER_PROTOCOL_INSTANTIATE(ResultReject)
STRIDER_PROTOCOL_INSTANTIATE(ModelRequest)
STRIDER_PROTOCOL_INSTANTIATE(ModelData)
STRIDER_PROTOCOL_INSTANTIATE(Error)
STRIDER_PROTOCOL_INSTANTIATE(Goodbye)
#undef STRIDER_PROTOCOL_INSTANTIATE

}  // namespace strider::protocol
