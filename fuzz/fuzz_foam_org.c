/* Fuzz target: openfoam.org forces.dat (v5-v8 and v9+ layouts,
 * src/polar/import_openfoam.c). The input is postProcessing/forces/0/forces.dat.
 * Laid out as a CFD case folder in the scratch folder (emptied first), read and averaged by
 * fz_import_history. */
#include "fuzz_util.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    char path[512];
    fz_reset();
    fz_write("postProcessing/forces/0/forces.dat", data, size, path);
    fz_import_history(size);
    return 0;
}
