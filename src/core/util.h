/* Private helpers of libjettison: whole-file reading with line iteration, locale-free number
 * parsing, SHA-256, crash-safe file writes and path helpers. */
#ifndef JETTISON_UTIL_H
#define JETTISON_UTIL_H

#include "jettison/core.h"

#include <stdio.h>

/* ---- text files ---- */

/* A file read whole into memory (NUL-terminated). Lines end at \n; \r before it is dropped. */
typedef struct jt_text {
    char *data;
    size_t len;
    char path[512];
    size_t pos; /* iteration cursor */
    int line;   /* 1-based number of the line last returned */
} jt_text;

/* Reads path (at most max_bytes; 0 = 1 GiB). A NUL byte inside makes it JT_ERR_FORMAT. */
jt_status jt_text_read(const char *path, size_t max_bytes, jt_text *out, jt_error *err);
/* Next line (modifies data in place: the newline becomes NUL). NULL at the end. *len optional. */
char *jt_text_next_line(jt_text *t, size_t *len);
void jt_text_free(jt_text *t);

/* strerror's text for errnum, thread-safe (strerror_r into buf). Returns buf. */
const char *jt_errno_text(int errnum, char *buf, size_t size);
/* Use in a format argument: a buffer that lives until the end of the enclosing block. */
#define JT_ERRNO_TEXT(e) jt_errno_text((e), (char[128]){0}, 128)

/* Trims leading and trailing white space in place; returns the new start. */
char *jt_str_trim(char *s);
/* Case-insensitive equality. */
bool jt_str_ieq(const char *a, const char *b);
bool jt_str_ends_with(const char *s, const char *suffix);
/* snprintf into dst; JT_ERR_INPUT when truncated. */
jt_status jt_str_copy(char *dst, size_t size, const char *src, jt_error *err);

/* Splits a CSV line in place at ',' (empty fields kept), trimming spaces and one pair of double
 * quotes around each field. Returns the number of fields, or -1 when there are more than max. */
int jt_csv_split(char *line, char **fields, int max);
/* Index of the field named want (exact match), or -1. */
int jt_csv_column(char *const *names, int n, const char *want);

/* strtod in the C locale whatever LC_NUMERIC says (on this thread only, for the call). */
double jt_strtod_c(const char *s, char **end);
/* Parses a whole token as a finite or non-finite double (C locale, whatever setlocale says).
 * Returns false when the token is not entirely a number. NaN and Inf parse (callers reject). */
bool jt_parse_double(const char *s, double *out);
bool jt_parse_int(const char *s, long *out);
/* v in the fewest significant digits (%.1g ... %.17g) that jt_parse_double reads back as the
 * same double: "1.4", not "1.3999999999999999"; NaN and Inf as %g. Returns buf. */
char *jt_format_exact(double v, char *buf, size_t size);
/* The same digits without an exponent where the value lies in [1e-4, 1e15) in magnitude
 * ("1600", not "1.6e+03"): what a person would write in a case file. */
char *jt_format_exact_plain(double v, char *buf, size_t size);

/* ---- markup ---- */

/* s as XML or HTML text or attribute value: & < > " ' escaped (' as &#39;, which both read),
 * control characters other than tab and newline as spaces (XML 1.0 forbids them). */
void jt_put_markup_text(FILE *fp, const char *s);

/* ---- hashing ---- */
typedef struct jt_sha256 {
    uint32_t h[8];
    uint64_t bytes;
    uint8_t block[64];
    size_t fill;
} jt_sha256;
void jt_sha256_init(jt_sha256 *c);
void jt_sha256_update(jt_sha256 *c, const void *data, size_t len);
void jt_sha256_final(jt_sha256 *c, uint8_t digest[32]);
/* lower-case hex of the SHA-256 of len bytes */
void jt_sha256_hex(const void *data, size_t len, char hex[65]);
jt_status jt_sha256_file(const char *path, char hex[65], jt_error *err);

/* ---- crash-safe writes ---- */

/* Writes to "<path>.tmp.XXXXXX" beside path; commit fsyncs, closes and renames over path, then
 * fsyncs the folder; abort closes and removes the temporary file. Always call one of the two. */
typedef struct jt_atomic_file {
    FILE *fp;
    char path[512];
    char tmp_path[560];
} jt_atomic_file;
jt_status jt_atomic_open(jt_atomic_file *f, const char *path, jt_error *err);
jt_status jt_atomic_commit(jt_atomic_file *f, jt_error *err);
void jt_atomic_abort(jt_atomic_file *f);
/* For writers that need a file name rather than a FILE (HDF5): makes a unique temporary name
 * beside path, and renames it over path (with the fsyncs) when done. */
jt_status jt_atomic_temp_name(const char *path, char *tmp, size_t size, jt_error *err);
jt_status jt_atomic_rename(const char *tmp, const char *path, jt_error *err);

/* ---- paths ---- */
/* Folder of path ("." when none) into dir. */
void jt_path_dirname(const char *path, char *dir, size_t size);
/* base + "/" + rel unless rel is absolute. JT_ERR_INPUT when too long. */
jt_status jt_path_join(const char *base, const char *rel, char *out, size_t size, jt_error *err);
bool jt_path_is_dir(const char *path);
/* Whether path, resolved (symbolic links too) into real, lies outside dir (itself resolved):
 * an absolute path elsewhere, a "..", a link out. False when path does not exist. */
bool jt_path_outside(const char *dir, const char *path, char *real, size_t size);
/* snprintf for paths built from other paths; false when the result did not fit (out is then
 * truncated and must not be used). */
bool jt_pathf(char *out, size_t size, const char *fmt, ...) JT_PRINTF(3, 4);
bool jt_path_is_file(const char *path);

/* ---- memory ---- */
/* n doubles, zeroed, on a 64-byte boundary; release with free(). Matrices handed to LAPACK/BLAS
 * come from here: optimised BLAS kernels may take different code paths (and round differently)
 * depending on an array's alignment, and malloc's alignment varies from run to run. */
double *jt_alloc_doubles(size_t n);
/* Grows *ptr (of *cap elements of elem bytes) to hold at least need; JT_ERR_NOMEM on failure. */
jt_status jt_grow(void **ptr, int *cap, int need, size_t elem, jt_error *err);

#endif
