# SPDX-License-Identifier: MIT
# cmake -DNM= -DOBJCOPY= -DARCHIVE_IN=libnlopt.a -DARCHIVE_OUT=libgood_nlopt.a -DHEADER=good_nlopt_prefix.h
#       -DPREFIX=good_nl_ -DALLOC_PREFIX=good_nlopt_ -P GoodNLoptPrefix.cmake
#
# Makes the refine stage's private NLopt out of a stock static NLopt ARCHIVE_IN (cmake/GoodNLopt.cmake runs it):
#   - every defined global symbol S of the archive becomes PREFIX S (nm --defined-only: the API
#     nlopt_*, and NLopt's internal globals such as bobyqa or cobyla_minimize, which would clash
#     with another NLopt in the same program just as well), the references to it too;
#   - malloc / calloc / realloc / free become ALLOC_PREFIX malloc / ... (the refine arena);
#   - checks with NM: every defined global starts with PREFIX, no reference to an unprefixed
#     NLopt symbol or to any heap function remains, the four arena entry points are referenced,
#     no renamed symbol equals an arena entry point;
#   - writes ARCHIVE_OUT and HEADER: `#define nlopt_X PREFIX nlopt_X` for every API symbol (include it before <nlopt.h>).
# Only the toolchain's own nm and objcopy are used (GNU binutils or LLVM's: -g, -P, --defined-only,
# --undefined-only, --redefine-syms).
cmake_minimum_required(VERSION 3.20)
foreach(_v NM OBJCOPY ARCHIVE_IN ARCHIVE_OUT HEADER PREFIX ALLOC_PREFIX)
  if(NOT DEFINED ${_v} OR "${${_v}}" STREQUAL "")
    message(FATAL_ERROR "GoodNLoptPrefix: -D${_v}= is required")
  endif()
endforeach()
set(ALLOCATORS malloc calloc realloc free)

# nm_symbols(OUT_VAR ARCHIVE FLAGS...): the symbol names nm prints for ARCHIVE (POSIX format,
# one "name type [value size]" line per symbol, "archive[member]:" lines between members)
function(nm_symbols out lib)
  execute_process(COMMAND "${NM}" -P ${ARGN} "${lib}"
                  RESULT_VARIABLE rc OUTPUT_VARIABLE txt ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "GoodNLoptPrefix: ${NM} -P ${ARGN} ${lib} failed (${rc}):\n${err}")
  endif()
  string(REPLACE ";" "\\;" txt "${txt}")
  string(REPLACE "\n" ";" lines "${txt}")
  set(names "")
  foreach(line IN LISTS lines)
    # (the member lines end with ':'; tested first, as every MATCHES resets CMAKE_MATCH_n)
    if(NOT line MATCHES ":$" AND line MATCHES "^([^ \t]+)[ \t]+([A-Za-z?])([ \t].*)?$")
      list(APPEND names "${CMAKE_MATCH_1}")
    endif()
  endforeach()
  list(REMOVE_DUPLICATES names)
  list(SORT names)
  set(${out} "${names}" PARENT_SCOPE)
endfunction()

nm_symbols(defined "${ARCHIVE_IN}" -g --defined-only)
if(NOT defined)
  message(FATAL_ERROR "GoodNLoptPrefix: ${NM} found no defined global symbol in ${ARCHIVE_IN}")
endif()
# targets whose C symbols carry a leading underscore (Mach-O, some COFF): rename after it
set(us "")
if(NOT "nlopt_create" IN_LIST defined)
  if("_nlopt_create" IN_LIST defined)
    set(us "_")
  else()
    message(FATAL_ERROR "GoodNLoptPrefix: ${ARCHIVE_IN} defines no nlopt_create: not an NLopt archive?")
  endif()
endif()

set(map "")
set(api "")
set(arena_names "")
foreach(a IN LISTS ALLOCATORS)
  list(APPEND arena_names "${us}${ALLOC_PREFIX}${a}")
  if("${us}${a}" IN_LIST defined)
    message(FATAL_ERROR "GoodNLoptPrefix: ${ARCHIVE_IN} defines ${us}${a} itself")
  endif()
