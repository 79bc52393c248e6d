// Throughput of the hot path: a WorkLease out, a ResultBatch back, per genome
// (61 genes, 64 per lease). Prints figures only; run bench_protocol by hand.
#include <benchmark/benchmark.h>

#include <vector>

#include "common/core/sha256.hpp"
#include "common/protocol/frame_decoder.hpp"
#include "common/protocol/message_codec.hpp"

namespace strider::protocol {
namespace {

constexpr int kGenes = 61;

WorkLease make_lease(int n) {
  WorkLease m{1, 30000, sha256_hex("model"), {}};
  for (int i = 0; i < n; ++i) {
    LeaseItem it{std::uint64_t(i), std::vector<double>(kGenes)};
    for (int g = 0; g < kGenes; ++g) it.genome[g] = 0.001 * (i * kGenes + g);
    m.items.push_back(std::move(it));
  }
  return m;
}

ResultBatch make_batch(int n) {
  ResultBatch m{1, sha256_hex("model"), {}};
  for (int i = 0; i < n; ++i)
    m.items.push_back(ResultItem{std::uint64_t(i), EvaluationStatus::kOk, 10.0 + i, false, 5, 4.5, 0.6, 2.7, 900, 120, 12.7, ""});
  return m;
}

template <class M>
void encode_loop(benchmark::State& state, const M& m) {
  std::vector<std::uint8_t> out;
  for (auto _ : state) {
    out.clear();
    encode_frame(m, out);
    benchmark::DoNotOptimize(out.data());
  }
  state.SetItemsProcessed(state.iterations() * state.range(0));
  state.SetBytesProcessed(state.iterations() * std::int64_t(out.size()));
}

template <class M>
void decode_loop(benchmark::State& state, const M& m) {
  std::vector<std::uint8_t> bytes;
  encode_frame(m, bytes);
  FrameDecoder decoder;
  for (auto _ : state) {
    decoder.feed(bytes);
    auto r = decode<M>(decoder.frame()->body);
    benchmark::DoNotOptimize(r);
  }
  state.SetItemsProcessed(state.iterations() * state.range(0));
  state.SetBytesProcessed(state.iterations() * std::int64_t(bytes.size()));
}

void BM_EncodeWorkLease(benchmark::State& s) { encode_loop(s, make_lease(int(s.range(0)))); }
void BM_DecodeWorkLease(benchmark::State& s) { decode_loop(s, make_lease(int(s.range(0)))); }
void BM_EncodeResultBatch(benchmark::State& s) { encode_loop(s, make_batch(int(s.range(0)))); }
void BM_DecodeResultBatch(benchmark::State& s) { decode_loop(s, make_batch(int(s.range(0)))); }

BENCHMARK(BM_EncodeWorkLease)->Arg(1)->Arg(64);
BENCHMARK(BM_DecodeWorkLease)->Arg(1)->Arg(64);
BENCHMARK(BM_EncodeResultBatch)->Arg(1)->Arg(64);
BENCHMARK(BM_DecodeResultBatch)->Arg(1)->Arg(64);

}  // namespace
}  // namespace strider::protocol

BENCHMARK_MAIN();
