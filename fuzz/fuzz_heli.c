/* Fuzz target: a helicopter data set (jt_heli_load, src/helicopter/heli_load.c) and the
 * helicopter section of a case (jt_heli_case_load, src/helicopter/heli_case.c).
 * The input is the YAML file itself, written as case.yaml beside the files the seeds name
 * (fz_case_files: data sets, meshes, polars, a trim table, a CFD template). */
#include "fuzz_util.h"

#include "jettison/helicopter.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    char path[512];
    fz_case_files();
    fz_write("case.yaml", data, size, path);
    jt_error err;
    jt_heli h;
    jt_status st = jt_heli_load(path, fz_units(), &h, &err);
    fz_check(st, &err);
    jt_heli_case hc;
    st = jt_heli_case_load(path, fz_units(), &hc, &err);
    fz_check(st, &err);
    jt_heli_case_free(&hc);
    return 0;
}
