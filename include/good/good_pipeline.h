/* SPDX-License-Identifier: MIT */
#ifndef GOOD_PIPELINE_H
#define GOOD_PIPELINE_H
/*
 * Compatibility header: the fuser stage's header was good_pipeline.h, its counters good_fuse_stats_t and
 * their check good_fuse_stats_consistent. They are good_fuser.h, good_fuser_stats_t and
 * good_fuser_stats_consistent now (one stage, one name: docs/DESIGN.md, "Names"). New code includes
 * good_fuser.h; this header stays for code written against the earlier names.
 */
#include "good/good_fuser.h"

#define good_fuse_stats good_fuser_stats
#define good_fuse_stats_t good_fuser_stats_t
#define good_fuse_stats_consistent good_fuser_stats_consistent

#endif /* GOOD_PIPELINE_H */
