/* Fuzz target: the `clearance:` section of a case (jt_clear_case_load,
 * src/clearance/clear_case.c): parts, store mesh, margin, mount, exemptions, tolerances.
 * The input is the YAML file itself, written as case.yaml beside the files the seeds name
 * (fz_case_files: data sets, meshes, polars, a trim table, a CFD template). */
#include "fuzz_util.h"

#include "jettison/clearance.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    char path[512];
    fz_case_files();
    fz_write("case.yaml", data, size, path);
    jt_error err;
    jt_clear_case *c = NULL;
    jt_status st = jt_clear_case_load(path, NULL, fz_units(), NULL, &c, &err);
    fz_check(st, &err);
    jt_clear_case_destroy(c);
    return 0;
}
