/* Fuzz target: the imported trim table (jt_trim_table_load, src/helicopter/trim_table.c): a CSV
 * whose header names input columns V, R, S, dT, A and output columns theta, phi, ... with
 * optional "[unit]" suffixes, and whose rows must form a full-factorial grid. A table read is
 * then looked up at a few flight states (inside or outside its range: both are answers). */
#include "fuzz_util.h"

#include "jettison/helicopter.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    char path[512];
    fz_write("trims.csv", data, size, path);
    jt_trim_table *t = NULL;
    jt_error err;
    jt_status st = jt_trim_table_load(path, fz_units(), &t, &err);
    fz_check(st, &err);
    if (st == JT_OK) {
        const jt_trim_query q[] = {{.V = 0},
                                   {.V = 41.2, .R = 2.5, .S = 0.1, .dt = 10, .altitude = 1000},
                                   {.V = 1, .R = 1, .S = 1, .dt = 1, .altitude = 1}};
        for (int i = 0; i < (int)(sizeof q / sizeof q[0]); i++) {
            jt_trim out;
            st = jt_trim_table_lookup(t, &q[i], &out, &err);
            fz_check(st, &err);
        }
    }
    jt_trim_table_destroy(t);
    return 0;
}
