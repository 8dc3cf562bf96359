/* Fuzz target: an OpenFOAM field file as setup reads it, with its #include's put in place
 * (jt_foam_source_read, src/cfd/foam_source.c). The input is the field, 0/U, then a line "@@",
 * then 0/include/inlet, a file it may #include (as the motorBike tutorials' fields do).
 * The oracle: a read that succeeds maps every offset of the expanded text to a file and a line,
 * and every include of the main file can be put in place and the text read again. */
#include "fuzz_util.h"

#include "cfd/foam_source.h"

#include <stdio.h>
#include <stdlib.h>

static void check_source(jt_foam_source *s, const jt_foam_roots *roots)
{
    for (size_t off = 0; off < s->len; off += 1 + s->len / 64) {
        const char *path = NULL;
        int line = 0;
        jt_foam_source_where(s, off, &path, &line);
        size_t main_off;
        int top;
        if (path == NULL || line < 1 ||
            (jt_foam_source_main_offset(s, off, &main_off, &top) && main_off > s->main_len)) {
            fprintf(stderr, "fuzz: offset %zu maps to no file and line\n", off);
            abort();
        }
    }
    /* the last first: the earlier ones stay where they are */
    for (int k = s->n_top - 1; k >= 0 && k < s->n_top; k--) {
        jt_error err;
        jt_status st = jt_foam_source_inline(s, k, roots, &err);
        fz_check(st, &err);
        if (st != JT_OK) {
            return;
        }
    }
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    char path[512], dir[600];
    fz_reset();
    const uint8_t *a, *b;
    size_t na, nb;
    fz_split(data, size, &a, &na, &b, &nb);
    fz_write("case/0/U", a, na, path);
    if (b != NULL) {
        fz_write("case/0/include/inlet", b, nb, path);
    }
    snprintf(dir, sizeof dir, "%s/case", fz_dir());
    jt_foam_roots roots = {.case_dir = dir, .etc_dir = ""};
    snprintf(dir, sizeof dir, "%s/case/0", fz_dir());
    jt_foam_source s = {0};
    jt_error err;
    jt_status st = jt_foam_source_read(dir, "U", &roots, &s, &err);
    fz_check(st, &err);
    if (st == JT_OK) {
        check_source(&s, &roots);
    }
    jt_foam_source_free(&s);
    return 0;
}
