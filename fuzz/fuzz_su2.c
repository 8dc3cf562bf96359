/* Fuzz target: SU2 history.csv (quoted CSV header, force or coefficient columns;
 * src/polar/import_su2.c). The input is the case folder's history.csv.
 * Laid out as a CFD case folder in the scratch folder (emptied first), read and averaged by
 * fz_import_history. */
#include "fuzz_util.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    char path[512];
    fz_reset();
    fz_write("history.csv", data, size, path);
    fz_import_history(size);
    return 0;
}
