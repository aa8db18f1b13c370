// A check that stays on in Release builds (assert() does not): a fuzz
// target's property failing must crash, so libFuzzer and the corpus replay
// both see it.
#ifndef ROBOEMU_TESTS_FUZZ_FUZZ_CHECK_H_
#define ROBOEMU_TESTS_FUZZ_FUZZ_CHECK_H_

#include <cstdio>
#include <cstdlib>

#define ROBOEMU_FUZZ_CHECK(condition, message)                             \
  do {                                                                     \
    if (!(condition)) {                                                    \
      std::fprintf(stderr, "%s:%d: fuzz check failed: %s: %s\n", __FILE__, \
                   __LINE__, #condition, (message));                       \
      std::abort();                                                        \
    }                                                                      \
  } while (false)

#endif  // ROBOEMU_TESTS_FUZZ_FUZZ_CHECK_H_
