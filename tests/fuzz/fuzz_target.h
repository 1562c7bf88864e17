#pragma once

// The entry point every fuzz target of tests/fuzz/ defines: libFuzzer's
// (clang, -DHBF_FUZZ=ON, tests/fuzz/fuzz.sh), and the corpus replay
// (replay_main.cc, every build, ctest fuzz_corpus_<target>).
//
// A target returns 0 for every input: bad input must end in one of the
// errors the code documents (std::invalid_argument, std::runtime_error)
// or be counted; anything else (another exception, a crash, a sanitizer
// report, a broken invariant) is a finding.

#include <cstddef>
#include <cstdint>
#include <string>

/// Runs one input through the target.
extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size);

namespace hbf::fuzz {

/// A file of this process (in $TMPDIR or /tmp) holding `size` bytes of
/// `data`, for targets whose code under test reads a path; the same path
/// every call, rewritten each time.
std::string InputFile(const uint8_t* data, size_t size, const char* suffix);

/// Aborts with `what` on stderr: a finding (an invariant the target checks
/// did not hold).
[[noreturn]] void Finding(const std::string& what);

}  // namespace hbf::fuzz
