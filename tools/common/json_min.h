/* SPDX-License-Identifier: MIT */
#ifndef GOOD_JSON_MIN_H
#define GOOD_JSON_MIN_H
/*
 * A small strict JSON reader for the tools (RFC 8259: no NaN / Infinity, no comments, no trailing
 * commas; UTF-8 passed through, \uXXXX escapes decoded). The whole document becomes a tree of nodes
 * held in one heap array (tools may allocate; the library never includes this). Errors give the
 * line and column. Written for the nuScenes pack's samples.json and submission files (a few MB).
 */
#include <stddef.h>
#include <stdint.h>

typedef enum json_type {
    JSON_NULL = 0,
    JSON_FALSE,
    JSON_TRUE,
    JSON_NUMBER,
    JSON_STRING,
    JSON_ARRAY,
    JSON_OBJECT
} json_type_t;

typedef struct json_node {
    uint8_t type;       /* json_type_t */
    int32_t first;      /* first child (array element / object member), -1 none */
    int32_t next;       /* next sibling, -1 none */
    uint32_t n;         /* children (array, object) or string length in bytes */
    double num;         /* JSON_NUMBER */
    const char *str;    /* JSON_STRING: decoded, NUL-terminated (in the document's text copy) */
    const char *key;    /* member of an object: its decoded key, else NULL */
} json_node_t;

typedef struct json_doc {
    json_node_t *nodes; /* nodes[0] is the root */
    size_t n_nodes, cap;
    char *text;         /* the document's own copy (strings are decoded in place) */
} json_doc_t;

/* Parses text[0..len). Returns 0, or -1 with a message "line L col C: what" in err. */
int json_parse(json_doc_t *doc, const char *text, size_t len, char *err, size_t err_len);
/* Reads and parses a file; -1 with a message (the path is not repeated) on an I/O or syntax error. */
int json_load_file(json_doc_t *doc, const char *path, char *err, size_t err_len);
void json_free(json_doc_t *doc);

/* Navigation (NULL-safe: a NULL node or a wrong type gives NULL / 0). */
const json_node_t *json_root(const json_doc_t *doc);
const json_node_t *json_get(const json_doc_t *doc, const json_node_t *obj, const char *key);
const json_node_t *json_child(const json_doc_t *doc, const json_node_t *n);  /* first child */
const json_node_t *json_next(const json_doc_t *doc, const json_node_t *n);   /* next sibling */
/* An array of exactly n numbers into out[0..n): 0, else -1. */
int json_numbers(const json_doc_t *doc, const json_node_t *arr, double *out, size_t n);
/* An array of r arrays of c numbers (row-major) into out[0..r*c): 0, else -1. */
int json_matrix(const json_doc_t *doc, const json_node_t *arr, double *out, size_t r, size_t c);

#endif /* GOOD_JSON_MIN_H */
