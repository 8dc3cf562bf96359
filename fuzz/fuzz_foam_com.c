/* Fuzz target: openfoam.com force.dat and moment.dat (v1612-v2112 parenthesised
 * groups, v2206+ plain columns; src/polar/import_openfoam.c). The input is force.dat, then a
 * line "@@", then moment.dat (without that line moment.dat is missing).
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
    const uint8_t *a, *b;
    size_t na, nb;
    fz_split(data, size, &a, &na, &b, &nb);
    fz_write("postProcessing/forces/0/force.dat", a, na, path);
    if (b != NULL) {
        fz_write("postProcessing/forces/0/moment.dat", b, nb, path);
    }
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
