/* The stored trajectory's blob: "JTZ1", the count (uint64 LE), then the doubles' little-endian
 * bytes shuffled - all byte 0s, then all byte 1s, ..., all byte 7s - and deflated (zlib, level 1).
 *
 * Why shuffle: a trajectory's columns are smooth, so neighbouring samples share their sign,
 * exponent and high mantissa bytes; grouped together those bytes form long runs that deflate
 * squeezes well, while the noisy low bytes stay apart and cost what they cost (the Blosc/HDF5
 * shuffle filter). Level 1 because the writer packs thousands of trajectories and higher levels
 * buy little on shuffled floats. The alternative of a lossy or delta coding was rejected: phase B
 * must see exactly the doubles phase A computed, and summaries are compared bit for bit.
 *
 * Bytes are built with shifts, not memcpy of the host's doubles, so a blob means the same on
 * any host; compress2 with fixed parameters is deterministic for a given zlib.
 *
 * Unpacking trusts nothing: a damaged count must not make it allocate terabytes, so the count is
 * bounded by what deflate can expand the stored bytes to (at most 1032:1) and by a cap far above
 * any trajectory, before anything is allocated. */
#include "envelope/env_impl.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <zlib.h>

enum { HEADER_BYTES = 12 }; /* magic and count */
static const unsigned char MAGIC[4] = {'J', 'T', 'Z', '1'};
/* 2^27 doubles (1 GiB): ENV_COLUMNS x 2.9 million samples, far beyond any drop. */
static const uint64_t MAX_VALUES = (uint64_t)1 << 27;
/* deflate's largest expansion: 258 bytes per 2-bit code, i.e. about 1032 bytes per stored byte */
static const uint64_t MAX_RATIO = 1032;

static const char FIELD[] = "trajectory blob";

static uint64_t double_bits(double v)
{
    uint64_t u;
    memcpy(&u, &v, sizeof u);
    return u;
}

static double bits_double(uint64_t u)
{
    double v;
    memcpy(&v, &u, sizeof v);
    return v;
}

static void put_u64_le(unsigned char *p, uint64_t u)
{
    for (int b = 0; b < 8; b++) {
        p[b] = (unsigned char)(u >> (8 * b));
    }
}

static uint64_t get_u64_le(const unsigned char *p)
{
    uint64_t u = 0;
    for (int b = 0; b < 8; b++) {
        u |= (uint64_t)p[b] << (8 * b);
    }
    return u;
}

/* plane b holds byte b (little-endian) of every value */
static void shuffle(const double *values, size_t count, unsigned char *planes)
{
    for (size_t i = 0; i < count; i++) {
        uint64_t u = double_bits(values[i]);
        for (int b = 0; b < 8; b++) {
            planes[(size_t)b * count + i] = (unsigned char)(u >> (8 * b));
        }
    }
}

static void unshuffle(const unsigned char *planes, size_t count, double *values)
{
    for (size_t i = 0; i < count; i++) {
        uint64_t u = 0;
        for (int b = 0; b < 8; b++) {
            u |= (uint64_t)planes[(size_t)b * count + i] << (8 * b);
        }
        values[i] = bits_double(u);
    }
}

jt_status jt_env_pack(const double *values, size_t count, unsigned char **out, size_t *size,
                      jt_error *err)
{
    *out = NULL;
    *size = 0;
    if ((uint64_t)count > MAX_VALUES) {
        return jt_fail(err, JT_ERR_INPUT, "", 0, FIELD,
                       "%zu values to pack; at most %llu fit in a trajectory blob", count,
                       (unsigned long long)MAX_VALUES);
    }
    size_t raw = count * 8;
    uLong bound = compressBound((uLong)raw);
    unsigned char *planes = malloc(raw > 0 ? raw : 1);
    unsigned char *blob = malloc(HEADER_BYTES + (size_t)bound);
    if (planes == NULL || blob == NULL) {
        free(planes);
        free(blob);
        return jt_fail(err, JT_ERR_NOMEM, "", 0, FIELD, "no memory to pack %zu values", count);
    }
    shuffle(values, count, planes);
    memcpy(blob, MAGIC, sizeof MAGIC);
    put_u64_le(blob + 4, (uint64_t)count);
    uLongf zlen = bound;
    int zr = compress2(blob + HEADER_BYTES, &zlen, planes, (uLong)raw, 1);
    free(planes);
    if (zr != Z_OK) {
        free(blob);
        return jt_fail(err, zr == Z_MEM_ERROR ? JT_ERR_NOMEM : JT_ERR_INTERNAL, "", 0, FIELD,
                       "zlib could not deflate %zu values (error %d)", count, zr);
    }
    *out = blob;
    *size = HEADER_BYTES + (size_t)zlen;
    return JT_OK;
}

