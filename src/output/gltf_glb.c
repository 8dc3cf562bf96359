/* A streaming writer of binary glTF (GLB, glTF 2.0 spec section 4.4).
 *
 * A GLB is a 12-byte header, a JSON chunk and a BIN chunk, each length-prefixed: so every size
 * must be known before the first byte is written. The writer therefore works in two passes over
 * the same accessors. Pass 1 walks each accessor's elements (from its callback) for min and max,
 * which the spec requires of POSITION and of animation inputs, and checks they are finite; the
 * sizes follow from the counts alone. Then the JSON is complete and written, and pass 2 streams
 * each accessor's elements again from its callback into a 64 KiB staging block, straight to the
 * file: memory holds the sources (the decimated meshes, the trajectory) and that block, never a
 * copy of the binary buffer. Calling the callbacks twice costs less than the write itself.
 *
 * Every accessor has its own tightly packed bufferView; all components are 4 bytes, so every
 * view starts on a 4-byte boundary without padding (the spec's alignment rule), and only the
 * JSON chunk is padded (with spaces, as the spec says). Numbers are printed from the float
 * values with %.9g, which reads back to the same float: the validator compares min and max with
 * the data exactly. Bytes are little-endian whatever the host. Nothing depends on time or
 * addresses, so the same input gives the same file. */
#include "output/gltf_impl.h"

#include "core/util.h"

#include <errno.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

enum { STAGE_WORDS = 16384 };
#define GLB_MAGIC 0x46546C67u /* "glTF" */
#define CHUNK_JSON 0x4E4F534Au
#define CHUNK_BIN 0x004E4942u

/* ---- JSON text ------------------------------------------------------------------------------- */

static void json_reserve(jt_gltf_json *j, size_t more)
{
    if (j->failed || j->len + more + 1 <= j->cap) {
        return;
    }
    size_t cap = j->cap > 0 ? j->cap : 4096;
    while (cap < j->len + more + 1) {
        cap *= 2;
    }
    char *s = realloc(j->s, cap);
    if (s == NULL) {
        j->failed = true;
        return;
    }
    j->s = s;
    j->cap = cap;
}

void jt_gltf_json_printf(jt_gltf_json *j, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    va_list ap2;
    va_copy(ap2, ap);
    int n = vsnprintf(NULL, 0, fmt, ap);
    va_end(ap);
    if (n < 0) {
        j->failed = true;
    }
    json_reserve(j, n > 0 ? (size_t)n : 0);
    if (!j->failed) {
        vsnprintf(j->s + j->len, j->cap - j->len, fmt, ap2);
        j->len += (size_t)n;
    }
    va_end(ap2);
}

/* Length of the valid UTF-8 sequence at p (1..4), or 0 when it is not one. */
static int utf8_length(const unsigned char *p)
{
    int n = p[0] < 0x80             ? 1
            : (p[0] & 0xE0) == 0xC0 ? 2
            : (p[0] & 0xF0) == 0xE0 ? 3
            : (p[0] & 0xF8) == 0xF0 ? 4
                                    : 0;
    if (n == 2 && p[0] < 0xC2) {
        return 0; /* overlong */
    }
    for (int k = 1; k < n; k++) {
        if ((p[k] & 0xC0) != 0x80) {
            return 0;
        }
    }
    return n;
}

void jt_gltf_json_string(jt_gltf_json *j, const char *s)
{
    jt_gltf_json_printf(j, "\"");
    for (const unsigned char *p = (const unsigned char *)s; *p != '\0';) {
        int n = utf8_length(p);
        if (n == 0) {
            jt_gltf_json_printf(j, "?");
            p++;
        } else if (*p == '"' || *p == '\\') {
            jt_gltf_json_printf(j, "\\%c", *p);
            p++;
        } else if (*p < 0x20) {
            jt_gltf_json_printf(j, "\\u%04x", *p);
            p++;
        } else {
            jt_gltf_json_printf(j, "%.*s", n, (const char *)p);
            p += n;
        }
    }
    jt_gltf_json_printf(j, "\"");
}

void jt_gltf_json_float(jt_gltf_json *j, float v)
{
    jt_gltf_json_printf(j, "%.9g", (double)v);
}

void jt_gltf_json_free(jt_gltf_json *j)
{
    free(j->s);
    memset(j, 0, sizeof *j);
}

