/* Private to src/output: the parts of jt_report_write (docs/report.md). report.c makes the
 * folder and renames it into place, report_rows.c reads the states and picks the pages,
 * report_front.c writes the front page, report_state.c a state's page, report_view.c the 3D
 * view's files, report_html.c the small writers they share. */
#ifndef JT_REPORT_IMPL_H
#define JT_REPORT_IMPL_H

#include "jettison/report.h"
#include "jettison/run_data.h"

#include "jettison/config.h"

#include "core/util.h" /* jt_put_markup_text: text and attribute values */

#include <stdio.h>

/* One row of the front page's table: a state of a series. */
typedef struct rp_row {
    int series, index;
    jt_state_record rec;
    jt_state_uq uq;
    bool page;      /* it has a page */
    char name[160]; /* its page's base name: <series>-<index>, the series made file-safe */
} rp_row;

typedef struct rp_ctx {
    const jt_report_opts *o;
    jt_run_data *d;
    const jt_envelope *e;
    const char *run;
    char tmp[4096];   /* the folder being written, renamed to target at the end */
    jt_cfg *run_json; /* the run's record (run.json; NULL when it has none yet) */
    rp_row *rows;
    int n_rows, n_pages;
    bool uq;    /* some series has an uncertainty */
    bool three; /* three.js was found: the pages have a 3D view */
    char three_dir[4096];
    int *heli_asset;    /* per series: its shared helicopter's number (series sharing a clearance
                           case share it) */
    char maps[64][256]; /* the envelope maps written, relative to the report */
    int n_maps;
} rp_ctx;

/* A state page's body is written once and given twice (report_print.c): as its own page, and
 * as its part of print.html, the whole report as one document for printing. These bytes mark
 * what differs: the way to the report's root and to the states/ folder, and what is for the
 * screen only (the 3D view, the way back). */
#define RP_ROOT "\x01"       /* "../" on a state page, "" in print.html */
#define RP_HERE "\x02"       /* "" on a state page, "states/" in print.html */
#define RP_SCREEN "\x03"     /* from here to RP_SCREEN_END: not in print.html */
#define RP_SCREEN_END "\x04"
/* body with the markers resolved for a page (print false) or for print.html (true) */
void rp_expand(FILE *fp, const char *body, bool print);
/* print.html from index.html's main part and every page's part, in the table's order */
jt_status rp_write_print(rp_ctx *c, jt_error *err);

enum { RP_OWN_HELI = -2 }; /* the rotor flaps with the state: no helicopter is shared */

/* report_rows.c */
jt_status rp_read_rows(rp_ctx *c, jt_error *err);
jt_status rp_pick_pages(rp_ctx *c, jt_error *err);

/* report_front.c, report_state.c, report_view.c */
jt_status rp_write_front(rp_ctx *c, jt_error *err);
/* A state's page, reading the run through d (one per thread: pages are written in parallel) */
jt_status rp_write_state(const rp_ctx *c, jt_run_data *d, const rp_row *r, jt_error *err);
jt_status rp_write_assets(rp_ctx *c, jt_error *err);
jt_status rp_write_state_glb(const rp_ctx *c, jt_run_data *d, const rp_row *r, const char *dir,
                             jt_error *err);

/* report_html.c: files in the report folder (relative names), written whole or not at all
 * (the folder itself is renamed into place only when every file is written) */
typedef struct rp_file {
    FILE *fp;
    char path[4096];
} rp_file;
jt_status rp_open(rp_file *f, const rp_ctx *c, const char *rel, jt_error *err);
jt_status rp_close(rp_file *f, jt_error *err);
jt_status rp_mkdir(const rp_ctx *c, const char *rel, jt_error *err);
/* Copies the file src to rel in the report. */
jt_status rp_copy(const rp_ctx *c, const char *src, const char *rel, jt_error *err);
/* Writes the file src as a script that sets window.JT_GLB[key] to its bytes in base64: a page
 * opened from disk (file://) may run scripts but not read files. */
jt_status rp_glb_script(const rp_ctx *c, const char *src, const char *key, const char *rel,
                        jt_error *err);
void rp_head(FILE *fp, const char *title, const char *root); /* root: "" or "../" */
void rp_foot(FILE *fp);
/* A number with `decimals` decimals into buf, or an em dash for NaN ("" in data-v). */
const char *rp_num(double v, int decimals, char *buf, size_t size);
/* A table cell holding v, sortable by its value (data-v; none for NaN). */
void rp_cell_num(FILE *fp, double v, int decimals);
const char *rp_verdict_class(jt_verdict v);
/* The series' name made safe as a file name (letters, digits, - _ . kept, others '_'). */
void rp_safe_name(const char *s, char *out, size_t size);

#endif
