/* SPDX-License-Identifier: MIT */
/*
 * good-memreport-nusc: good-memreport's table at good-nusc's capacities. The same source, compiled against
 * good_nusc_lib (-DGOOD_USER_CONFIG=nusc_config.h): docs/MEMORY.md's memreport-nusc block, checked by the
 * memory_doc_nusc test.
 */
#include "good-memreport.c"
