/* The library's one door into HDF5 (private): the lock around HDF5's global state, HDF5's own
 * error text in a jt_error instead of on stderr, deterministic writers of groups, datasets and
 * attributes, and a crash-safe save (a temporary file renamed into place).
 *
 * HDF5's global state. The Debian build of HDF5 is serial, not thread-safe: every call into it
 * is made between jt_h5_enter and jt_h5_leave, which hold h5_lock, the one file-static mutable
 * object in libjettison, protecting the third-party library's global state (two threads saving
 * files would otherwise corrupt it). HDF5 also prints error stacks to stderr by default and the
 * library must never print. The choices were: (a) switch printing off once, for the whole
 * process - but that silences HDF5 for an application that uses it itself; (b) pass a private
 * error stack - HDF5 has no such argument on ordinary calls; (c) save the automatic-printing
 * handler, switch it off, and restore it around every entry, while holding h5_lock. (c) is the
 * least bad: the caller's setting is unchanged whenever control is outside Jettison, and the
 * only party that could observe the switched-off handler is another thread calling HDF5 at the
 * same moment, which the serial library does not allow anyway. HDF5's own message (the innermost
 * error of the stack) goes into jt_error instead.
 *
 * Bytes are deterministic: every group and dataset is created with object time tracking off
 * (H5Pset_obj_track_times), strings are fixed-length in zero-filled buffers. */
#ifndef JETTISON_H5_UTIL_H
#define JETTISON_H5_UTIL_H

#include "jettison/core.h"

#include <hdf5.h>

typedef struct jt_h5_quiet {
    H5E_auto2_t fn;
    void *data;
} jt_h5_quiet;
typedef struct jt_h5_reason_text {
    char text[256];
    char outer[100], inner[100]; /* second entry from the API call down, and the deepest */
} jt_h5_reason_text;
/* One open file and where errors go. */
typedef struct jt_h5f {
    hid_t file;
    const char *path;
    jt_error *err;
    const char *kind; /* what the file should be, for messages ("a polar file"); may be NULL */
} jt_h5f;

void jt_h5_enter(jt_h5_quiet *q);
void jt_h5_leave(const jt_h5_quiet *q);
jt_h5_reason_text jt_h5_reason(void);
jt_status jt_h5_fail(const jt_h5f *f, jt_status st, const char *field, const char *what);
#if defined(__clang_analyzer__) /* it returns st: shown to the analyser (see jt_fail) */
#define jt_h5_fail(f, st, field, what) (jt_h5_fail((f), (st), (field), (what)), (st))
#endif
void jt_h5_close_ids(hid_t a, hid_t b, hid_t c);
hid_t jt_h5_untimed_plist(hid_t cls);
jt_status jt_h5_put_group(const jt_h5f *f, const char *name);
hid_t jt_h5_make_space(int rank, const hsize_t *dims);
hsize_t jt_h5_count_of(int rank, const hsize_t *dims);
jt_status jt_h5_put_data(const jt_h5f *f, const char *name, hid_t ftype, hid_t mtype, int rank,
                         const hsize_t *dims, const void *data);
jt_status jt_h5_put_doubles(const jt_h5f *f, const char *name, int rank, const hsize_t *dims,
                            const double *v);
jt_status jt_h5_put_double(const jt_h5f *f, const char *name, double v);
hid_t jt_h5_string_type(size_t width);
jt_status jt_h5_put_strings(const jt_h5f *f, const char *name, int n, const char *first,
                            size_t stride);
jt_status jt_h5_put_string(const jt_h5f *f, const char *name, const char *s);
jt_status jt_h5_put_attr_n(const jt_h5f *f, const char *obj, const char *name, hid_t ftype,
                           hid_t mtype, int n, const void *v);
jt_status jt_h5_put_attr(const jt_h5f *f, const char *obj, const char *name, hid_t ftype,
                         hid_t mtype, const void *v);
jt_status jt_h5_put_attr_str(const jt_h5f *f, const char *obj, const char *name, const char *s);
jt_status jt_h5_put_attr_strings(const jt_h5f *f, const char *obj, const char *name, int n,
                                 const char *const *v);
jt_status jt_h5_put_attr_double(const jt_h5f *f, const char *obj, const char *name, double v);
jt_status jt_h5_put_attr_int(const jt_h5f *f, const char *obj, const char *name, int v);

/* Writes a file crash-safely: a temporary name beside path, write(f, ctx) holding the lock,
 * close, rename over path; on failure the temporary file is removed. */
/* Reading (between jt_h5_enter and jt_h5_leave). jt_h5_need fails unless every group on the
 * way to name, and name, exist; the getters check the dataset's shape is exactly rank x dims
 * and, for doubles, that every value is finite. */
jt_status jt_h5_need(const jt_h5f *f, const char *name, const char *what);
jt_status jt_h5_open_shaped(const jt_h5f *f, const char *name, int rank, const hsize_t *dims,
                            hid_t *out);
jt_status jt_h5_get_data(const jt_h5f *f, const char *name, hid_t mtype, int rank,
                         const hsize_t *dims, void *out);
jt_status jt_h5_get_doubles(const jt_h5f *f, const char *name, int rank, const hsize_t *dims,
                            double *out);
jt_status jt_h5_get_double(const jt_h5f *f, const char *name, double *out);
/* The length of the 1-d dataset name (at most 1e8). */
jt_status jt_h5_length(const jt_h5f *f, const char *name, int *n);

/* Opens path read-only under the lock and calls read: missing, unreadable, not HDF5 or damaged
 * files fail naming path and kind ("a polar file"). */
typedef jt_status (*jt_h5_reader)(const jt_h5f *f, void *ctx);
jt_status jt_h5_load(const char *path, const char *kind, jt_h5_reader read, void *ctx,
                     jt_error *err);

typedef jt_status (*jt_h5_writer)(const jt_h5f *f, const void *ctx);
jt_status jt_h5_save(const char *path, jt_h5_writer write, const void *ctx, jt_error *err);

#endif
