/* Fuzz target: a drop case file (jt_drop_case_load, src/trajectory/drop.c): helicopter,
 * store, interaction and simulation sections with unit strings.
 * The input is the YAML file itself, written as case.yaml beside the files the seeds name
 * (fz_case_files: data sets, meshes, polars, a trim table, a CFD template). */
#include "fuzz_util.h"

#include "jettison/drop.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    char path[512];
    fz_case_files();
    fz_write("case.yaml", data, size, path);
    jt_error err;
    jt_drop_case *c = NULL;
    jt_status st = jt_drop_case_load(path, fz_units(), &c, &err);
    fz_check(st, &err);
    jt_drop_case_destroy(c);
    return 0;
}
