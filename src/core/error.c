/* Status names and located error messages.
 *
 * Errors are plain structs filled by the function that fails; callers that know more (the file,
 * the line) add it with jt_error_locate, so the low level says what is wrong and the high level
 * says where (Redis's config loader does the same). */
#include "jettison/core.h"
#include "jt_version.h"

#include <stdarg.h>
#include <stdio.h>
#include <string.h>

static const char *const status_names[] = {
#define JT_STATUS_NAME(name, text) text,
    JT_STATUS_LIST(JT_STATUS_NAME)
#undef JT_STATUS_NAME
};
_Static_assert(sizeof status_names / sizeof status_names[0] == JT_STATUS_COUNT,
               "one name per status");

const char *jt_status_name(jt_status st)
{
    if ((int)st < 0 || st >= JT_STATUS_COUNT) {
        return "unknown status";
    }
    return status_names[st];
}

static void copy_string(char *dst, size_t size, const char *src)
{
    if (src == NULL) {
        src = "";
    }
    snprintf(dst, size, "%s", src);
}

jt_status jt_fail_at(jt_error *err, const char *origin, jt_status st, const char *path, int line,
                     int column, const char *field, const char *fmt, ...)
{
    if (err == NULL) {
        return st;
    }
    err->status = st;
    err->origin = origin;
    err->line = line;
    err->column = column;
    copy_string(err->path, sizeof err->path, path);
    copy_string(err->field, sizeof err->field, field);
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(err->message, sizeof err->message, fmt, ap);
    va_end(ap);
    return st;
}

jt_status jt_error_locate(jt_error *err, const char *path, int line, const char *field)
{
    if (err == NULL) {
        return JT_ERR_INTERNAL;
    }
    if (err->path[0] == '\0' && path != NULL) {
        copy_string(err->path, sizeof err->path, path);
    }
    if (err->line == 0 && line > 0) {
        err->line = line;
    }
    if (err->field[0] == '\0' && field != NULL) {
        copy_string(err->field, sizeof err->field, field);
    }
    return err->status;
}

jt_status jt_error_nest(jt_error *err, const char *path, int line, int column, const char *field)
{
    if (err == NULL) {
        return JT_ERR_INTERNAL;
    }
    if (err->line > 0) {
        return err->status; /* a place inside the named file: that line is the one to fix */
    }
    if (err->path[0] == '\0') {
        err->column = line > 0 ? column : 0; /* err->line is 0: the place is all the entry's */
        return jt_error_locate(err, path, line, field);
    }
    char inner[sizeof err->message];
    (void)jt_error_format(err, inner, sizeof inner);
    snprintf(err->message, sizeof err->message, "%s", inner);
    copy_string(err->path, sizeof err->path, path);
    copy_string(err->field, sizeof err->field, field);
    err->line = line > 0 ? line : 0;
    err->column = line > 0 && column > 0 ? column : 0;
    return err->status;
}

/* Appends to buf (of size bytes, used so far *used), truncating quietly. */
static void append(char *buf, size_t size, size_t *used, const char *fmt, ...) JT_PRINTF(4, 5);
static void append(char *buf, size_t size, size_t *used, const char *fmt, ...)
{
    if (*used + 1 >= size) {
        return;
    }
    va_list ap;
    va_start(ap, fmt);
    int n = vsnprintf(buf + *used, size - *used, fmt, ap);
    va_end(ap);
    if (n > 0) {
        *used = (size_t)n < size - *used ? *used + (size_t)n : size - 1;
    }
}

char *jt_error_format(const jt_error *err, char *buf, size_t size)
{
    if (size == 0) {
        return buf;
    }
    buf[0] = '\0';
    if (err == NULL) {
        return buf;
    }
    size_t used = 0;
    if (err->path[0] != '\0') {
        append(buf, size, &used, "%s:", err->path);
        if (err->line > 0) {
            append(buf, size, &used, "%d:", err->line);
            if (err->column > 0) {
                append(buf, size, &used, "%d:", err->column);
            }
        }
        append(buf, size, &used, " ");
    }
    if (err->field[0] != '\0') {
        append(buf, size, &used, "%s: ", err->field);
    }
    append(buf, size, &used, "%s",
           err->message[0] != '\0' ? err->message : jt_status_name(err->status));
    return buf;
}

void jt_error_clear(jt_error *err)
{
    if (err != NULL) {
        memset(err, 0, sizeof *err);
    }
}

void jt_warn(const jt_sink *sink, const char *path, int line, const char *field, const char *fmt,
             ...)
{
    if (sink == NULL || sink->fn == NULL) {
        return;
    }
    char message[1024];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(message, sizeof message, fmt, ap);
    va_end(ap);
    sink->fn(sink->ctx, path != NULL ? path : "", line, field != NULL ? field : "", message);
}

const char *jt_version(void) { return JT_VERSION_STRING; }

extern const char jt_commit_text[]; /* generated/jt_commit.c */
const char *jt_version_commit(void) { return jt_commit_text; }
