/* SPDX-License-Identifier: MIT */
#ifndef GOOD_CORE_INTERNAL_H
#define GOOD_CORE_INTERNAL_H
/* Library-private helpers: assertions and checks. Not installed. */
#include "good/good_types.h"

/* GOOD_ASSERT(c): a contract check. Unit tests map it to cmocka's mock_assert;
 * GOOD_NO_ASSERT (or NDEBUG) compiles it out; a user may define their own. */
#ifndef GOOD_ASSERT
#if defined(UNIT_TESTING)
extern void mock_assert(const int result, const char *const expression,
                        const char *const file, const int line);
#define GOOD_ASSERT(c) mock_assert((int)(c), #c, __FILE__, __LINE__)
#elif defined(GOOD_NO_ASSERT) || defined(NDEBUG)
#define GOOD_ASSERT(c) ((void)0)
#else
#include <assert.h>
#define GOOD_ASSERT(c) assert(c)
#endif
#endif

/* Asserts in debug builds, returns `ret` in all builds (ETL_ASSERT_OR_RETURN). */
#define GOOD_ASSERT_OR_RETURN(c, ret) \
    do {                              \
        if (!(c)) {                   \
            GOOD_ASSERT(c);           \
            return (ret);             \
        }                             \
    } while (0)

#endif /* GOOD_CORE_INTERNAL_H */
