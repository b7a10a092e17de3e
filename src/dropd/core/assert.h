#pragma once

// Assertions for programmer bugs only (violated preconditions inside the library). They stay on in
// release builds because SLAM state corrupted silently is far more expensive than the check.
// Bad user input must throw dropd::InputError / ConfigError instead.

#include <cstdio>
#include <cstdlib>

#define DROPD_ASSERT(cond, msg)                                                                \
  do {                                                                                         \
    if (!(cond)) {                                                                             \
      std::fprintf(stderr, "%s:%d: assertion '%s' failed: %s\n", __FILE__, __LINE__, #cond,    \
                   msg);                                                                       \
      std::abort();                                                                            \
    }                                                                                          \
  } while (false)
