/* Fuzz target: OpenFOAM coefficient files: openfoam.com coefficient.dat and openfoam.org
 * forceCoeffs.dat (header key : value lines, then columns; src/polar/import_openfoam.c). The
 * input is postProcessing/forceCoeffs/0/coefficient.dat, or forceCoeffs.dat when its size is
 * odd.
 * Laid out as a CFD case folder in the scratch folder (emptied first), read and averaged by
 * fz_import_history. */
#include "fuzz_util.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    char path[512];
    fz_reset();
    fz_write(size % 2 ? "postProcessing/forceCoeffs/0/forceCoeffs.dat"
                       : "postProcessing/forceCoeffs/0/coefficient.dat",
             data, size, path);
    fz_import_history(size);
    return 0;
}
