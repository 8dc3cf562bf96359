/* Private helpers: text files, number parsing, paths, growth of arrays.
 *
 * Number parsing is independent of the locale: the token's characters are checked first, and
 * strtod runs in the C locale on the calling thread only (uselocale), so a program that sets a
 * comma-decimal LC_NUMERIC still reads "2.5" as 2.5, and no other thread is affected. */
#define _XOPEN_SOURCE 700 /* realpath */
#include "core/util.h"
#include "jettison/units.h"

#include <ctype.h>
#include <errno.h>
#include <locale.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

jt_status jt_text_read(const char *path, size_t max_bytes, jt_text *out, jt_error *err)
{
    memset(out, 0, sizeof *out);
    snprintf(out->path, sizeof out->path, "%s", path);
    if (max_bytes == 0) {
        max_bytes = (size_t)1 << 30;
    }
    if (jt_path_is_dir(path)) {
        return jt_fail(err, JT_ERR_IO, path, 0, "", "is a folder, expected a file");
    }
    FILE *fp = fopen(path, "rb");
    if (fp == NULL) {
        return jt_fail(err, JT_ERR_IO, path, 0, "", "cannot open: %s", JT_ERRNO_TEXT(errno));
    }
    size_t cap = 65536, len = 0;
    char *buf = malloc(cap);
    jt_status st = JT_OK;
    while (buf != NULL) {
        if (len + 1 >= cap) {
            if (cap >= max_bytes + 1) {
                st = jt_fail(err, JT_ERR_INPUT, path, 0, "", "file larger than %zu bytes",
                             max_bytes);
                break;
            }
            char *grown = realloc(buf, cap * 2);
            if (grown == NULL) {
                break;
            }
            buf = grown;
            cap *= 2;
        }
        /* cppcheck-suppress nullPointerArithmeticRedundantCheck ; the loop runs while buf != NULL */
        size_t got = fread(buf + len, 1, cap - 1 - len, fp);
        len += got;
        if (got == 0) {
            if (ferror(fp)) {
                st = jt_fail(err, JT_ERR_IO, path, 0, "", "read error");
            }
            break;
        }
    }
    fclose(fp);
    if (buf == NULL) {
        return jt_fail(err, JT_ERR_NOMEM, path, 0, "", "out of memory reading the file");
    }
    if (st == JT_OK && memchr(buf, '\0', len) != NULL) {
        st = jt_fail(err, JT_ERR_FORMAT, path, 0, "", "contains NUL bytes: not a text file");
    }
    if (st != JT_OK) {
        free(buf);
        return st;
    }
    buf[len] = '\0';
    out->data = buf;
    out->len = len;
    return JT_OK;
}

char *jt_text_next_line(jt_text *t, size_t *len)
{
    if (t->data == NULL || t->pos >= t->len) {
        return NULL;
    }
    char *start = t->data + t->pos;
    char *nl = memchr(start, '\n', t->len - t->pos);
    size_t n = nl != NULL ? (size_t)(nl - start) : t->len - t->pos;
    t->pos += n + (nl != NULL ? 1 : 0);
    if (nl != NULL) {
        *nl = '\0';
    }
    if (n > 0 && start[n - 1] == '\r') {
        start[--n] = '\0';
    }
    t->line++;
    if (len != NULL) {
        *len = n;
    }
    return start;
}

void jt_text_free(jt_text *t)
{
    if (t != NULL) {
        free(t->data);
        t->data = NULL;
        t->len = 0;
    }
}

const char *jt_errno_text(int errnum, char *buf, size_t size)
{
    /* the XSI strerror_r (returns int) is what _POSIX_C_SOURCE 200809L declares */
    if (strerror_r(errnum, buf, size) != 0) {
        snprintf(buf, size, "error %d", errnum);
    }
    return buf;
}

char *jt_str_trim(char *s)
{
    while (*s != '\0' && isspace((unsigned char)*s)) {
        s++;
    }
    size_t n = strlen(s);
    while (n > 0 && isspace((unsigned char)s[n - 1])) {
        s[--n] = '\0';
    }
    return s;
}

bool jt_str_ieq(const char *a, const char *b)
{
    for (; *a != '\0' && *b != '\0'; a++, b++) {
        if (tolower((unsigned char)*a) != tolower((unsigned char)*b)) {
            return false;
        }
    }
    return *a == *b;
}

