/* HDF5 helpers shared by every HDF5 file Jettison writes or reads (see h5_util.h). */
#define _POSIX_C_SOURCE 200809L
#include "core/h5_util.h"

#include "core/util.h"

#include <errno.h>
#include <math.h>
#include <pthread.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

/* Protects HDF5's global state (see the note above); never held outside this file's calls. */
static pthread_mutex_t h5_lock = PTHREAD_MUTEX_INITIALIZER;

void jt_h5_enter(jt_h5_quiet *q)
{
    pthread_mutex_lock(&h5_lock);
    q->fn = NULL;
    q->data = NULL;
    (void)H5Eget_auto2(H5E_DEFAULT, &q->fn, &q->data);
    (void)H5Eset_auto2(H5E_DEFAULT, NULL, NULL);
}

void jt_h5_leave(const jt_h5_quiet *q)
{
    (void)H5Eset_auto2(H5E_DEFAULT, q->fn, q->data);
    pthread_mutex_unlock(&h5_lock);
}

static herr_t take_messages(unsigned n, const H5E_error2_t *e, void *ctx)
{
    jt_h5_reason_text *r = ctx;
    if (e != NULL && e->desc != NULL) {
        if (n <= 1) {
            snprintf(r->outer, sizeof r->outer, "%s", e->desc);
        }
        snprintf(r->inner, sizeof r->inner, "%s", e->desc);
    }
    return 0;
}

/* HDF5's own account of the last failure, "what failed (deepest cause)", or "" (call right
 * after the failing call: any further HDF5 call clears the stack). */
jt_h5_reason_text jt_h5_reason(void)
{
    jt_h5_reason_text r = {"", "", ""};
    (void)H5Ewalk2(H5E_DEFAULT, H5E_WALK_DOWNWARD, take_messages, &r);
    (void)H5Eclear2(H5E_DEFAULT);
    if (strcmp(r.outer, r.inner) == 0 || r.inner[0] == '\0') {
        snprintf(r.text, sizeof r.text, "%s", r.outer);
    } else {
        snprintf(r.text, sizeof r.text, "%s (%s)", r.outer, r.inner);
    }
    return r;
}

/* the name in parentheses: h5_util.h shows the analyser a macro of the same name */
jt_status(jt_h5_fail)(const jt_h5f *f, jt_status st, const char *field, const char *what)
{
    jt_h5_reason_text r = jt_h5_reason();
    return jt_fail(f->err, st, f->path, 0, field, "%s%s%s", what, r.text[0] ? ": HDF5 says " : "",
                   r.text);
}

void jt_h5_close_ids(hid_t a, hid_t b, hid_t c)
{
    hid_t ids[3] = {a, b, c};
    for (int i = 0; i < 3; i++) {
        if (ids[i] >= 0) {
            (void)H5Idec_ref(ids[i]);
        }
    }
}

/* ==== writing ============================================================================ */

hid_t jt_h5_untimed_plist(hid_t cls)
{
    hid_t pl = H5Pcreate(cls);
    if (pl >= 0 && H5Pset_obj_track_times(pl, 0) < 0) {
        (void)H5Pclose(pl);
        return -1;
    }
    return pl;
}

jt_status jt_h5_put_group(const jt_h5f *f, const char *name)
{
    hid_t gcpl = jt_h5_untimed_plist(H5P_GROUP_CREATE);
    hid_t g = gcpl < 0 ? -1 : H5Gcreate2(f->file, name, H5P_DEFAULT, gcpl, H5P_DEFAULT);
    jt_status st = g < 0 ? jt_h5_fail(f, JT_ERR_IO, name, "cannot create the group") : JT_OK;
    jt_h5_close_ids(g, gcpl, -1);
    return st;
}

hid_t jt_h5_make_space(int rank, const hsize_t *dims)
{
    return rank == 0 ? H5Screate(H5S_SCALAR) : H5Screate_simple(rank, dims, NULL);
}

hsize_t jt_h5_count_of(int rank, const hsize_t *dims)
{
    hsize_t n = 1;
    for (int i = 0; i < rank; i++) {
        n *= dims[i];
    }
    return n;
}

