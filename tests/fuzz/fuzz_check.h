/* SPDX-License-Identifier: MIT */
#ifndef GOOD_FUZZ_CHECK_H
#define GOOD_FUZZ_CHECK_H
/* An invariant that does not hold is a finding: print it and abort (libFuzzer
 * saves the input as crash-*). */
#include <stdio.h>
#include <stdlib.h>

#define FZ_CHECK(cond)                                                                        \
    do {                                                                                      \
        if (!(cond)) {                                                                        \
            fprintf(stderr, "%s:%d: invariant failed: %s\n", __FILE__, __LINE__, #cond);      \
            abort();                                                                          \
        }                                                                                     \
    } while (0)

int LLVMFuzzerTestOneInput(const unsigned char *data, size_t size);

#endif
