// bench_auth: the cost of authenticated traffic per message (figures, not a
// test): MessageSigner::Sign() and MessageVerifier::Verify() for each
// message size of docs/protocol.md's table ("Message sizes"), and both
// together; the step time of a whole run with and without a key is stage 1
// of tests/benchmark/whole/bench_ensemble.sh.
//
//   bench_auth [--iterations N]
#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "common/message_auth.h"

namespace {

struct Size {
  const char* what;
  size_t bytes;
};

// docs/protocol.md, "Message sizes" (encoded, fingerprint included).
constexpr Size kSizes[] = {
    {"proposal_t pendulum", 49},
    {"episode_result_t", 62},
    {"proposal_t half_cheetah", 69},
    {"plant_command_t pendulum", 88},
    {"learner_status_t", 101},
    {"step_t pendulum", 109},
    {"plant_command_t half_cheetah", 132},
    {"plant_state_t pendulum", 149},
    {"arbiter_status_t", 213},
    {"final_action_t pendulum", 226},
    {"final_action_t half_cheetah", 246},
    {"step_t half_cheetah", 369},
    {"plant_state_t half_cheetah", 433},
    {"run_announce_t (~3 KB config)", 3000},
    {"step_t at the limits", 4417},
};

double Seconds(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - since)
      .count();
}

}  // namespace

int main(int argc, char** argv) {
  long iterations = 200000;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--help") == 0 ||
        std::strcmp(argv[i], "-h") == 0) {
      std::printf("usage: bench_auth [--iterations N]\n");
      return 0;
    }
    if (std::strcmp(argv[i], "--iterations") == 0 && i + 1 < argc) {
      char* end = nullptr;
      iterations = std::strtol(argv[++i], &end, 10);
      if (*end != '\0' || iterations < 1) {
        std::fprintf(stderr, "bench_auth: --iterations must be >= 1\n");
        return 2;
      }
    } else {
      std::fprintf(stderr, "bench_auth: unknown argument '%s'\n", argv[i]);
      return 2;
    }
  }
  hbf::RunKey key{};
  for (size_t i = 0; i < key.size(); ++i) key[i] = static_cast<uint8_t>(i);
  std::printf("%-32s %8s %10s %10s %10s\n", "message", "bytes", "sign us",
              "verify us", "both us");
  for (const Size& size : kSizes) {
    hbf::MessageSigner signer(key, 42);
    hbf::MessageVerifier verifier(key);
    std::vector<uint8_t> message(size.bytes, 0x5a);
    // Sign: a copy of the message plus its trailer, as LcmBus publishes.
    std::vector<std::vector<uint8_t>> signed_copies(1024);
    auto start = std::chrono::steady_clock::now();
    for (long i = 0; i < iterations; ++i) {
      std::vector<uint8_t>& out = signed_copies[static_cast<size_t>(i) % 1024];
      out.assign(message.begin(), message.end());
      signer.Sign("HBF_PROPOSAL_01", &out);
    }
    const double sign_us = Seconds(start) * 1e6 / iterations;
    // Verify: fresh sequences, as received (each one once), signed in
    // batches outside the timed part.
    std::vector<std::vector<uint8_t>> fresh(1024);
    long accepted = 0;
    double verify_s = 0;
    for (long done = 0; done < iterations;) {
      const long batch = std::min<long>(1024, iterations - done);
      for (long b = 0; b < batch; ++b) {
        fresh[static_cast<size_t>(b)] = message;
        signer.Sign("HBF_PROPOSAL_01", &fresh[static_cast<size_t>(b)]);
      }
      start = std::chrono::steady_clock::now();
      for (long b = 0; b < batch; ++b) {
        const auto& f = fresh[static_cast<size_t>(b)];
        accepted += verifier
                        .Verify("HBF_PROPOSAL_01", f.data(),
                                static_cast<int64_t>(f.size()))
                        .ok();
      }
      verify_s += Seconds(start);
      done += batch;
    }
    const double verify_us = verify_s * 1e6 / iterations;
    if (accepted != iterations) {
      std::fprintf(stderr, "bench_auth: %ld of %ld verified\n", accepted,
                   iterations);
      return 1;
    }
    std::printf("%-32s %8zu %10.3f %10.3f %10.3f\n", size.what, size.bytes,
                sign_us, verify_us, sign_us + verify_us);
  }
  return 0;
}
