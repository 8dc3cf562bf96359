/* Fuzz target: OpenFOAM probe files (jt_probes_import, src/polar/import_probes.c): the header's
 * probe locations, then rows of a time and one vector per probe, openfoam.com and .org layouts.
 * The input is laid out as postProcessing/probes/0/U of a case folder (emptied first); a second
 * file after a line "@@" is the restart postProcessing/probes/10/U. A history read is then
 * searched for its first probe and turned into a difference-vector history. */
#include "fuzz_util.h"

#include "jettison/polar.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    char path[512];
    fz_reset();
    const uint8_t *a, *b;
    size_t na, nb;
    fz_split(data, size, &a, &na, &b, &nb);
    fz_write("postProcessing/probes/0/U", a, na, path);
    if (b != NULL) {
        fz_write("postProcessing/probes/10/U", b, nb, path);
    }
    jt_probe_history h;
    jt_error err;
    jt_status st = jt_probes_import(fz_dir(), NULL, NULL, NULL, &h, &err);
    fz_check(st, &err);
    if (st == JT_OK) {
        int k = h.n_points > 0 ? jt_probe_find(&h, h.points[0], 1e-9) : -1;
        jt_transform tr = jt_transform_default();
        tr.speed = 50.0;
        jt_history dv;
        st = jt_probes_difference(&h, k >= 0 ? k : 0, 10.0, -20.0, &tr, &dv, &err);
        fz_check(st, &err);
        if (st == JT_OK) {
            jt_history_free(&dv);
        }
        jt_probe_history_free(&h);
    }
    return 0;
}
