/* The clearance report: one static HTML folder per run, for the engineer who signs the
 * clearance and the authority who reads it (docs/report.md). Read through jt_run_data
 * (run_data.h); the pictures come from plots.h, the 3D views from gltf.h. */
#ifndef JETTISON_REPORT_H
#define JETTISON_REPORT_H

#include "jettison/core.h"
#include "jettison/render.h"

/* Which states get a page of their own. */
typedef enum jt_report_pick {
    JT_REPORT_WORST, /* the `worst` checked states of the smallest d_pass over all series, and
                        every state that is neither clear nor pending (collisions, margins,
                        hang-ups, undetermined) */
    JT_REPORT_ALL,   /* every state with a trajectory */
    JT_REPORT_LIST   /* the states of `list` */
} jt_report_pick;

typedef struct jt_report_opts {
    const char *output;     /* the report's folder; NULL: RUN/report */
    jt_report_pick pick;    /* default JT_REPORT_WORST */
    int worst;              /* default 10 */
    const char *list;       /* JT_REPORT_LIST: "SERIES:N,SERIES:N" (or "N,N" with one series) */
    const char *title;      /* NULL: "Jettison clearance: <case file name>" */
    const char *three_dir;  /* three.js (Debian's libjs-three); NULL: the build's (JT_THREE_DIR).
                               Without it the state pages have no 3D view, and say so */
    int max_triangles_heli; /* the 3D view's shared helicopter mesh (default 60000) */
    const jt_camera *camera; /* NULL, or a camera fixed on the helicopter: each state page gets
                                its wireframe frames at five times (jt_render_state) */
    const jt_sink *sink;    /* warnings (may be NULL) */
} jt_report_opts;
JT_API jt_report_opts jt_report_opts_default(void);

typedef struct jt_report_info {
    int states;     /* rows of the front page's table */
    int pages;      /* state pages */
    bool viewer_3d; /* the state pages have a 3D view */
    size_t bytes;   /* the report's size */
    char dir[4096]; /* where it was written */
} jt_report_info;

/* Writes the report of the run folder run. It is made in a temporary folder beside its target
 * and renamed into place, so a failure leaves no partial folder and an earlier report stays as
 * it was; an existing target must be an earlier report (its marker file .jettison-report).
 * Errors: JT_ERR_IO for no run folder, a target that exists and is not a report, or while the
 * run is still running (jt_run_check_idle); JT_ERR_USAGE for a state of `list` that is not in
 * the run, or bad options; the run's own errors (jt_run_data_open). info may be
 * NULL. The same run and options give the same files, byte for byte. */
JT_API jt_status jt_report_write(const char *run, const jt_report_opts *opts, jt_report_info *info,
                                 jt_error *err);

/* Prints the report folder dir's print.html (the front page and every state page, as one A4
 * document) to dir/report.pdf with a headless Chromium: browser is its program (NULL:
 * "chromium" on the PATH), stopped after timeout seconds. JT_ERR_IO when it is not found, fails
 * or times out (no PDF is left then; the report itself is untouched). */
JT_API jt_status jt_report_print_pdf(const char *dir, const char *browser, double timeout,
                                     jt_error *err);

#endif