bool jt_str_ends_with(const char *s, const char *suffix)
{
    size_t n = strlen(s), m = strlen(suffix);
    return n >= m && strcmp(s + n - m, suffix) == 0;
}

jt_status jt_str_copy(char *dst, size_t size, const char *src, jt_error *err)
{
    int n = snprintf(dst, size, "%s", src);
    if (n < 0 || (size_t)n >= size) {
        return jt_fail(err, JT_ERR_INPUT, "", 0, "", "text longer than %zu characters: '%.40s...'",
                       size - 1, src);
    }
    return JT_OK;
}

int jt_csv_split(char *s, char **f, int max)
{
    int n = 0;
    for (;;) {
        if (n >= max) {
            return -1;
        }
        char *comma = strchr(s, ',');
        if (comma != NULL) {
            *comma = '\0';
        }
        char *v = jt_str_trim(s);
        size_t len = strlen(v);
        if (len >= 2 && v[0] == '"' && v[len - 1] == '"') {
            v[len - 1] = '\0';
            v = jt_str_trim(v + 1);
        }
        f[n++] = v;
        if (comma == NULL) {
            return n;
        }
        s = comma + 1;
    }
}

int jt_csv_column(char *const *names, int n, const char *want)
{
    for (int i = 0; i < n; i++) {
        if (strcmp(names[i], want) == 0) {
            return i;
        }
    }
    return -1;
}

/* A token strtod would accept in the C locale: sign, digits, one '.', exponent; or inf/nan. */
static bool looks_numeric(const char *s)
{
    const char *p = s;
    if (*p == '+' || *p == '-') {
        p++;
    }
    if (jt_str_ieq(p, "nan") || jt_str_ieq(p, "inf") || jt_str_ieq(p, "infinity")) {
        return true;
    }
    bool digits = false;
    while (isdigit((unsigned char)*p)) {
        p++;
        digits = true;
    }
    if (*p == '.') {
        p++;
        while (isdigit((unsigned char)*p)) {
            p++;
            digits = true;
        }
    }
    if (!digits) {
        return false;
    }
    if (*p == 'e' || *p == 'E') {
        p++;
        if (*p == '+' || *p == '-') {
            p++;
        }
        if (!isdigit((unsigned char)*p)) {
            return false;
        }
        while (isdigit((unsigned char)*p)) {
            p++;
        }
    }
    return *p == '\0';
}

bool jt_parse_number(const char *text, double *out)
{
    return jt_parse_double(text, out);
}

double jt_strtod_c(const char *s, char **end)
{
    /* glibc hands back its static C locale for "C" with LC_ALL_MASK: no allocation */
    locale_t c = newlocale(LC_ALL_MASK, "C", (locale_t)0);
    locale_t prev = c != (locale_t)0 ? uselocale(c) : (locale_t)0;
    double v = strtod(s, end);
    if (c != (locale_t)0) {
        uselocale(prev);
        freelocale(c);
    }
    return v;
}

bool jt_parse_double(const char *s, double *out)
{
    if (s == NULL || !looks_numeric(s)) {
        return false;
    }
    char *end = NULL;
    errno = 0;
    double v = jt_strtod_c(s, &end);
    if (end == s || *end != '\0') {
        return false;
    }
    *out = v; /* ERANGE underflow gives a denormal or 0, overflow inf: callers check isfinite */
    return true;
}

char *jt_format_exact(double v, char *buf, size_t size)
{
    if (size == 0) {
        return buf;
    }
    if (!isfinite(v)) {
        snprintf(buf, size, "%g", v);
        return buf;
    }
    for (int digits = 1; digits <= 17; digits++) {
        double back = 0;
        snprintf(buf, size, "%.*g", digits, v);
        /* finite: equal values are the same double once the sign of a zero agrees */
        if (jt_parse_double(buf, &back) && back == v && signbit(back) == signbit(v)) {
            break; /* 17 digits always read back: the loop ends with them at the latest */
        }
    }
    return buf;
}