/* Checks the header; sets *count once it is known to be plausible for size bytes. */
static jt_status check_header(const unsigned char *blob, size_t size, size_t want, size_t *count,
                              jt_error *err)
{
    if (size < HEADER_BYTES) {
        return jt_fail(err, JT_ERR_FORMAT, "", 0, FIELD,
                       "truncated: %zu bytes, expected at least %d (magic \"JTZ1\" and a count)",
                       size, HEADER_BYTES);
    }
    if (memcmp(blob, MAGIC, sizeof MAGIC) != 0) {
        return jt_fail(err, JT_ERR_FORMAT, "", 0, FIELD,
                       "does not start with \"JTZ1\" (found bytes %02x %02x %02x %02x): not a "
                       "packed trajectory",
                       blob[0], blob[1], blob[2], blob[3]);
    }
    uint64_t n = get_u64_le(blob + 4);
    if (want != 0 && n != (uint64_t)want) {
        return jt_fail(err, JT_ERR_FORMAT, "", 0, FIELD, "holds %llu values, expected %zu",
                       (unsigned long long)n, want);
    }
    uint64_t stored = (uint64_t)(size - HEADER_BYTES);
    if (stored > UINT32_MAX) {
        return jt_fail(err, JT_ERR_FORMAT, "", 0, FIELD, "%zu bytes: too large to be one", size);
    }
    if (n > MAX_VALUES || n * 8 > MAX_RATIO * stored + 64) {
        return jt_fail(err, JT_ERR_FORMAT, "", 0, FIELD,
                       "claims %llu values in %llu compressed bytes: more than deflate can "
                       "expand them to (damaged count)",
                       (unsigned long long)n, (unsigned long long)stored);
    }
    *count = (size_t)n;
    return JT_OK;
}

/* How a stream ended against the room its count gives it. */
typedef struct inflate_end {
    int zr;         /* zlib's last answer */
    uLong produced; /* bytes inflated into the room */
    uInt left_in;   /* stored bytes not consumed */
    bool too_long;  /* it would inflate to more than the room */
    char msg[80];   /* zlib's reason, if any */
} inflate_end;

static inflate_end run_inflate(z_stream *s, unsigned char *planes, size_t raw)
{
    inflate_end e = {.zr = Z_OK};
    s->next_out = planes;
    s->avail_out = (uInt)raw;
    e.zr = inflate(s, Z_FINISH);
    e.produced = s->total_out;
    /* Full room and no end yet: one byte more tells "longer than the count" from "truncated" */
    if (e.zr == Z_BUF_ERROR && s->avail_out == 0) {
        unsigned char extra;
        s->next_out = &extra;
        s->avail_out = 1;
        int zr = inflate(s, Z_FINISH);
        s->next_out = NULL; /* extra goes out of scope: leave no pointer to it in the stream */
        s->avail_out = 0;
        e.too_long = s->total_out > e.produced;
        e.zr = e.too_long ? e.zr : zr;
    }
    e.left_in = s->avail_in;
    snprintf(e.msg, sizeof e.msg, "%s", s->msg != NULL ? s->msg : "damaged data");
    return e;
}

/* Inflates exactly raw bytes from the stream, with nothing left over on either side. */
static jt_status inflate_exact(const unsigned char *z, size_t zlen, unsigned char *planes,
                               size_t raw, jt_error *err)
{
    z_stream s;
    memset(&s, 0, sizeof s);
    if (inflateInit(&s) != Z_OK) {
        return jt_fail(err, JT_ERR_NOMEM, "", 0, FIELD, "zlib could not start inflating");
    }
    s.next_in = (Bytef *)(uintptr_t)z; /* zlib's API is not const-correct; it only reads */
    s.avail_in = (uInt)zlen;
    inflate_end e = run_inflate(&s, planes, raw);
    inflateEnd(&s);
    if (e.too_long) {
        return jt_fail(err, JT_ERR_FORMAT, "", 0, FIELD,
                       "inflates to more than the %zu bytes its count says (8 per value)", raw);
    }
    if (e.zr == Z_STREAM_END && e.produced != raw) {
        return jt_fail(err, JT_ERR_FORMAT, "", 0, FIELD,
                       "inflates to %lu bytes, expected %zu (8 per value)", e.produced, raw);
    }
    if (e.zr == Z_STREAM_END && e.left_in != 0) {
        return jt_fail(err, JT_ERR_FORMAT, "", 0, FIELD,
                       "%u stray bytes after the end of the deflate stream", e.left_in);
    }
    if (e.zr == Z_STREAM_END) {
        return JT_OK;
    }
    if (e.zr == Z_MEM_ERROR) {
        return jt_fail(err, JT_ERR_NOMEM, "", 0, FIELD, "zlib ran out of memory inflating");
    }
    if (e.zr == Z_BUF_ERROR) {
        return jt_fail(err, JT_ERR_FORMAT, "", 0, FIELD,
                       "the deflate stream stops short (%lu of %zu bytes inflated, no end "
                       "marker or checksum): truncated",
                       e.produced, raw);
    }
    return jt_fail(err, JT_ERR_FORMAT, "", 0, FIELD, "damaged deflate stream (zlib: %s)", e.msg);
}

jt_status jt_env_unpack(const unsigned char *blob, size_t size, size_t want, double **values,
                        size_t *count, jt_error *err)
{
    *values = NULL;
    *count = 0;
    size_t n = 0;
    jt_status st = check_header(blob, size, want, &n, err);
    if (st != JT_OK) {
        return st;
    }
    size_t raw = n * 8;
    unsigned char *planes = malloc(raw > 0 ? raw : 1);
    double *v = malloc(sizeof *v * (n > 0 ? n : 1));
    st = planes != NULL && v != NULL
             ? inflate_exact(blob + HEADER_BYTES, size - HEADER_BYTES, planes, raw, err)
             : jt_fail(err, JT_ERR_NOMEM, "", 0, FIELD, "no memory for %zu values", n);
    if (st == JT_OK) {
        unshuffle(planes, n, v);
        *values = v;
        *count = n;
    } else {
        free(v);
    }
    free(planes);
    return st;
}
