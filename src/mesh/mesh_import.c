/* Reading mesh files with assimp's C API.
 *
 * Facet indices. Jettison asks assimp for no post-processing but validation: no vertex joining,
 * no degenerate removal, no triangulation, no sorting or splitting of meshes. assimp then keeps
 * an STL's facets in file order, one triangle each, so facet i of the file is face i of the
 * scene (for a multi-solid ASCII STL the solids are meshes in file order, and the index runs on
 * across them). Polygons (OBJ, PLY) are split here as fans from their first vertex, every
 * triangle keeping the polygon's facet index; a concave polygon, whose fan would overlap, is an
 * error. Points and lines are not facets: they are counted and skipped. For formats with
 * several meshes (OBJ groups, glTF) the index runs over assimp's meshes in its order, counting
 * the meshes of parts the source's patterns leave out, so a facet keeps its number whatever is
 * selected; those parts are not read at all (a fault in a shadow plane left out is no fault).
 *
 * Mirrors. A source whose frame is a reflection (det -1) turns every triangle inside out; its
 * winding is reversed as it is read, so normals keep pointing out of a closed part (its signed
 * volume stays positive) and the mirror image is the part, not its inverse.
 *
 * Precision. Debian's assimp stores coordinates as float (ai_real): a file's coordinates reach
 * Jettison rounded to 24 bits (about 1 um on a 15 m helicopter); exact queries are exact on the
 * mesh as loaded.
 *
 * Threads. aiGetErrorString reads a process-global string that every failed import rewrites,
 * so imports hold one mutex from aiImportFile to aiReleaseImport (as HDF5 and udunits2 do). */
#include "mesh/mesh_internal.h"

#include "core/util.h"

#include <assimp/cimport.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <errno.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static pthread_mutex_t assimp_lock = PTHREAD_MUTEX_INITIALIZER;

/* Beyond this, double coordinates cannot resolve distances to 1e-9 m (2^-52 * 1e6 m = 2e-10 m). */
static const double max_coordinate = 1e6;

typedef struct import_ctx {
    const jt_mesh_source *src;
    double scale;
    const struct aiScene *scene;
    const unsigned *facet_base; /* first facet index of each assimp mesh */
    mesh_soup *soup;
    int n_groups;
    bool reflect;     /* the source's frame is a reflection: winding reversed */
    mesh_tally tally; /* what the source's patterns selected */
    jt_error *err;
} import_ctx;

static struct aiMatrix4x4 mat_mul(const struct aiMatrix4x4 *a, const struct aiMatrix4x4 *b)
{
    const float *x = &a->a1, *y = &b->a1;
    struct aiMatrix4x4 r = {0}; /* every element is written below, through z */
    float *z = &r.a1;
    for (int i = 0; i < 4; i++) {
        for (int j = 0; j < 4; j++) {
            z[4 * i + j] = x[4 * i] * y[j] + x[4 * i + 1] * y[4 + j] + x[4 * i + 2] * y[8 + j] +
                           x[4 * i + 3] * y[12 + j];
        }
    }
    return r;
}

/* A file vertex through its node's transform, the scale and the source's transform. */
static jt_vec3 place(const import_ctx *c, const struct aiMatrix4x4 *t, struct aiVector3D v)
{
    double x = (double)t->a1 * v.x + (double)t->a2 * v.y + (double)t->a3 * v.z + t->a4;
    double y = (double)t->b1 * v.x + (double)t->b2 * v.y + (double)t->b3 * v.z + t->b4;
    double z = (double)t->c1 * v.x + (double)t->c2 * v.y + (double)t->c3 * v.z + t->c4;
    jt_vec3 p = jt_vec3_scale((jt_vec3){x, y, z}, c->scale);
    if (c->src->transform) {
        p = jt_vec3_add(jt_mat3_apply(c->src->frame_from_file, p), c->src->origin);
    }
    return p;
}

static jt_status check_point(const import_ctx *c, struct aiVector3D v, jt_vec3 p,
                             unsigned facet)
{
    const char *path = c->src->path;
    if (!isfinite(v.x) || !isfinite(v.y) || !isfinite(v.z)) {
        return jt_fail(c->err, JT_ERR_INPUT, path, 0, "", "facet %u: a vertex has a non-finite "
                       "coordinate (%g, %g, %g)", facet, v.x, v.y, v.z);
    }
    double big = fmax(fabs(p.x), fmax(fabs(p.y), fabs(p.z)));
    if (big > max_coordinate) {
        return jt_fail(c->err, JT_ERR_INPUT, path, 0, "", "facet %u: coordinate %g m is beyond "
                       "1e6 m, where distances cannot be resolved to 1e-9 m (wrong scale?)",
                       facet, big);
    }
    return JT_OK;
}

/* Splits a polygon into a fan; every triangle must turn the way of the polygon's (Newell)
 * normal, which holds exactly when the polygon is convex. */