endforeach()
foreach(s IN LISTS defined)
  set(bare "${s}")
  if(us AND s MATCHES "^_(.*)$")
    set(bare "${CMAKE_MATCH_1}")
  endif()
  set(new "${us}${PREFIX}${bare}")
  if(new IN_LIST arena_names)
    message(FATAL_ERROR "GoodNLoptPrefix: ${s} would become ${new}, an arena entry point: choose another PREFIX")
  endif()
  string(APPEND map "${s} ${new}\n")
  if(bare MATCHES "^nlopt_")
    list(APPEND api "${bare}")
  endif()
endforeach()
foreach(a IN LISTS ALLOCATORS)
  string(APPEND map "${us}${a} ${us}${ALLOC_PREFIX}${a}\n")
endforeach()
set(map_file "${ARCHIVE_OUT}.redefine-syms")
file(WRITE "${map_file}" "${map}")

execute_process(COMMAND "${OBJCOPY}" "--redefine-syms=${map_file}" "${ARCHIVE_IN}" "${ARCHIVE_OUT}.tmp"
                RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "GoodNLoptPrefix: ${OBJCOPY} --redefine-syms=${map_file} ${ARCHIVE_IN} failed (${rc}):\n${err}")
endif()

# ---- the check, on the new archive
nm_symbols(now_defined "${ARCHIVE_OUT}.tmp" -g --defined-only)
nm_symbols(now_undef "${ARCHIVE_OUT}.tmp" -g --undefined-only)
list(LENGTH defined n_before)
list(LENGTH now_defined n_after)
if(NOT n_before EQUAL n_after)
  message(FATAL_ERROR "GoodNLoptPrefix: ${n_before} defined globals before the rename, ${n_after} after")
endif()
set(bad "")
foreach(s IN LISTS now_defined)
  if(NOT s MATCHES "^${us}${PREFIX}")
    list(APPEND bad "${s}")
  endif()
endforeach()
if(bad)
  message(FATAL_ERROR "GoodNLoptPrefix: defined without the prefix ${PREFIX}: ${bad}")
endif()
# a reference to a name NLopt defined (the rename missed it), or to anything that returns heap memory
set(heap_re "^${us}(malloc|calloc|realloc|reallocarray|free|cfree|posix_memalign|aligned_alloc|memalign|valloc|pvalloc|strdup|strndup|wcsdup|asprintf|vasprintf|open_memstream|open_wmemstream|getline|getdelim|realpath|tempnam|_Zn[wa].*|_Zd[la].*|__cxa_allocate_exception|__libc_(malloc|calloc|realloc|free|memalign)|__strdup|__strndup)(@.*)?$")
foreach(s IN LISTS now_undef)
  if(s IN_LIST defined OR s MATCHES "${heap_re}")
    list(APPEND bad "${s}")
  endif()
endforeach()
if(bad)
  message(FATAL_ERROR "GoodNLoptPrefix: ${ARCHIVE_OUT} still references: ${bad}")
endif()
foreach(a IN LISTS arena_names)
  if(NOT a IN_LIST now_undef)
    message(FATAL_ERROR "GoodNLoptPrefix: ${ARCHIVE_OUT} does not reference ${a}: the allocator rename did nothing")
  endif()
endforeach()

# ---- the header refine.c includes before <nlopt.h>
set(h "/* Generated by cmake/GoodNLoptPrefix.cmake from ${ARCHIVE_IN}: do not edit. */\n")
string(APPEND h "/* The refine stage's NLopt: every defined global symbol S is ${PREFIX}S. Included before\n")
string(APPEND h " * <nlopt.h>, these make its declarations (and the calls after them) name the prefixed copy. */\n")
string(APPEND h "#ifndef GOOD_NLOPT_PREFIX_H\n#define GOOD_NLOPT_PREFIX_H\n")
string(APPEND h "#define GOOD_NLOPT_SYMBOL_PREFIX \"${PREFIX}\"\n")
foreach(s IN LISTS api)
  string(APPEND h "#define ${s} ${PREFIX}${s}\n")
endforeach()
string(APPEND h "#endif /* GOOD_NLOPT_PREFIX_H */\n")
file(WRITE "${HEADER}" "${h}")
file(RENAME "${ARCHIVE_OUT}.tmp" "${ARCHIVE_OUT}")
list(LENGTH api n_api)
message(STATUS "GoodNLoptPrefix: ${n_after} symbols renamed to ${PREFIX}* (${n_api} API names in "
               "${HEADER}), ${ALLOCATORS} -> ${ALLOC_PREFIX}*; nm check passed")
