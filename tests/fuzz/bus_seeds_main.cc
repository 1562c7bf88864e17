// Writes seed inputs of the bus_receive fuzz target (bus_receive_fuzz.cc)
// to DIR, for every message type of hbf/wire_rules.hpp or only those named:
//
//   TYPE_valid      a random valid encoding of the target's run (42)
//   TYPE_minimal    every length 0, every string empty
//   TYPE_other_run  a random valid encoding of another run (43)
//   TYPE_forged     the minimal encoding with its first length field 2^28
//                   (types with a length field only)
//
// Each file is one byte (the type's number in the list), then the message.
// The same type always gets the same files (the random values are seeded by
// the type's name). Not a test: run it when a message type is added, and
// commit the new type's seeds to tests/fuzz/corpus/bus_receive/.
//
//   fuzz_bus_seeds DIR [TYPE...]
#include <cstdio>
#include <fstream>
#include <set>
#include <string>
#include <vector>

#include "common/random.h"
#include "hbf/wire_rules.hpp"
#include "tests/common/wire_samples.h"

namespace hbf {
namespace {

constexpr int64_t kRun = 42;       // bus_receive_fuzz.cc's run filter
constexpr int64_t kOtherRun = 43;  // another run

uint64_t NameSeed(const std::string& name) {
  uint64_t h = 1469598103934665603ull;  // FNV-1a
  for (const char c : name) {
    h = (h ^ static_cast<uint8_t>(c)) * 1099511628211ull;
  }
  return h;
}

bool Write(const std::string& path, int index,
           const std::vector<uint8_t>& message) {
  std::ofstream out(path, std::ios::binary);
  const char type = static_cast<char>(index);
  out.write(&type, 1);
  out.write(reinterpret_cast<const char*>(message.data()),
            static_cast<std::streamsize>(message.size()));
  return static_cast<bool>(out);
}

template <class Msg>
int WriteSeeds(const std::string& dir, int index,
               const std::set<std::string>& wanted) {
  const WireLayout& layout = WireRules<Msg>::Layout();
  const std::string name = layout.type_name;
  if (!wanted.empty() && wanted.count(name) == 0) return 0;
  Rng rng(NameSeed(name));
  const std::string base = dir + "/" + name;
  int written = 0;
  const std::vector<uint8_t> minimal =
      testing::SampleEncoding(layout, &rng, kRun, /*minimal=*/true);
  written += Write(base + "_valid", index,
                   testing::SampleEncoding(layout, &rng, kRun));
  written += Write(base + "_minimal", index, minimal);
  written += Write(base + "_other_run", index,
                   testing::SampleEncoding(layout, &rng, kOtherRun));
  const std::vector<int> lengths = testing::LengthFields(layout);
  if (!lengths.empty()) {
    written += Write(base + "_forged", index,
                     testing::WithLength(layout, minimal, lengths.front(),
                                         int64_t{1} << 28));
  }
  return written;
}

template <class... T>
int WriteAll(const std::string& dir, const std::set<std::string>& wanted,
             WireTypeList<T...>) {
  int index = 0;
  int written = 0;
  ((written += WriteSeeds<T>(dir, index++, wanted)), ...);
  return written;
}

}  // namespace
}  // namespace hbf

int main(int argc, char** argv) {
  if (argc < 2 || std::string(argv[1]) == "--help") {
    std::fprintf(stderr, "usage: %s DIR [TYPE...]\n", argv[0]);
    return argc < 2 ? 2 : 0;
  }
  const std::set<std::string> wanted(argv + 2, argv + argc);
  const int written = hbf::WriteAll(argv[1], wanted, hbf::AllWireTypes{});
  if (written == 0) {
    std::fprintf(stderr, "%s: no seeds written (unknown type?)\n", argv[0]);
    return 2;
  }
  std::printf("wrote %d seeds to %s\n", written, argv[1]);
  return 0;
}
