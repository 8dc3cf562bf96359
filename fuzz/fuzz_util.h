/* Shared by the fuzz targets (fuzz/README.md): a per-process scratch folder the input is written
 * into (most parsers take a path, the CFD importers a case folder), the unit system, splitting
 * one input into two files, and the oracle every target applies to a parser's answer.
 *
 * Nothing here calls exit: a broken invariant aborts (a crash libFuzzer keeps), and everything
 * a call allocates is released before it returns (LeakSanitizer is on). */
#ifndef JETTISON_FUZZ_UTIL_H
#define JETTISON_FUZZ_UTIL_H

#include "jettison/core.h"
#include "jettison/units.h"

#include <stddef.h>
#include <stdint.h>

/* The libFuzzer entry point every fuzz_<parser>.c defines. */
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

/* The process's scratch folder: made once with mkdtemp under $JT_FUZZ_TMP (default /tmp) and
 * removed at exit. Aborts when it cannot be made. */
const char *fz_dir(void);
/* Empties the scratch folder (files and folders a previous input left). */
void fz_reset(void);
/* Writes size bytes to the scratch folder's relative path rel (parent folders made), the full
 * path into path[512]. Aborts on a write error (the scratch folder is ours: not an input's
 * fault). */
void fz_write(const char *rel, const uint8_t *data, size_t size, char path[512]);
/* A NUL-terminated malloc'd copy of the input (free it). */
char *fz_cstr(const uint8_t *data, size_t size);
/* Splits the input at the first line "@@" (FZ_SEP) into a first and a second file; without the
 * line, all is first and *nb is 0 with *b NULL. */
#define FZ_SEP "\n@@\n"
void fz_split(const uint8_t *data, size_t size, const uint8_t **a, size_t *na,
              const uint8_t **b, size_t *nb);
/* The files the case targets' seeds name, made once per process beside case.yaml in the scratch
 * folder, so that a case gets past its references into every section (a fuzzed case may still
 * name files that do not exist: an error like any other): puma.yaml and bo105.yaml (data/),
 * meshes/<part>.stl (a cube, for every part name of the seeds), template/ (the CFD template of
 * examples/fuselage-cfd), trims.csv (a 2 x 2 trim table), tank.h5 and mount.h5 (a coarse
 * aerodynamic and difference-vector polar built here). Aborts when one cannot be made. */
void fz_case_files(void);
/* udunits2's database, loaded once per process. */
const jt_units *fz_units(void);
/* The oracle on a parser's answer: JT_OK, or a failure whose jt_error carries the same status
 * and a message. An internal error (a bug by docs/cli.md) or a failure without its message
 * aborts. */
void fz_check(jt_status st, const jt_error *err);
/* The CFD history targets' common end: jt_history_import of the case laid out in the scratch
 * folder (the force part, total, pressure or viscous, chosen by size % 3, so all three are
 * reached), then jt_history_average over all the rows it read. */
void fz_import_history(size_t size);
/* The mesh targets' common end: jt_mesh_load of path with its checks, its report read back. */
void fz_load_mesh(const char *path);

#endif
