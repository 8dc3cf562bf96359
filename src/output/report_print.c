/* print.html: the whole report as one document, for "print to PDF" (and --pdf): the front
 * page, then every state page in the table's order, each from the same body text as its own
 * page (report_state.c) with its paths made relative to the report's root and without what is
 * for the screen only. */
#include "output/report_impl.h"

#include "core/util.h"

#include <stdlib.h>
#include <string.h>
#include <unistd.h>

void rp_expand(FILE *fp, const char *body, bool print)
{
    bool screen_only = false;
    for (const char *p = body; *p != '\0'; p++) {
        switch (*p) {
        case '\x01': fputs(print || screen_only ? "" : "../", fp); break;
        case '\x02': fputs(print && !screen_only ? "states/" : "", fp); break;
        case '\x03': screen_only = print; break;
        case '\x04': screen_only = false; break;
        default:
            if (!screen_only) {
                fputc(*p, fp);
            }
        }
    }
}

static jt_status read_rel(const rp_ctx *c, const char *rel, jt_text *out, jt_error *err)
{
    char path[4096];
    if (!jt_pathf(path, sizeof path, "%s/%s", c->tmp, rel)) {
        return jt_fail(err, JT_ERR_USAGE, c->tmp, 0, "", "report path too long");
    }
    return jt_text_read(path, (size_t)1 << 30, out, err);
}

/* index.html's <main> ... </main> */
static jt_status copy_front(FILE *fp, const rp_ctx *c, jt_error *err)
{
    jt_text t;
    jt_status st = read_rel(c, "index.html", &t, err);
    if (st != JT_OK) {
        return st;
    }
    const char *a = strstr(t.data, "<header>"), *b = strstr(t.data, "</main>");
    if (a == NULL || b == NULL || b < a) {
        st = jt_fail(err, JT_ERR_INTERNAL, c->tmp, 0, "index.html", "no <header> ... </main>");
    } else {
        fwrite(a, 1, (size_t)(b - a) + strlen("</main>"), fp);
        fputc('\n', fp);
    }
    jt_text_free(&t);
    return st;
}

static jt_status copy_page(FILE *fp, const rp_ctx *c, const rp_row *r, jt_error *err)
{
    char rel[512], path[4096];
    snprintf(rel, sizeof rel, "states/%s.print", r->name);
    jt_text t;
    jt_status st = read_rel(c, rel, &t, err);
    if (st == JT_OK) {
        fwrite(t.data, 1, t.len, fp);
        jt_text_free(&t);
    }
    if (jt_pathf(path, sizeof path, "%s/%s", c->tmp, rel)) {
        (void)unlink(path); /* a part of print.html only */
    }
    return st;
}

jt_status rp_write_print(rp_ctx *c, jt_error *err)
{
    rp_file f;
    jt_status st = rp_open(&f, c, "print.html", err);
    if (st != JT_OK) {
        return st;
    }
    rp_head(f.fp, "Jettison clearance report (for printing)", "");
    st = copy_front(f.fp, c, err);
    for (int k = 0; k < c->n_rows && st == JT_OK; k++) {
        st = c->rows[k].page ? copy_page(f.fp, c, &c->rows[k], err) : JT_OK;
    }
    rp_foot(f.fp);
    jt_status cl = rp_close(&f, err);
    return st != JT_OK ? st : cl;
}