static jt_status add_face(const import_ctx *c, int part, unsigned facet, const jt_vec3 *p,
                          unsigned n)
{
    jt_vec3 normal = {0, 0, 0};
    for (unsigned i = 0; i < n && n > 3; i++) {
        normal = jt_vec3_add(normal, jt_vec3_cross(p[i], p[(i + 1) % n]));
    }
    for (unsigned i = 1; i + 1 < n; i++) {
        jt_vec3 t[3] = {p[0], p[i], p[i + 1]};
        jt_vec3 tn = jt_vec3_cross(jt_vec3_sub(t[1], t[0]), jt_vec3_sub(t[2], t[0]));
        if (n > 3 && jt_vec3_dot(tn, normal) < 0) {
            return jt_fail(c->err, JT_ERR_INPUT, c->src->path, 0, "", "facet %u: a concave "
                           "polygon of %u vertices; export it triangulated", facet, n);
        }
        if (c->reflect) { /* a mirror turns the winding: turned back */
            t[1] = p[i + 1];
            t[2] = p[i];
        }
        jt_status st = mesh_soup_add(c->soup, part, (int)facet, t, c->err);
        if (st != JT_OK) {
            return st;
        }
    }
    return JT_OK;
}

/* The group a node's mesh belongs to: the node's name, else the mesh's, else "". */
static const char *group_of(const import_ctx *c, const struct aiNode *node,
                            const struct aiMesh *mesh)
{
    return node != c->scene->mRootNode && node->mName.length > 0 ? node->mName.data
           : mesh->mName.length > 0                               ? mesh->mName.data
                                                                  : "";
}

/* The name the file gives a group: its own, else the file's (what the patterns match). */
static const char *file_name_of(const import_ctx *c, const char *group)
{
    const char *base = strrchr(c->src->path, '/');
    return group[0] ? group : base ? base + 1 : c->src->path;
}

/* The part a group belongs to: named by the source, the group or the file (docs/clearance.md,
 * "Parts"). */
static int part_of(import_ctx *c, const char *group)
{
    char name[128];
    if (c->n_groups <= 1 || group[0] == '\0') {
        snprintf(name, sizeof name, "%.127s", c->src->name ? c->src->name
                                                           : file_name_of(c, group));
    } else if (c->src->name != NULL) {
        snprintf(name, sizeof name, "%.63s/%.63s", c->src->name, group);
    } else {
        snprintf(name, sizeof name, "%.127s", group);
    }
    return mesh_soup_part(c->soup, name, c->src->path);
}

static jt_status add_mesh(import_ctx *c, const struct aiNode *node, unsigned mi,
                          const struct aiMatrix4x4 *t)
{
    const struct aiMesh *mesh = c->scene->mMeshes[mi];
    const char *group = group_of(c, node, mesh);
    if (!mesh_tally_part(&c->tally, c->src, file_name_of(c, group))) {
        return JT_OK; /* left out by the source's patterns: not read */
    }
    int part = part_of(c, group);
    if (part < 0) {
        return jt_fail(c->err, JT_ERR_NOMEM, c->src->path, 0, "", "no memory for a part");
    }
    unsigned facet = c->facet_base[mi];
    for (unsigned f = 0; f < mesh->mNumFaces; f++) {
        const struct aiFace *face = &mesh->mFaces[f];
        if (face->mNumIndices < 3) {
            c->soup->parts[part].ignored++;
            continue;
        }
        jt_vec3 small[8], *p = small;
        if (face->mNumIndices > 8 && (p = malloc(face->mNumIndices * sizeof *p)) == NULL) {
            return jt_fail(c->err, JT_ERR_NOMEM, c->src->path, 0, "", "no memory for a polygon");
        }
        jt_status st = JT_OK;
        for (unsigned k = 0; k < face->mNumIndices && st == JT_OK; k++) {
            struct aiVector3D v = mesh->mVertices[face->mIndices[k]];
            p[k] = place(c, t, v);
            st = check_point(c, v, p[k], facet);
        }
        if (st == JT_OK) {
            st = add_face(c, part, facet, p, face->mNumIndices);
        }
        if (p != small) {
            free(p);
        }
        if (st != JT_OK) {
            return st;
        }
        facet++;
    }
    return JT_OK;
}

static jt_status walk(import_ctx *c, const struct aiNode *node, struct aiMatrix4x4 parent)
{
    struct aiMatrix4x4 t = mat_mul(&parent, &node->mTransformation);
    for (unsigned i = 0; i < node->mNumMeshes; i++) {
        jt_status st = add_mesh(c, node, node->mMeshes[i], &t);
        if (st != JT_OK) {
            return st;
        }
    }
    for (unsigned i = 0; i < node->mNumChildren; i++) {
        jt_status st = walk(c, node->mChildren[i], t);
        if (st != JT_OK) {
            return st;
        }
    }
    return JT_OK;
}

