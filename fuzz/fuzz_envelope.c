/* Fuzz target: the envelope of a case file (jt_envelope_load, src/envelope/): series,
 * full-factorial expansion, overrides, and every stage's case loader behind it.
 * The input is the YAML file itself, written as case.yaml beside the files the seeds name
 * (fz_case_files: data sets, meshes, polars, a trim table, a CFD template). */
#include "fuzz_util.h"

#include "jettison/envelope.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    char path[512];
    fz_case_files();
    fz_write("case.yaml", data, size, path);
    jt_error err;
    jt_envelope_opts opts = {.load_clearance = true};
    jt_envelope *e = NULL;
    jt_status st = jt_envelope_load(path, fz_units(), &opts, &e, &err);
    fz_check(st, &err);
    jt_envelope_destroy(e);
    return 0;
}
