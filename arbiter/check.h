#pragma once

#include <cstdio>
#include <cstdlib>

/// Aborts loudly when a broken invariant of the arbiter code is found. This
/// is for programming errors only; bad user input throws instead.
#define HBF_ARBITER_CHECK(condition)                                  \
  do {                                                                \
    if (!(condition)) {                                               \
      std::fprintf(stderr, "%s:%d: invariant failed: %s\n", __FILE__, \
                   __LINE__, #condition);                             \
      std::abort();                                                   \
    }                                                                 \
  } while (false)