void jt_gltf_get_array(const void *ctx, size_t i, uint32_t out[4])
{
    const jt_gltf_array *a = ctx;
    if (a->f != NULL) {
        memcpy(out, a->f + i * (size_t)a->comps, (size_t)a->comps * sizeof *out);
    } else {
        memcpy(out, a->u + i * (size_t)a->comps, (size_t)a->comps * sizeof *out);
    }
}

/* ---- pass 1: min, max, sizes ----------------------------------------------------------------- */

static float word_float(uint32_t w)
{
    float f;
    memcpy(&f, &w, sizeof f);
    return f;
}

static jt_status scan_accessor(jt_gltf_accessor *a, int k, const char *path, jt_error *err)
{
    if (a->count == 0 || a->comps < 1 || a->comps > 4) {
        return jt_fail(err, JT_ERR_INTERNAL, path, 0, "", "accessor %d: %zu elements of %d", k,
                       a->count, a->comps);
    }
    for (int c = 0; c < a->comps; c++) {
        a->min[c] = INFINITY;
        a->max[c] = -INFINITY;
    }
    if (a->component_type != JT_GLTF_FLOAT) {
        return JT_OK;
    }
    for (size_t i = 0; i < a->count; i++) {
        uint32_t w[4];
        a->get(a->ctx, i, w);
        for (int c = 0; c < a->comps; c++) {
            float f = word_float(w[c]);
            if (!isfinite(f)) {
                return jt_fail(err, JT_ERR_NUMERIC, path, 0, "",
                               "accessor %d, element %zu: a value that is not finite", k, i);
            }
            a->min[c] = fminf(a->min[c], f);
            a->max[c] = fmaxf(a->max[c], f);
        }
    }
    return JT_OK;
}

static const char *type_name(int comps)
{
    static const char *const names[] = {"SCALAR", "VEC2", "VEC3", "VEC4"};
    return names[comps - 1];
}

static void json_vector(jt_gltf_json *j, const char *key, const float *v, int n)
{
    jt_gltf_json_printf(j, ",\"%s\":[", key);
    for (int c = 0; c < n; c++) {
        jt_gltf_json_printf(j, "%s", c > 0 ? "," : "");
        jt_gltf_json_float(j, v[c]);
    }
    jt_gltf_json_printf(j, "]");
}

/* The document: the caller's members, then accessors, bufferViews and the buffer. */
static void json_document(jt_gltf_json *j, const jt_gltf_json *members, const jt_gltf_accessor *acc,
                          int n_acc, size_t *bin_bytes)
{
    jt_gltf_json_printf(j, "{%.*s,\"accessors\":[", (int)members->len, members->s);
    for (int k = 0; k < n_acc; k++) {
        const jt_gltf_accessor *a = &acc[k];
        jt_gltf_json_printf(j,
                            "%s{\"bufferView\":%d,\"componentType\":%d,\"count\":%zu,"
                            "\"type\":\"%s\"",
                            k > 0 ? "," : "", k, a->component_type, a->count, type_name(a->comps));
        if (a->want_minmax && a->component_type == JT_GLTF_FLOAT) {
            json_vector(j, "min", a->min, a->comps);
            json_vector(j, "max", a->max, a->comps);
        }
        jt_gltf_json_printf(j, "}");
    }
    jt_gltf_json_printf(j, "],\"bufferViews\":[");
    size_t offset = 0;
    for (int k = 0; k < n_acc; k++) {
        size_t bytes = acc[k].count * (size_t)acc[k].comps * 4;
        jt_gltf_json_printf(j, "%s{\"buffer\":0,\"byteOffset\":%zu,\"byteLength\":%zu",
                            k > 0 ? "," : "", offset, bytes);
        if (acc[k].target != 0) {
            jt_gltf_json_printf(j, ",\"target\":%d", acc[k].target);
        }
        jt_gltf_json_printf(j, "}");
        offset += bytes;
    }
    jt_gltf_json_printf(j, "],\"buffers\":[{\"byteLength\":%zu}]}", offset);
    *bin_bytes = offset;
}

/* ---- pass 2: the file ------------------------------------------------------------------------ */

static void le32(unsigned char *b, uint32_t v)
{
    b[0] = (unsigned char)(v & 0xff);
    b[1] = (unsigned char)((v >> 8) & 0xff);
    b[2] = (unsigned char)((v >> 16) & 0xff);
    b[3] = (unsigned char)(v >> 24);
}

