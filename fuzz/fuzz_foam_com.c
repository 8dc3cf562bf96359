/* Fuzz target: openfoam.com force.dat and moment.dat (v1612-v2112 parenthesised
 * groups, v2206+ plain columns; src/polar/import_openfoam.c). The input is force.dat, then a
 * line "@@", then moment.dat (without that line moment.dat is missing).
 * Laid out as a CFD case folder in the scratch folder (emptied first), read and averaged by
 * fz_import_history. */
#include "fuzz_util.h"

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
    fz_import_history(size);
    return 0;
}
