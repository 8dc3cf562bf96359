/* Private interface between history.c (finding files, restarts) and the per-format readers
 * import_openfoam.c and import_su2.c. A reader fills a fresh jt_history from one file (or one
 * force/moment pair); history.c concatenates those in time order. */
#ifndef JETTISON_HISTORY_IMPL_H
#define JETTISON_HISTORY_IMPL_H

#include "jettison/polar.h"

#include "core/util.h"

enum { JT_MAX_COLUMNS = 512 }; /* columns of one row in any CFD text file */

/* Appends one row; *cap is the shared capacity of h->t and h->y (start at 0). */
jt_status jt_history_push_row(jt_history *h, int *cap, double t, const double y[6],
                              jt_error *err);
/* Appends a copy of path to h->files. */
jt_status jt_history_add_file(jt_history *h, const char *path, jt_error *err);

/* jt_text_read for a CFD output file: CFD codes end every row with a newline, so a file whose
 * last line has none was cut while being written (a run still going, a full disk) and its last
 * number may be short; that is an error naming the line, never a silently wrong value. */
jt_status jt_cfd_text_read(const char *path, jt_text *t, jt_error *err);

/* Splits s in place at any character of seps (runs count as one); returns the token count, or
 * -1 when there are more than max. */
int jt_split_tokens(char *s, const char *seps, char **tok, int max);

/* openfoam.com force.dat + moment.dat (v1612-v2112 parenthesised, v2206+ plain). */
jt_status jt_import_openfoam_com(const char *force_path, const char *moment_path,
                                 jt_force_part part, jt_history *out, jt_error *err);
/* openfoam.org v5+ forces.dat (forces and moments in one file). */
jt_status jt_import_openfoam_org(const char *path, jt_force_part part, jt_history *out,
                                 jt_error *err);
/* openfoam.com coefficient.dat or openfoam.org forceCoeffs.dat; the latter sets out->partial
 * and warns through sink. */
jt_status jt_import_openfoam_coeffs(const char *path, const jt_sink *sink, jt_history *out,
                                    jt_error *err);
/* SU2 history*.csv; the case's *.cfg files are looked for in the file's folder. */
jt_status jt_import_su2(const char *path, const jt_sink *sink, jt_history *out, jt_error *err);

#endif
