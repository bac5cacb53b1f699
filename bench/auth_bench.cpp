// The cost of authenticated links per frame: signing, and verifying a good
// frame and a forged one (what a flood costs the receiver), at the frame
// sizes midhmi sends: an LP-BUS sample (55 bytes), an armband frame of
// 8 x 8 float32 sEMG values (296) and of 8 x 64 (2088).
#include <benchmark/benchmark.h>

#include <vector>

#include "midhmi/drivers/auth_verifier.hpp"

namespace {

using namespace midhmi;
namespace auth = midhmi::drivers::auth;
constexpr std::uint64_t kTestSession = 0x1122334455667788;  // one session for every frame a test signs

const LinkKey& key() {
  static const LinkKey k(std::vector<std::uint8_t>(32, 7));
  return k;
}
const LinkKey& other_key() {
  static const LinkKey k(std::vector<std::uint8_t>(32, 9));
  return k;
}

void BM_Sign(benchmark::State& state) {
  auth::Signer s(key(), auth::links::emg, auth::Content::armband, kTestSession, auth::Counting::sequence, 0);
  const std::vector<std::uint8_t> payload(std::size_t(state.range(0)), 1);
  std::vector<std::uint8_t> frame;
  for (auto _ : state) {
    s.sign(payload, frame);
    benchmark::DoNotOptimize(frame.data());
  }
  state.SetBytesProcessed(std::int64_t(state.iterations()) * state.range(0));
}

// Verifies a stream of frames signed with `signer_key`: the receiver's cost per frame.
void verify(benchmark::State& state, const LinkKey& signer_key) {
  auth::Signer s(signer_key, auth::links::emg, auth::Content::armband, kTestSession, auth::Counting::sequence, 0);
  const std::vector<std::uint8_t> payload(std::size_t(state.range(0)), 1);
  std::vector<std::uint8_t> stream;
  constexpr int kFrames = 256;
  for (int k = 0; k < kFrames; ++k) {
    const auto f = s.sign(payload);
    stream.insert(stream.end(), f.begin(), f.end());
  }
  std::size_t accepted = 0;
  for (auto _ : state) {
    state.PauseTiming();
    auth::Verifier v(key(), auth::VerifierOptions{.link = auth::links::emg});
    state.ResumeTiming();
    v.feed(stream, [&](const auth::VerifiedFrame&) { ++accepted; });
    benchmark::DoNotOptimize(accepted);
  }
  state.SetItemsProcessed(std::int64_t(state.iterations()) * kFrames);
  state.SetBytesProcessed(std::int64_t(state.iterations() * stream.size()));
}

void BM_VerifyGood(benchmark::State& state) { verify(state, key()); }
void BM_VerifyForged(benchmark::State& state) { verify(state, other_key()); }

}  // namespace

BENCHMARK(BM_Sign)->Arg(55)->Arg(296)->Arg(2088);
BENCHMARK(BM_VerifyGood)->Arg(55)->Arg(296)->Arg(2088);
BENCHMARK(BM_VerifyForged)->Arg(55)->Arg(296)->Arg(2088);
