/* Private layout of jt_cfd_job, shared by cfd_job.c (reading the configuration), cfd_setup.c
 * (writing cases), cfd_run.c (running them), cfd_exec.c (commands and status records, which
 * both of those use) and cfd_collect.c. */
#ifndef JETTISON_CFD_IMPL_H
#define JETTISON_CFD_IMPL_H

#include "jettison/cfd.h"

#include <stdio.h>

enum { JT_CFD_MAX_PATCHES = 32, JT_CFD_MAX_FARFIELD = 8, JT_CFD_MAX_PROBES = 256,
       JT_CFD_MAX_COMMANDS = 16, JT_CFD_MAX_ARGS = 32, JT_CFD_MAX_ENV = 32 };

/* A program and its arguments, run in a case folder; never handed to a shell. */
typedef struct jt_cfd_command {
    int argc;
    char *argv[JT_CFD_MAX_ARGS + 1]; /* NULL-terminated; strings owned */
} jt_cfd_command;

typedef struct jt_cfd_commands {
    int n;
    jt_cfd_command cmd[JT_CFD_MAX_COMMANDS];
} jt_cfd_commands;

typedef struct jt_cfd_case_def {
    char name[64];
    char dir[768];
    char where[512];  /* the file and line that list its angles */
    int line;
    double alpha_deg, beta_deg;
    jt_vec3 u_cfd;
} jt_cfd_case_def;

typedef struct jt_cfd_slurm {
    char partition[128], time[32], account[128];
    int cpus_per_task, max_parallel; /* max_parallel 0: no limit */
} jt_cfd_slurm;

struct jt_cfd_job {
    char config_path[512];
    char template_dir[512];
    char work_dir[512];
    char mesh_dir[512];   /* the case whose constant/polyMesh every case links to */
    bool make_mesh;       /* mesh_dir is <work_dir>/mesh, made by mesh_commands */
    jt_cfd_commands mesh_commands;
    jt_cfd_commands commands; /* per case */
    char zero_dir[16];    /* "0" or "0.orig" in the template */
    char etc_dir[512];    /* OpenFOAM's etc/ for #includeEtc; "" when none is found */

    int n_farfield;       /* the far-field patches setup rewrites (default: one, "farfield") */
    char farfield[JT_CFD_MAX_FARFIELD][128];
    int n_patches;
    char patches[JT_CFD_MAX_PATCHES][128];
    double speed, density;
    jt_mat3 body_from_cfd;
    jt_vec3 cofr_cfd;
    int n_probes;
    jt_vec3 probes_cfd[JT_CFD_MAX_PROBES];
    int iterations;       /* endTime; 0: the template's */
    double timeout;       /* s per command; 0: none */
    int n_env;
    char env_name[JT_CFD_MAX_ENV][64];
    char env_value[JT_CFD_MAX_ENV][512];
    jt_cfd_slurm slurm;

    char template_digest[65]; /* SHA-256 over the template files the cases copy */
    int n_cases;
    jt_cfd_case_def *cases;
};

/* SHA-256 over the template files a case copies, into job->template_digest. */
jt_status jt_cfd_template_digest(jt_cfd_job *job, jt_error *err);

/* cfd_marker.c: the text of <case>/jettison.case for case i: every setting the case was written
 * from. A case whose marker differs from this is stale. malloc'd. */
char *jt_cfd_case_marker(const jt_cfd_job *job, int i);
/* cfd_marker.c: the same for the mesh folder (template and mesh commands). malloc'd. */
char *jt_cfd_mesh_marker(const jt_cfd_job *job);
/* Appends printf-style text to the string in buf (size bytes in all), truncating. */
void jt_cfd_append(char *buf, size_t size, const char *fmt, ...) JT_PRINTF(3, 4);

/* cfd_exec.c: writes text to path through a temporary file and a rename. */
jt_status jt_cfd_write_file(const char *path, const char *text, jt_error *err);

/* The status file of a case or the mesh folder (dir/jettison.status). */
typedef struct jt_cfd_record {
    char state[16]; /* "running", "done", "failed"; "" when there is no file */
    long pid;
    char host[128];
    char command[256];
    int exit_code, signal;
    double seconds;
    char detail[512];
} jt_cfd_record;
jt_status jt_cfd_record_read(const char *dir, jt_cfd_record *out, jt_error *err);
jt_status jt_cfd_record_write(const char *dir, const jt_cfd_record *r, jt_error *err);

/* Runs cmds one after the other in dir (log.<program> per command), with the job's
 * environment and timeout; fills r (state "done" or "failed") and writes it to dir. */
jt_status jt_cfd_run_commands(const jt_cfd_job *job, const char *dir, const jt_cfd_commands *cmds,
                              jt_cfd_record *r, jt_error *err);

/* Makes the mesh folder when the job makes its mesh and it is not done yet. */
jt_status jt_cfd_make_mesh(const jt_cfd_job *job, jt_error *err);
/* Checks that the mesh exists and has the far-field and force patches. */
jt_status jt_cfd_check_mesh(const jt_cfd_job *job, jt_error *err);
/* A mesh with empty patches (2D): every case's freestream in its plane (cfd_plane.c). p: the
 * mesh's n patches. */
struct jt_foam_patch;
jt_status jt_cfd_check_plane(const jt_cfd_job *job, const struct jt_foam_patch *p, int n,
                             jt_error *err);
/* cfd_fields.c: the template's U and p have entries of their own for the far-field patches. */
jt_status jt_cfd_check_fields(const jt_cfd_job *job, jt_error *err);
/* cfd_fields.c: no patch of the mesh (p, n) but the far field holds the inflow in the
 * template's U. */
jt_status jt_cfd_check_inflow(const jt_cfd_job *job, const struct jt_foam_patch *p, int n,
                              jt_error *err);
/* cfd_fields.c: the files that template file dir/name #includes from outside the template (an
 * absolute name, #includeEtc), each to fn with the name it has in the template's digest
 * ("<etc>/..." for OpenFOAM's etc folder, else the path). A file that does not read as a
 * dictionary, or whose includes do not resolve, gives none: setup says why where it matters. */
typedef jt_status (*jt_cfd_include_fn)(void *ctx, const char *path, const char *name,
                                       jt_error *err);
jt_status jt_cfd_outside_includes(const jt_cfd_job *job, const char *dir, const char *name,
                                  jt_cfd_include_fn fn, void *ctx, jt_error *err);
/* cfd_fields.c: sets the freestream u in the case folder dir's 0/U and 0/p. */
jt_status jt_cfd_write_fields(const jt_cfd_job *job, const char *dir, jt_vec3 u, jt_error *err);
/* (Re)writes case i from the template. */
jt_status jt_cfd_write_case(const jt_cfd_job *job, int i, jt_error *err);

#endif
