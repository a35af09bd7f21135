/* fuzz_check.h: the fuzz targets' check. A failed one aborts, which
 * libFuzzer reports as a crash with the input that caused it. */
#ifndef FUZZ_CHECK_H
#define FUZZ_CHECK_H

#include <stdlib.h>

#define CHECK(c)                                                                                  \
    do {                                                                                          \
        if (!(c)) {                                                                               \
            abort();                                                                              \
        }                                                                                         \
    } while (0)

#endif /* FUZZ_CHECK_H */
