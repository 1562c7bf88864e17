#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <map>
#include <string>

#include "tests/fuzz/fuzz_target.h"

namespace hbf::fuzz {

std::string InputFile(const uint8_t* data, size_t size, const char* suffix) {
  static std::map<std::string, std::string> paths;
  std::string& path = paths[suffix];
  if (path.empty()) {
    const char* tmp = std::getenv("TMPDIR");
    path = std::string(tmp != nullptr && *tmp != '\0' ? tmp : "/tmp") +
           "/hbf-fuzz-" + std::to_string(getpid()) + suffix;
  }
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (f == nullptr) Finding("cannot write the input file " + path);
  if (size > 0 && std::fwrite(data, 1, size, f) != size) {
    Finding("cannot write the input file " + path);
  }
  std::fclose(f);
  return path;
}

void Finding(const std::string& what) {
  std::fprintf(stderr, "fuzz finding: %s\n", what.c_str());
  std::abort();
}

}  // namespace hbf::fuzz