char *jt_format_exact_plain(double v, char *buf, size_t size)
{
    jt_format_exact(v, buf, size);
    const char *e = strchr(buf, 'e');
    if (e == NULL || !(fabs(v) >= 1e-4 && fabs(v) < 1e15)) {
        return buf;
    }
    int exponent = atoi(e + 1), digits = 0;
    for (const char *p = buf; p < e; p++) {
        digits += *p >= '0' && *p <= '9';
    }
    int decimals = digits - 1 - exponent;
    char plain[64];
    double back = 0;
    snprintf(plain, sizeof plain, "%.*f", decimals > 0 ? decimals : 0, v);
    if (jt_parse_double(plain, &back) && back == v && strlen(plain) < size) {
        memcpy(buf, plain, strlen(plain) + 1);
    }
    return buf;
}

bool jt_parse_int(const char *s, long *out)
{
    if (s == NULL || *s == '\0') {
        return false;
    }
    char *end = NULL;
    errno = 0;
    long v = strtol(s, &end, 10);
    if (errno != 0 || *end != '\0' || end == s) {
        return false;
    }
    *out = v;
    return true;
}

void jt_path_dirname(const char *path, char *dir, size_t size)
{
    const char *slash = strrchr(path, '/');
    if (slash == NULL) {
        snprintf(dir, size, ".");
    } else if (slash == path) {
        snprintf(dir, size, "/");
    } else {
        snprintf(dir, size, "%.*s", (int)(slash - path), path);
    }
}

jt_status jt_path_join(const char *base, const char *rel, char *out, size_t size, jt_error *err)
{
    int n;
    if (rel[0] == '/' || base == NULL || base[0] == '\0' || strcmp(base, ".") == 0) {
        n = snprintf(out, size, "%s", rel);
    } else {
        n = snprintf(out, size, "%s/%s", base, rel);
    }
    if (n < 0 || (size_t)n >= size) {
        return jt_fail(err, JT_ERR_INPUT, rel, 0, "", "path longer than %zu characters",
                       size - 1);
    }
    return JT_OK;
}

bool jt_path_is_dir(const char *path)
{
    struct stat st;
    return stat(path, &st) == 0 && S_ISDIR(st.st_mode);
}

bool jt_path_is_file(const char *path)
{
    struct stat st;
    return stat(path, &st) == 0 && S_ISREG(st.st_mode);
}

bool jt_path_outside(const char *dir, const char *path, char *real, size_t size)
{
    char r[4096];
    size_t n = strlen(dir);
    if (dir[0] == '\0' || realpath(path, r) == NULL) {
        return false; /* no folder to be in, or nothing there: nothing is followed */
    }
    snprintf(real, size, "%s", r);
    return strncmp(r, dir, n) != 0 || (r[n] != '/' && strcmp(dir, "/") != 0);
}

double *jt_alloc_doubles(size_t n)
{
    size_t bytes = (n > 0 ? n : 1) * sizeof(double);
    bytes = (bytes + 63) / 64 * 64;
    double *p = aligned_alloc(64, bytes);
    if (p != NULL) {
        memset(p, 0, bytes);
    }
    return p;
}

jt_status jt_grow(void **ptr, int *cap, int need, size_t elem, jt_error *err)
{
    if (need <= *cap) {
        return JT_OK;
    }
    int n = *cap > 0 ? *cap : 16;
    while (n < need) {
        if (n > (1 << 28)) {
            return jt_fail(err, JT_ERR_NOMEM, "", 0, "", "too many elements (%d)", need);
        }
        n *= 2;
    }
    void *p = realloc(*ptr, (size_t)n * elem);
    if (p == NULL) {
        return jt_fail(err, JT_ERR_NOMEM, "", 0, "", "out of memory growing to %d elements", n);
    }
    *ptr = p;
    *cap = n;
    return JT_OK;
}

bool jt_pathf(char *out, size_t size, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    int n = vsnprintf(out, size, fmt, ap);
    va_end(ap);
    return n >= 0 && (size_t)n < size;
}

void jt_put_markup_text(FILE *fp, const char *s)
{
    for (; *s != '\0'; s++) {
        switch (*s) {
        case '&': fputs("&amp;", fp); break;
        case '<': fputs("&lt;", fp); break;
        case '>': fputs("&gt;", fp); break;
        case '"': fputs("&quot;", fp); break;
        case '\'': fputs("&#39;", fp); break;
        default:
            fputc((unsigned char)*s < 0x20 && *s != '\t' && *s != '\n' ? ' ' : *s, fp);
        }
    }
}
