/* Fuzz target: STL files, binary and ASCII, through the mesh importer (jt_mesh_load, src/clearance/mesh_import.c and
 * mesh.c over assimp): the input is written as fuzz.stl, loaded with its checks (degenerate and
 * non-finite facets, edges, units hint), and its report and parts read back. */
#include "fuzz_util.h"

#include "jettison/mesh.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    char path[512];
    fz_write("fuzz.stl", data, size, path);
    jt_mesh *m = NULL;
    jt_error err;
    jt_status st = jt_mesh_load(path, NULL, &m, &err);
    fz_check(st, &err);
    if (st == JT_OK) {
        volatile int n = jt_mesh_get_report(m)->triangles;
        (void)n;
    }
    jt_mesh_destroy(m);
    return 0;
}
