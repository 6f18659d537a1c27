/* SPDX-License-Identifier: MIT */
/*
 * A qemu-user TCG plugin (QEMU plugin API version 1, Debian 12's qemu 7.2): the guest instructions
 * executed between the calls of good_soak_mark_begin() and good_soak_mark_end() (tools/verify/good-soak.c with
 * --callgrind), one line per interval to out=FILE. Debian ships no counting plugin, hence this one.
 *
 *   qemu-aarch64 -plugin build/qemu-insn.so,out=FILE [-L / ...] good-soak ... --callgrind
 *
 * Counting: a callback per executed translation block adds its instruction count (the guest is
 * single-threaded, so one counter suffices). The markers are found by the symbol of a block's first
 * instruction, so the guest binary must keep its symbols (not stripped).
 * Only the few declarations used are written here (the API's header is not packaged by Debian).
 */
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

typedef uint64_t qemu_plugin_id_t;
struct qemu_plugin_tb;
struct qemu_plugin_insn;
typedef struct qemu_info_t qemu_info_t;
typedef void (*qemu_plugin_vcpu_tb_trans_cb_t)(qemu_plugin_id_t id, struct qemu_plugin_tb *tb);
typedef void (*qemu_plugin_vcpu_udata_cb_t)(unsigned int vcpu_index, void *userdata);
typedef void (*qemu_plugin_udata_cb_t)(qemu_plugin_id_t id, void *userdata);
enum qemu_plugin_cb_flags { QEMU_PLUGIN_CB_NO_REGS = 0 };

void qemu_plugin_register_vcpu_tb_trans_cb(qemu_plugin_id_t id, qemu_plugin_vcpu_tb_trans_cb_t cb);
void qemu_plugin_register_vcpu_tb_exec_cb(struct qemu_plugin_tb *tb, qemu_plugin_vcpu_udata_cb_t cb,
                                          enum qemu_plugin_cb_flags flags, void *userdata);
void qemu_plugin_register_atexit_cb(qemu_plugin_id_t id, qemu_plugin_udata_cb_t cb, void *userdata);
size_t qemu_plugin_tb_n_insns(const struct qemu_plugin_tb *tb);
struct qemu_plugin_insn *qemu_plugin_tb_get_insn(const struct qemu_plugin_tb *tb, size_t idx);
const char *qemu_plugin_insn_symbol(const struct qemu_plugin_insn *insn);

#define EXPORT __attribute__((visibility("default")))
EXPORT int qemu_plugin_version = 1;
EXPORT int qemu_plugin_install(qemu_plugin_id_t id, const qemu_info_t *info, int argc, char **argv);

static uint64_t g_count, g_begin;
static uint64_t g_intervals;
static int g_open;
static FILE *g_out;

static void on_tb(unsigned int vcpu, void *n)
{
    (void)vcpu;
    g_count += (uint64_t)(uintptr_t)n;
}

static void on_begin(unsigned int vcpu, void *n)
{
    on_tb(vcpu, n);
    g_begin = g_count;
    g_open = 1;
}

static void on_end(unsigned int vcpu, void *n)
{
    if (g_open && g_out != NULL) {
        fprintf(g_out, "%llu\n", (unsigned long long)(g_count - g_begin));
        g_intervals++;
    }
    g_open = 0;
    on_tb(vcpu, n);
}

static void on_trans(qemu_plugin_id_t id, struct qemu_plugin_tb *tb)
{
    const size_t n = qemu_plugin_tb_n_insns(tb);
    const char *sym = n > 0u ? qemu_plugin_insn_symbol(qemu_plugin_tb_get_insn(tb, 0)) : NULL;
    qemu_plugin_vcpu_udata_cb_t cb = on_tb;
    (void)id;
    if (sym != NULL && strcmp(sym, "good_soak_mark_begin") == 0) {
        cb = on_begin;
    } else if (sym != NULL && strcmp(sym, "good_soak_mark_end") == 0) {
        cb = on_end;
    }
    qemu_plugin_register_vcpu_tb_exec_cb(tb, cb, QEMU_PLUGIN_CB_NO_REGS, (void *)(uintptr_t)n);
}

static void on_exit_cb(qemu_plugin_id_t id, void *p)
{
    (void)id;
    (void)p;
    if (g_out != NULL) {
        fclose(g_out);
        g_out = NULL;
    }
    fprintf(stderr, "qemu-insn: %llu intervals, %llu guest instructions in all\n",
            (unsigned long long)g_intervals, (unsigned long long)g_count);
}

int qemu_plugin_install(qemu_plugin_id_t id, const qemu_info_t *info, int argc, char **argv)
{
    int i;
    (void)info;
    for (i = 0; i < argc; i++) {
        if (strncmp(argv[i], "out=", 4) == 0) {
            g_out = fopen(argv[i] + 4, "w");
        }
    }
    if (g_out == NULL) {
        fprintf(stderr, "qemu-insn: give out=FILE (writable)\n");
        return 1;
    }
    qemu_plugin_register_vcpu_tb_trans_cb(id, on_trans);
    qemu_plugin_register_atexit_cb(id, on_exit_cb, NULL);
    return 0;
}