static int count_groups(const struct aiNode *node, const struct aiNode *root)
{
    int n = node->mNumMeshes > 0 && node != root ? 1 : (node == root ? (int)node->mNumMeshes : 0);
    for (unsigned i = 0; i < node->mNumChildren; i++) {
        n += count_groups(node->mChildren[i], root);
    }
    return n;
}

/* Up to a few of the file's part names, comma-separated, for a message. */
static void list_names(const import_ctx *c, const struct aiNode *node, char *buf, size_t size,
                       int *listed)
{
    enum { MAX_LISTED = 8 };
    for (unsigned i = 0; i < node->mNumMeshes && *listed <= MAX_LISTED; i++) {
        const char *name = file_name_of(c, group_of(c, node, c->scene->mMeshes[node->mMeshes[i]]));
        size_t len = strlen(buf), n = strlen(name);
        bool seen = false; /* among those listed: quoted and comma-separated */
        for (const char *at = strstr(buf, name); at != NULL && !seen; at = strstr(at + 1, name)) {
            seen = at > buf && at[-1] == '\'' && at[n] == '\'';
        }
        if (!seen && *listed == MAX_LISTED) {
            snprintf(buf + len, size - len, ", ...");
        } else if (!seen) {
            snprintf(buf + len, size - len, "%s'%.60s'", *listed ? ", " : "", name);
        }
        *listed += !seen;
    }
    for (unsigned i = 0; i < node->mNumChildren && *listed <= MAX_LISTED; i++) {
        list_names(c, node->mChildren[i], buf, size, listed);
    }
}

static jt_status check_patterns(import_ctx *c)
{
    if (c->src->n_include == 0 && c->src->n_exclude == 0) {
        return JT_OK;
    }
    char names[320] = "";
    int listed = 0;
    list_names(c, c->scene->mRootNode, names, sizeof names, &listed);
    return mesh_tally_check(&c->tally, c->src, names, c->err);
}

static jt_status convert(import_ctx *c)
{
    const struct aiScene *s = c->scene;
    unsigned *base = calloc(s->mNumMeshes + 1, sizeof *base);
    if (base == NULL) {
        return jt_fail(c->err, JT_ERR_NOMEM, c->src->path, 0, "", "no memory");
    }
    for (unsigned i = 0; i < s->mNumMeshes; i++) {
        unsigned n = 0;
        for (unsigned f = 0; f < s->mMeshes[i]->mNumFaces; f++) {
            n += s->mMeshes[i]->mFaces[f].mNumIndices >= 3;
        }
        base[i + 1] = base[i] + n;
    }
    c->facet_base = base;
    c->n_groups = count_groups(s->mRootNode, s->mRootNode);
    struct aiMatrix4x4 id = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
    jt_status st = mesh_tally_init(&c->tally, c->src, c->err);
    st = st == JT_OK ? walk(c, s->mRootNode, id) : st;
    st = st == JT_OK ? check_patterns(c) : st;
    mesh_tally_free(&c->tally);
    free(base);
    return st;
}

/* A rotation, or a reflection (*reflect): a rotation once its third axis is turned. */
static bool orthonormal(jt_mat3 m, bool *reflect)
{
    *reflect = jt_mat3_det(m) < 0;
    for (int i = 0; i < 3 && *reflect; i++) {
        m.m[i][2] = -m.m[i][2];
    }
    return jt_mat3_is_rotation(m, 1e-9);
}

jt_status mesh_import(const jt_mesh_source *src, double scale, mesh_soup *s, jt_error *err)
{
    const char *path = src->path != NULL ? src->path : "";
    FILE *fp = fopen(path, "rb");
    if (fp == NULL) {
        return jt_fail(err, JT_ERR_IO, path, 0, "", "cannot open the mesh: %s",
                       JT_ERRNO_TEXT(errno));
    }
    bool empty = fseek(fp, 0, SEEK_END) == 0 && ftell(fp) == 0;
    fclose(fp);
    if (empty) {
        return jt_fail(err, JT_ERR_INPUT, path, 0, "", "the mesh file is empty");
    }
    bool reflect = false;
    if (src->transform && !orthonormal(src->frame_from_file, &reflect)) {
        return jt_fail(err, JT_ERR_INPUT, path, 0, "", "the mesh's frame is neither a rotation "
                       "nor a reflection (expected orthonormal axes, det +-1)");
    }
    pthread_mutex_lock(&assimp_lock);
    const struct aiScene *scene = aiImportFile(path, aiProcess_ValidateDataStructure);
    jt_status st = JT_OK;
    if (scene == NULL || scene->mRootNode == NULL) {
        st = jt_fail(err, JT_ERR_FORMAT, path, 0, "", "not a readable mesh: assimp says: %s",
                     aiGetErrorString());
    } else {
        import_ctx c = {.src = src, .scale = scale, .scene = scene, .soup = s,
                        .reflect = reflect, .err = err};
        st = convert(&c);
    }
    aiReleaseImport(scene);
    pthread_mutex_unlock(&assimp_lock);
    return st;
}