jt_status jt_h5_put_data(const jt_h5f *f, const char *name, hid_t ftype, hid_t mtype, int rank,
                         const hsize_t *dims, const void *data)
{
    hid_t space = jt_h5_make_space(rank, dims);
    hid_t dcpl = jt_h5_untimed_plist(H5P_DATASET_CREATE);
    hid_t d = (space < 0 || dcpl < 0)
                  ? -1
                  : H5Dcreate2(f->file, name, ftype, space, H5P_DEFAULT, dcpl, H5P_DEFAULT);
    bool ok = d >= 0 && (jt_h5_count_of(rank, dims) == 0 ||
                         H5Dwrite(d, mtype, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) >= 0);
    jt_status st = ok ? JT_OK : jt_h5_fail(f, JT_ERR_IO, name, "cannot write the dataset");
    jt_h5_close_ids(d, dcpl, space);
    return st;
}

jt_status jt_h5_put_doubles(const jt_h5f *f, const char *name, int rank, const hsize_t *dims,
                            const double *v)
{
    return jt_h5_put_data(f, name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, rank, dims, v);
}

jt_status jt_h5_put_double(const jt_h5f *f, const char *name, double v)
{
    return jt_h5_put_doubles(f, name, 0, NULL, &v);
}

/* A fixed-length, NUL-terminated UTF-8 string type of width bytes. */
hid_t jt_h5_string_type(size_t width)
{
    hid_t t = H5Tcopy(H5T_C_S1);
    if (t >= 0 && (H5Tset_size(t, width) < 0 || H5Tset_strpad(t, H5T_STR_NULLTERM) < 0 ||
                   H5Tset_cset(t, H5T_CSET_UTF8) < 0)) {
        (void)H5Tclose(t);
        return -1;
    }
    return t;
}

/* n strings at first, first + stride, ... as one [n] dataset (n = -1: a scalar) */
jt_status jt_h5_put_strings(const jt_h5f *f, const char *name, int n, const char *first,
                            size_t stride)
{
    int count = n < 0 ? 1 : n;
    size_t width = 1;
    for (int i = 0; i < count; i++) {
        size_t len = strlen(first + (size_t)i * stride) + 1;
        width = len > width ? len : width;
    }
    char *buf = calloc((size_t)count * width + 1, 1); /* zero-filled: deterministic padding */
    if (buf == NULL) {
        return jt_fail(f->err, JT_ERR_NOMEM, f->path, 0, name, "out of memory");
    }
    for (int i = 0; i < count; i++) {
        memcpy(buf + (size_t)i * width, first + (size_t)i * stride,
               strlen(first + (size_t)i * stride));
    }
    hid_t t = jt_h5_string_type(width);
    hsize_t dims[1] = {(hsize_t)count};
    jt_status st = t < 0 ? jt_h5_fail(f, JT_ERR_IO, name, "cannot make a string type")
                         : jt_h5_put_data(f, name, t, t, n < 0 ? 0 : 1, dims, buf);
    jt_h5_close_ids(t, -1, -1);
    free(buf);
    return st;
}

jt_status jt_h5_put_string(const jt_h5f *f, const char *name, const char *s)
{
    return jt_h5_put_strings(f, name, -1, s != NULL ? s : "", 0);
}

/* An attribute of n values (n = -1: a scalar). */
jt_status jt_h5_put_attr_n(const jt_h5f *f, const char *obj, const char *name, hid_t ftype,
                           hid_t mtype, int n, const void *v)
{
    hsize_t dims[1] = {(hsize_t)(n < 0 ? 1 : n)};
    hid_t space = jt_h5_make_space(n < 0 ? 0 : 1, dims);
    hid_t a = space < 0 ? -1
                        : H5Acreate_by_name(f->file, obj, name, ftype, space, H5P_DEFAULT,
                                            H5P_DEFAULT, H5P_DEFAULT);
    bool ok = a >= 0 && H5Awrite(a, mtype, v) >= 0;
    char field[160];
    snprintf(field, sizeof field, "%s@%s", obj, name);
    jt_status st = ok ? JT_OK : jt_h5_fail(f, JT_ERR_IO, field, "cannot write the attribute");
    jt_h5_close_ids(a, space, -1);
    return st;
}

jt_status jt_h5_put_attr(const jt_h5f *f, const char *obj, const char *name, hid_t ftype,
                         hid_t mtype, const void *v)
{
    return jt_h5_put_attr_n(f, obj, name, ftype, mtype, -1, v);
}

