/* Just enough of OpenFOAM's dictionary syntax to find an entry and splice new text in its place,
 * leaving everything else in the user's file byte for byte as it was (comments, layout, #include
 * lines, entries Jettison knows nothing about). Used to set the freestream of each case in 0/U
 * and 0/p, to add function objects to system/controlDict, and to list the patches of
 * constant/polyMesh/boundary. Not a full parser: macros ($var), #include and regular-expression
 * keys are not followed here, and an entry reached only through them is reported as absent;
 * foam_source.h puts #include'd files in place first. */
#ifndef JETTISON_FOAM_DICT_H
#define JETTISON_FOAM_DICT_H

#include "jettison/core.h"

#include <stddef.h>

typedef struct jt_foam_entry {
    bool found;
    bool is_dict;       /* a sub-dictionary { ... } rather than a value ending in ';' */
    bool is_pattern;    /* a "quoted" key: OpenFOAM matches it as a regular expression */
    size_t key_begin;   /* offset of the key */
    size_t key_end;     /* just after the key (after its closing quote) */
    size_t value_begin; /* a dict: at '{'; a value: just after the key */
    size_t value_end;   /* a dict: just after '}'; a value: at the ';' */
    size_t entry_end;   /* just after the entry (after '}' or ';') */
    int line;           /* of the key, 1-based */
} jt_foam_entry;

/* Finds the entry at keypath ("boundaryField/farfield") in a dictionary file's text; path names
 * the file in errors. out->found false (status JT_OK) when it is absent; JT_ERR_FORMAT with the
 * line when the text is not a dictionary (unbalanced braces, a missing ';', an unterminated
 * string or comment). */
jt_status jt_foam_find(const char *path, const char *text, size_t len, const char *keypath,
                       jt_foam_entry *out, jt_error *err);

/* text with [begin, end) replaced by insert, malloc'd and NUL-terminated. NULL when out of
 * memory. */
char *jt_foam_splice(const char *text, size_t len, size_t begin, size_t end, const char *insert);

/* The entries directly inside the sub-dictionary dict (found in text), in file order, *out
 * malloc'd; a directive among them is listed with is_dict false and its text from key_begin to
 * entry_end. */
jt_status jt_foam_children(const char *path, const char *text, const jt_foam_entry *dict,
                           jt_foam_entry **out, int *n, jt_error *err);

/* An #include, #includeIfPresent, #sinclude, #includeEtc or #includeEtcIfPresent directive. */
typedef struct jt_foam_directive {
    bool found;
    char name[32];   /* without the '#': "include", "includeEtc", ... */
    char arg[1024];  /* the file as written, without its quotes */
    size_t begin;    /* at the '#' */
    size_t end;      /* just after the argument; at the end of the text when not found */
    int line;        /* of the '#' */
    int end_line;    /* the line at end */
} jt_foam_directive;

/* The first include directive at or after offset from (a token boundary, on line from_line),
 * outside comments and strings. */
jt_status jt_foam_next_include(const char *path, const char *text, size_t len, size_t from,
                               int from_line, jt_foam_directive *out, jt_error *err);

enum { JT_FOAM_MAX_GROUPS = 8 };

typedef struct jt_foam_patch {
    char name[128];
    char type[64];
    int line;
    int n_groups; /* inGroups: the patch groups OpenFOAM also looks up its fields' entries by */
    char groups[JT_FOAM_MAX_GROUPS][64];
} jt_foam_patch;

/* The patches of a constant/polyMesh/boundary file, in file order; *patches malloc'd. */
jt_status jt_foam_boundary_patches(const char *path, jt_foam_patch **patches, int *n,
                                   jt_error *err);

#endif
