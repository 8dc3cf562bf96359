/* An OpenFOAM dictionary file as OpenFOAM reads it: plain or gzip-compressed (U, else U.gz),
 * with the files it #include's put in place, so that an entry in an included file (the
 * motorBike tutorial's `#include "include/fixedInlet"` inside boundaryField) is found like one
 * written in the file itself. Every offset of the expanded text maps back to the file and line
 * it came from, for errors, and to the main file's own text, for edits: an edit that falls in an
 * included file puts that file's text in place of its #include first (the included file may be
 * shared with other fields, and is never edited). */
#ifndef JETTISON_FOAM_SOURCE_H
#define JETTISON_FOAM_SOURCE_H

#include "jettison/core.h"

#include <stddef.h>

/* The whole of path, plain or gzip-compressed (zlib's gz functions read both), malloc'd and
 * NUL-terminated into *out, its length in *len. */
jt_status jt_foam_read_any(const char *path, char **out, size_t *len, jt_error *err);

/* Where #include'd files may come from. */
typedef struct jt_foam_roots {
    const char *case_dir; /* $FOAM_CASE and <case>; the case the file belongs to */
    const char *etc_dir;  /* #includeEtc: OpenFOAM's etc/ folder; NULL or "": not found */
    /* folders a relative or $FOAM_CASE include must lie in (NULL-terminated; NULL: any): the
     * parts of the template a case copies, so that every case finds the same file */
    const char *const *inside;
    /* a folder no $FOAM_CASE include may reach (NULL: none): a template's 0.orig/, which the
     * cases have as 0/ */
    const char *renamed;
} jt_foam_roots;

typedef struct jt_foam_segment {
    size_t out_begin, out_end; /* in the expanded text */
    int file;                  /* index into files; 0 is the main file */
    size_t src_begin;          /* offset of out_begin in that file's text */
    int src_line;              /* its line there */
    int top;                   /* the main file's include it came through; -1: the main file */
} jt_foam_segment;

typedef struct jt_foam_include {
    size_t begin, end;         /* the directive in the main file's text */
    size_t out_begin, out_end; /* what it expanded to */
} jt_foam_include;

typedef struct jt_foam_source {
    char path[1024]; /* the main file as read (U or U.gz) */
    bool gz;
    char *main; /* the main file's own text */
    size_t main_len;
    char *text; /* expanded */
    size_t len;
    int n_seg, n_files, n_top;
    jt_foam_segment *seg;
    char **files;
    jt_foam_include *top; /* the main file's includes, in order */
} jt_foam_source;

/* Reads dir/name, else dir/name.gz, and expands it. */
jt_status jt_foam_source_read(const char *dir, const char *name, const jt_foam_roots *roots,
                              jt_foam_source *out, jt_error *err);
/* Replaces the main text (taking ownership of text, malloc'd) and expands it again. */
jt_status jt_foam_source_set(jt_foam_source *s, char *text, const jt_foam_roots *roots,
                             jt_error *err);
void jt_foam_source_free(jt_foam_source *s);

/* The file and line of offset off of the expanded text. */
void jt_foam_source_where(const jt_foam_source *s, size_t off, const char **path, int *line);
/* off's offset in the main file's text; false when it lies in an included file, *top then the
 * main file's include it came through. */
bool jt_foam_source_main_offset(const jt_foam_source *s, size_t off, size_t *main_off, int *top);
/* Puts the expanded text of the main file's include top in its place in the main text. */
jt_status jt_foam_source_inline(jt_foam_source *s, int top, const jt_foam_roots *roots,
                                jt_error *err);
/* Writes the main text back to its file (gzip-compressed when it was read so), through a
 * temporary file and a rename. */
jt_status jt_foam_source_write(const jt_foam_source *s, jt_error *err);

/* OpenFOAM's etc folder for #includeEtc: $WM_PROJECT_DIR/etc from env_project_dir (the
 * configuration's environment) or the process's environment, else Debian's
 * /usr/share/openfoam/etc (where cfd run finds OpenFOAM too); "" when none exists. */
void jt_foam_etc_dir(const char *env_project_dir, char *out, size_t size);

#endif
