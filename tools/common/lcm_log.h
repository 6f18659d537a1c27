/* SPDX-License-Identifier: MIT */
#ifndef GOOD_TOOLS_LCM_LOG_H
#define GOOD_TOOLS_LCM_LOG_H
/* One event into an LCM log file (tool-side: lcm_eventlog_write_event does its own I/O). */
#include <lcm/eventlog.h>
#include <stdint.h>
#include <string.h>

/** @return 0, or -1 when the write failed */
static inline int lcm_log_put(lcm_eventlog_t *log, int64_t ts, const char *ch, const void *data, size_t len)
{
    lcm_eventlog_event_t ev;
    memset(&ev, 0, sizeof ev);
    ev.timestamp = ts;
    ev.channellen = (int32_t)strlen(ch);
    ev.channel = (char *)(uintptr_t)ch;
    ev.datalen = (int32_t)len;
    ev.data = (void *)(uintptr_t)data;
    return lcm_eventlog_write_event(log, &ev) == 0 ? 0 : -1;
}

#endif
