/* Fuzz target: the `cfd:` section of a configuration (jt_cfd_job_load, src/cfd/cfd_job.c):
 * template, fields, angle list and mesh commands.
 * The input is the YAML file itself, written as case.yaml beside the files the seeds name
 * (fz_case_files: data sets, meshes, polars, a trim table, a CFD template). */
#include "fuzz_util.h"

#include "jettison/cfd.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    char path[512];
    fz_case_files();
    fz_write("case.yaml", data, size, path);
    jt_error err;
    jt_cfd_job *job = NULL;
    jt_status st = jt_cfd_job_load(path, fz_units(), &job, &err);
    fz_check(st, &err);
    jt_cfd_job_destroy(job);
    return 0;
}