jt_status jt_h5_put_attr_str(const jt_h5f *f, const char *obj, const char *name, const char *s)
{
    hid_t t = jt_h5_string_type(strlen(s) + 1);
    if (t < 0) {
        return jt_h5_fail(f, JT_ERR_IO, obj, "cannot make a string type");
    }
    jt_status st = jt_h5_put_attr(f, obj, name, t, t, s);
    jt_h5_close_ids(t, -1, -1);
    return st;
}

/* The n strings as one [n] string attribute, each in a zero-filled slot of the longest's width. */
jt_status jt_h5_put_attr_strings(const jt_h5f *f, const char *obj, const char *name, int n,
                                 const char *const *v)
{
    size_t width = 1;
    for (int i = 0; i < n; i++) {
        width = strlen(v[i]) + 1 > width ? strlen(v[i]) + 1 : width;
    }
    char *buf = calloc((size_t)n * width + 1, 1);
    hid_t t = buf != NULL ? jt_h5_string_type(width) : -1;
    for (int i = 0; t >= 0 && i < n; i++) {
        memcpy(buf + (size_t)i * width, v[i], strlen(v[i]));
    }
    jt_status st = t < 0 ? jt_h5_fail(f, JT_ERR_IO, obj, "cannot make a string type")
                         : jt_h5_put_attr_n(f, obj, name, t, t, n, buf);
    jt_h5_close_ids(t, -1, -1);
    free(buf);
    return st;
}

jt_status jt_h5_put_attr_double(const jt_h5f *f, const char *obj, const char *name, double v)
{
    return jt_h5_put_attr(f, obj, name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, &v);
}

jt_status jt_h5_put_attr_int(const jt_h5f *f, const char *obj, const char *name, int v)
{
    return jt_h5_put_attr(f, obj, name, H5T_STD_I32LE, H5T_NATIVE_INT, &v);
}

/* Builds the file in memory (HDF5's core driver, no backing store) and hands its image back
 * (malloc'd). HDF5 itself never writes to disk: a write that fails there (disk full, a file
 * size limit) left HDF5 1.10 with a half-closed file that crashed the program at exit. Called
 * holding h5_lock. */
static jt_status write_image(const char *path, jt_h5_writer write, const void *ctx, void **image,
                             size_t *size, jt_error *err)
{
    jt_h5f f = {-1, path, err, NULL};
    *image = NULL;
    *size = 0;
    hid_t fapl = H5Pcreate(H5P_FILE_ACCESS);
    if (fapl < 0 || H5Pset_fclose_degree(fapl, H5F_CLOSE_STRONG) < 0 ||
        H5Pset_fapl_core(fapl, (size_t)1 << 20, 0) < 0) {
        jt_h5_close_ids(fapl, -1, -1);
        return jt_h5_fail(&f, JT_ERR_INTERNAL, "", "cannot set up HDF5 file access");
    }
    f.file = H5Fcreate(path, H5F_ACC_TRUNC, H5P_DEFAULT, fapl);
    jt_status st = f.file < 0 ? jt_h5_fail(&f, JT_ERR_IO, "", "cannot create the HDF5 file")
                              : JT_OK;
    (void)H5Pclose(fapl);
    if (st != JT_OK) {
        return st;
    }
    st = write(&f, ctx);
    if (st == JT_OK && H5Fflush(f.file, H5F_SCOPE_GLOBAL) < 0) {
        st = jt_h5_fail(&f, JT_ERR_INTERNAL, "", "cannot flush the HDF5 file");
    }
    ssize_t n = st == JT_OK ? H5Fget_file_image(f.file, NULL, 0) : -1;
    if (st == JT_OK && n > 0 && (*image = malloc((size_t)n)) == NULL) {
        st = jt_fail(err, JT_ERR_NOMEM, path, 0, "", "no memory for the HDF5 file (%zd bytes)", n);
    } else if (st == JT_OK && (n <= 0 || H5Fget_file_image(f.file, *image, (size_t)n) != n)) {
        st = jt_h5_fail(&f, JT_ERR_INTERNAL, "", "cannot take the HDF5 file's image");
    }
    *size = n > 0 ? (size_t)n : 0;
    if (H5Fclose(f.file) < 0 && st == JT_OK) {
        st = jt_h5_fail(&f, JT_ERR_INTERNAL, "", "cannot finish the HDF5 file");
    }
    if (st != JT_OK) {
        free(*image);
        *image = NULL;
    }
    return st;
}

