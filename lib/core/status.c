/* SPDX-License-Identifier: MIT */
#include "good/good_types.h"

const char *good_status_str(good_status_t s)
{
    switch (s) {
    case GOOD_OK: return "GOOD_OK";
    case GOOD_NOTE_TRUNCATED: return "GOOD_NOTE_TRUNCATED";
    case GOOD_NOTE_MAXEVAL: return "GOOD_NOTE_MAXEVAL";
    case GOOD_NOTE_REJECTED: return "GOOD_NOTE_REJECTED";
    case GOOD_ERR_INVAL: return "GOOD_ERR_INVAL";
    case GOOD_ERR_RANGE: return "GOOD_ERR_RANGE";
    case GOOD_ERR_CAPACITY: return "GOOD_ERR_CAPACITY";
    case GOOD_ERR_WORKSPACE: return "GOOD_ERR_WORKSPACE";
    case GOOD_ERR_NUMERIC: return "GOOD_ERR_NUMERIC";
    case GOOD_ERR_OPTIM: return "GOOD_ERR_OPTIM";
    case GOOD_ERR_STATE: return "GOOD_ERR_STATE";
    case GOOD_ERR_IO: return "GOOD_ERR_IO";
    default: return "GOOD_UNKNOWN_STATUS";
    }
}