static bool write_words(FILE *fp, const uint32_t *w, size_t n, unsigned char *bytes)
{
    for (size_t i = 0; i < n; i++) {
        le32(bytes + 4 * i, w[i]);
    }
    return fwrite(bytes, 4, n, fp) == n;
}

static bool stream_accessor(FILE *fp, const jt_gltf_accessor *a, uint32_t *stage,
                            unsigned char *bytes)
{
    size_t fill = 0, per = (size_t)a->comps;
    for (size_t i = 0; i < a->count; i++) {
        if (fill + per > STAGE_WORDS) {
            if (!write_words(fp, stage, fill, bytes)) {
                return false;
            }
            fill = 0;
        }
        uint32_t w[4];
        a->get(a->ctx, i, w);
        memcpy(stage + fill, w, per * sizeof *w);
        fill += per;
    }
    return write_words(fp, stage, fill, bytes);
}

static bool write_header(FILE *fp, const jt_gltf_json *doc, size_t json_padded, size_t bin)
{
    unsigned char h[20];
    le32(h, GLB_MAGIC);
    le32(h + 4, 2);
    le32(h + 8, (uint32_t)(12 + 8 + json_padded + 8 + bin));
    le32(h + 12, (uint32_t)json_padded);
    le32(h + 16, CHUNK_JSON);
    if (fwrite(h, 1, sizeof h, fp) != sizeof h || fwrite(doc->s, 1, doc->len, fp) != doc->len) {
        return false;
    }
    for (size_t k = doc->len; k < json_padded; k++) {
        if (fputc(' ', fp) == EOF) {
            return false;
        }
    }
    le32(h, (uint32_t)bin);
    le32(h + 4, CHUNK_BIN);
    return fwrite(h, 1, 8, fp) == 8;
}

static jt_status write_file(const char *path, const jt_gltf_json *doc, size_t bin,
                            const jt_gltf_accessor *acc, int n_acc, jt_error *err)
{
    uint32_t *stage = malloc(STAGE_WORDS * sizeof *stage);
    unsigned char *bytes = malloc(STAGE_WORDS * 4);
    if (stage == NULL || bytes == NULL) {
        free(stage);
        free(bytes);
        return jt_fail(err, JT_ERR_NOMEM, path, 0, "", "no memory for the write buffer");
    }
    jt_atomic_file f;
    jt_status st = jt_atomic_open(&f, path, err);
    if (st == JT_OK) {
        bool ok = write_header(f.fp, doc, (doc->len + 3) & ~(size_t)3, bin);
        for (int k = 0; ok && k < n_acc; k++) {
            ok = stream_accessor(f.fp, &acc[k], stage, bytes);
        }
        if (ok) {
            st = jt_atomic_commit(&f, err);
        } else {
            int saved = errno;
            jt_atomic_abort(&f);
            st = jt_fail(err, JT_ERR_IO, path, 0, "", "write failed: %s", JT_ERRNO_TEXT(saved));
        }
    }
    free(stage);
    free(bytes);
    return st;
}

jt_status jt_gltf_write_glb(const char *path, const jt_gltf_json *members, jt_gltf_accessor *acc,
                            int n_acc, size_t *bytes, jt_error *err)
{
    if (members->failed) {
        return jt_fail(err, JT_ERR_NOMEM, path, 0, "", "no memory for the glTF document");
    }
    for (int k = 0; k < n_acc; k++) {
        jt_status st = scan_accessor(&acc[k], k, path, err);
        if (st != JT_OK) {
            return st;
        }
    }
    jt_gltf_json doc = {0};
    size_t bin = 0;
    json_document(&doc, members, acc, n_acc, &bin);
    if (doc.failed) {
        jt_gltf_json_free(&doc);
        return jt_fail(err, JT_ERR_NOMEM, path, 0, "", "no memory for the glTF document");
    }
    /* GLB lengths are 32-bit */
    if (bin + doc.len + 64 > (size_t)UINT32_MAX) {
        jt_gltf_json_free(&doc);
        return jt_fail(err, JT_ERR_INPUT, path, 0, "",
                       "%zu bytes of data: more than a GLB file holds (4 GiB); decimate more", bin);
    }
    jt_status st = write_file(path, &doc, bin, acc, n_acc, err);
    if (st == JT_OK && bytes != NULL) {
        *bytes = 12 + 8 + ((doc.len + 3) & ~(size_t)3) + 8 + bin;
    }
    jt_gltf_json_free(&doc);
    return st;
}
