/* The report's small writers: files in the folder being written, HTML text, numbers, and the
 * glTF files as scripts (a page opened from disk may run a script but may not read a file). */
#define _POSIX_C_SOURCE 200809L
#include "output/report_impl.h"

#include "core/util.h"

#include <errno.h>
#include <math.h>
#include <string.h>
#include <sys/stat.h>

static jt_status io_fail(jt_error *err, const char *path, const char *what)
{
    char buf[128];
    return jt_fail(err, JT_ERR_IO, path, 0, "", "%s: %s", what,
                   jt_errno_text(errno, buf, sizeof buf));
}

jt_status rp_open(rp_file *f, const rp_ctx *c, const char *rel, jt_error *err)
{
    f->fp = NULL;
    if (!jt_pathf(f->path, sizeof f->path, "%s/%s", c->tmp, rel)) {
        return jt_fail(err, JT_ERR_USAGE, c->tmp, 0, "", "report path too long");
    }
    f->fp = fopen(f->path, "wb");
    return f->fp != NULL ? JT_OK : io_fail(err, f->path, "cannot write");
}

jt_status rp_close(rp_file *f, jt_error *err)
{
    if (f->fp == NULL) {
        return JT_OK;
    }
    bool bad = ferror(f->fp) != 0;
    bad = fclose(f->fp) != 0 || bad;
    f->fp = NULL;
    return bad ? io_fail(err, f->path, "cannot write") : JT_OK;
}

jt_status rp_mkdir(const rp_ctx *c, const char *rel, jt_error *err)
{
    char path[4096];
    if (!jt_pathf(path, sizeof path, "%s/%s", c->tmp, rel)) {
        return jt_fail(err, JT_ERR_USAGE, c->tmp, 0, "", "report path too long");
    }
    return mkdir(path, 0777) == 0 ? JT_OK : io_fail(err, path, "cannot make the folder");
}

jt_status rp_copy(const rp_ctx *c, const char *src, const char *rel, jt_error *err)
{
    FILE *in = fopen(src, "rb");
    if (in == NULL) {
        return io_fail(err, src, "cannot read");
    }
    rp_file f;
    jt_status st = rp_open(&f, c, rel, err);
    char buf[65536];
    size_t n;
    while (st == JT_OK && (n = fread(buf, 1, sizeof buf, in)) > 0) {
        (void)fwrite(buf, 1, n, f.fp);
    }
    if (st == JT_OK && ferror(in)) {
        st = io_fail(err, src, "cannot read");
    }
    fclose(in);
    jt_status cl = rp_close(&f, err);
    return st != JT_OK ? st : cl;
}

static void base64_block(FILE *fp, const unsigned char *b, size_t n)
{
    static const char A[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    for (size_t i = 0; i < n; i += 3) {
        unsigned v = (unsigned)b[i] << 16;
        v |= i + 1 < n ? (unsigned)b[i + 1] << 8 : 0u;
        v |= i + 2 < n ? (unsigned)b[i + 2] : 0u;
        char q[4] = {A[(v >> 18) & 63], A[(v >> 12) & 63], i + 1 < n ? A[(v >> 6) & 63] : '=',
                     i + 2 < n ? A[v & 63] : '='};
        fwrite(q, 1, 4, fp);
    }
}

jt_status rp_glb_script(const rp_ctx *c, const char *src, const char *key, const char *rel,
                        jt_error *err)
{
    FILE *in = fopen(src, "rb");
    if (in == NULL) {
        return io_fail(err, src, "cannot read");
    }
    rp_file f;
    jt_status st = rp_open(&f, c, rel, err);
    if (st == JT_OK) {
        fprintf(f.fp, "(window.JT_GLB = window.JT_GLB || {})[\"%s\"] = \"", key);
        unsigned char buf[3 * 16384]; /* a multiple of 3: no padding inside the text */
        size_t n;
        while ((n = fread(buf, 1, sizeof buf, in)) > 0) {
            base64_block(f.fp, buf, n);
        }
        st = ferror(in) ? io_fail(err, src, "cannot read") : JT_OK;
        fputs("\";\n", f.fp);
    }
    fclose(in);
    jt_status cl = rp_close(&f, err);
    return st != JT_OK ? st : cl;
}

void rp_head(FILE *fp, const char *title, const char *root)
{
    fputs("<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n", fp);
    fputs("<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n<title>", fp);
    jt_put_markup_text(fp, title);
    fprintf(fp, "</title>\n<link rel=\"stylesheet\" href=\"%sassets/report.css\">\n", root);
    fputs("</head>\n<body>\n", fp);
}

void rp_foot(FILE *fp)
{
    fprintf(fp, "<footer>Written by jettison %s (commit %s).</footer>\n</body>\n</html>\n",
            jt_version(), jt_version_commit());
}

const char *rp_num(double v, int decimals, char *buf, size_t size)
{
    if (!isfinite(v)) {
        snprintf(buf, size, "%s", "\xe2\x80\x94"); /* an em dash: no such figure */
    } else {
        snprintf(buf, size, "%.*f", decimals, v);
        if (buf[0] == '-' && strspn(buf + 1, "0.") == strlen(buf + 1)) {
            memmove(buf, buf + 1, strlen(buf)); /* "-0.000" rounds a tiny negative: no sign */
        }
    }
    return buf;
}

void rp_cell_num(FILE *fp, double v, int decimals)
{
    char b[64];
    if (isfinite(v)) {
        fprintf(fp, "<td class=\"n\" data-v=\"%.17g\">%s</td>", v,
                rp_num(v, decimals, b, sizeof b));
    } else {
        fprintf(fp, "<td class=\"n\">%s</td>", rp_num(v, decimals, b, sizeof b));
    }
}

const char *rp_verdict_class(jt_verdict v)
{
    return v == JT_VERDICT_HANG_UP ? "hang-up" : jt_verdict_name(v);
}

void rp_safe_name(const char *s, char *out, size_t size)
{
    size_t k = 0;
    for (; *s != '\0' && k + 1 < size; s++) {
        char ch = *s;
        bool ok = (ch >= 'a' && ch <= 'z') || (ch >= 'A' && ch <= 'Z') ||
                  (ch >= '0' && ch <= '9') || ch == '-' || ch == '_' || ch == '.';
        out[k++] = ok ? ch : '_';
    }
    out[k] = '\0';
}