jt_status jt_h5_save(const char *path, jt_h5_writer write, const void *ctx, jt_error *err)
{
    void *image = NULL;
    size_t size = 0;
    jt_h5_quiet q;
    jt_h5_enter(&q);
    jt_status st = write_image(path, write, ctx, &image, &size, err);
    jt_h5_leave(&q);
    if (st != JT_OK) {
        return st;
    }
    /* the image goes to disk as any result does: temporary file, fsync, rename */
    jt_atomic_file af;
    st = jt_atomic_open(&af, path, err);
    if (st == JT_OK) {
        (void)fwrite(image, 1, size, af.fp); /* a short write stays in the stream's error flag */
        st = jt_atomic_commit(&af, err);
    }
    free(image);
    return st;
}

/* ---- reading ---- */

/* Opens the existing dataset name. */
static jt_status open_dataset(const jt_h5f *f, const char *name, hid_t *out)
{
    *out = -1;
    jt_status st = jt_h5_need(f, name, "dataset");
    if (st == JT_OK && (*out = H5Dopen2(f->file, name, H5P_DEFAULT)) < 0) {
        st = jt_h5_fail(f, JT_ERR_FORMAT, name, "is not a readable dataset");
    }
    return st;
}

/* The length of the 1-d dataset name. */
jt_status jt_h5_length(const jt_h5f *f, const char *name, int *n)
{
    hid_t d;
    jt_status st = open_dataset(f, name, &d);
    if (st != JT_OK) {
        return st;
    }
    hid_t sp = H5Dget_space(d);
    hsize_t len = 0;
    bool ok = sp >= 0 && H5Sget_simple_extent_ndims(sp) == 1 &&
              H5Sget_simple_extent_dims(sp, &len, NULL) >= 0 && len <= 100000000;
    jt_h5_close_ids(sp, d, -1);
    if (!ok) {
        return jt_fail(f->err, JT_ERR_FORMAT, f->path, 0, name,
                       "expected a 1-d dataset of at most 1e8 entries");
    }
    *n = (int)len;
    return JT_OK;
}

/* Fails unless every group on the way to name and name itself exist. */
jt_status jt_h5_need(const jt_h5f *f, const char *name, const char *what)
{
    char part[160];
    size_t len = strlen(name);
    if (len >= sizeof part) {
        return jt_fail(f->err, JT_ERR_INTERNAL, f->path, 0, name, "path too long");
    }
    for (size_t i = 1; i <= len; i++) {
        if (name[i] != '/' && name[i] != '\0') {
            continue;
        }
        memcpy(part, name, i);
        part[i] = '\0';
        if (H5Lexists(f->file, part, H5P_DEFAULT) <= 0) {
            (void)H5Eclear2(H5E_DEFAULT);
            return jt_fail(f->err, JT_ERR_FORMAT, f->path, 0, name,
                           "missing %s %s; expected %s written by jettison", what, part,
                           f->kind != NULL ? f->kind : "a file");
        }
    }
    return JT_OK;
}

/* Opens dataset name after checking that its shape is exactly rank x dims. */
jt_status jt_h5_open_shaped(const jt_h5f *f, const char *name, int rank, const hsize_t *dims,
                             hid_t *out)
{
    hid_t d;
    jt_status st = open_dataset(f, name, &d);
    if (st != JT_OK) {
        return st;
    }
    hid_t sp = H5Dget_space(d);
    hsize_t got[4] = {0, 0, 0, 0};
    int r = sp < 0 ? -1 : H5Sget_simple_extent_ndims(sp);
    bool ok = r == rank && rank <= 4 && H5Sget_simple_extent_dims(sp, got, NULL) >= 0;
    for (int i = 0; ok && i < rank; i++) {
        ok = got[i] == dims[i];
    }
    jt_h5_close_ids(sp, -1, -1);
    if (!ok) {
        jt_h5_close_ids(d, -1, -1);
        return jt_fail(f->err, JT_ERR_FORMAT, f->path, 0, name,
                       "wrong shape: rank %d [%llu, %llu], expected rank %d [%llu, %llu]", r,
                       (unsigned long long)got[0], (unsigned long long)got[1], rank,
                       (unsigned long long)(rank > 0 ? dims[0] : 0),
                       (unsigned long long)(rank > 1 ? dims[1] : 0));
    }
    *out = d;
    return JT_OK;
}

