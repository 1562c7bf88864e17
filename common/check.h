#pragma once

#include <cstdio>
#include <cstdlib>

// Broken invariants abort loudly, in every build type (unlike assert).
#define HBF_CHECK(condition)                                          \
  do {                                                                \
    if (!(condition)) {                                               \
      std::fprintf(stderr, "%s:%d: invariant failed: %s\n", __FILE__, \
                   __LINE__, #condition);                             \
      std::abort();                                                   \
    }                                                                 \
  } while (false)
