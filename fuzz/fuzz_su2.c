/* Fuzz target: SU2 history.csv (quoted CSV header, force or coefficient columns;
 * src/polar/import_su2.c). The input is the case folder's history.csv.
 * The input is laid out as a CFD case folder in the scratch folder (emptied first) and read with
 * jt_history_import (src/polar/history.c: the file search, restarts, then the format's reader);
 * a history read is then averaged over all its rows (jt_history_average). The force part read
 * (total, pressure, viscous) follows the input's size, so all three are reached. */
#include "fuzz_util.h"

#include "jettison/polar.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    char path[512];
    fz_reset();
    fz_write("history.csv", data, size, path);
    jt_import_opts opts = jt_import_opts_default();
    opts.part = (jt_force_part)(size % 3);
    jt_history h;
    jt_error err;
    jt_status st = jt_history_import(fz_dir(), &opts, &h, &err);
    fz_check(st, &err);
    if (st == JT_OK) {
        jt_average_opts ao = jt_average_opts_default();
        ao.last_n = h.n;
        jt_case_stats cs;
        st = jt_history_average(&h, &ao, &cs, &err);
        fz_check(st, &err);
        jt_history_free(&h);
    }
    return 0;
}