jt_status jt_h5_get_data(const jt_h5f *f, const char *name, hid_t mtype, int rank,
                          const hsize_t *dims, void *out)
{
    hid_t d;
    jt_status st = jt_h5_open_shaped(f, name, rank, dims, &d);
    if (st != JT_OK) {
        return st;
    }
    if (jt_h5_count_of(rank, dims) > 0 &&
        H5Dread(d, mtype, H5S_ALL, H5S_ALL, H5P_DEFAULT, out) < 0) {
        st = jt_h5_fail(f, JT_ERR_FORMAT, name, "cannot read the dataset as numbers");
    }
    jt_h5_close_ids(d, -1, -1);
    return st;
}

jt_status jt_h5_get_doubles(const jt_h5f *f, const char *name, int rank, const hsize_t *dims,
                             double *out)
{
    jt_status st = jt_h5_get_data(f, name, H5T_NATIVE_DOUBLE, rank, dims, out);
    hsize_t n = jt_h5_count_of(rank, dims);
    for (hsize_t i = 0; st == JT_OK && i < n; i++) {
        if (!isfinite(out[i])) {
            return jt_fail(f->err, JT_ERR_FORMAT, f->path, 0, name,
                           "non-finite value %g at element %llu; expected finite numbers", out[i],
                           (unsigned long long)i);
        }
    }
    return st;
}

jt_status jt_h5_get_double(const jt_h5f *f, const char *name, double *out)
{
    return jt_h5_get_doubles(f, name, 0, NULL, out);
}

/* Opens path read-only and hands it to read. Called holding h5_lock. */
static jt_status read_file(const char *path, const char *kind, jt_h5_reader read, void *ctx,
                           jt_error *err)
{
    jt_h5f f = {-1, path, err, kind};
#if H5_VERSION_GE(1, 12, 0)
    htri_t is = H5Fis_accessible(path, H5P_DEFAULT);
#else
    htri_t is = H5Fis_hdf5(path);
#endif
    if (is <= 0) {
        (void)H5Eclear2(H5E_DEFAULT);
        return jt_fail(err, JT_ERR_FORMAT, path, 0, "", "not an HDF5 file; expected %s "
                       "written by jettison (.h5)", kind);
    }
    hid_t fapl = H5Pcreate(H5P_FILE_ACCESS);
    if (fapl < 0 || H5Pset_fclose_degree(fapl, H5F_CLOSE_STRONG) < 0) {
        jt_h5_close_ids(fapl, -1, -1);
        return jt_h5_fail(&f, JT_ERR_INTERNAL, "", "cannot set up HDF5 file access");
    }
    f.file = H5Fopen(path, H5F_ACC_RDONLY, fapl);
    jt_status st = f.file < 0 ? jt_h5_fail(&f, JT_ERR_FORMAT, "",
                                           "cannot open the HDF5 file (damaged or truncated?)")
                              : JT_OK;
    (void)H5Pclose(fapl); /* after jt_h5_fail: any HDF5 call clears the error stack */
    if (st != JT_OK) {
        return st;
    }
    st = read(&f, ctx);
    (void)H5Fclose(f.file);
    return st;
}

jt_status jt_h5_load(const char *path, const char *kind, jt_h5_reader read, void *ctx,
                     jt_error *err)
{
    if (access(path, R_OK) != 0) {
        return jt_fail(err, JT_ERR_IO, path, 0, "", "cannot read %s: %s", kind,
                       JT_ERRNO_TEXT(errno));
    }
    if (!jt_path_is_file(path)) {
        return jt_fail(err, JT_ERR_IO, path, 0, "", "is not a file; expected %s (.h5)", kind);
    }
    jt_h5_quiet q;
    jt_h5_enter(&q);
    jt_status st = read_file(path, kind, read, ctx, err);
    jt_h5_leave(&q);
    return st;
}
