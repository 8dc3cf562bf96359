/* The jettison program: argument parsing, printing and exit codes only; all work is done by
 * libjettison. Exit codes (docs/cli.md) come from the library's status. */
#ifndef JETTISON_CLI_H
#define JETTISON_CLI_H

#include "jettison/core.h"

#include <stdio.h>

enum {
    EXIT_OK = 0,
    EXIT_INTERNAL = 1, /* a bug or out of memory */
    EXIT_USAGE = 2,    /* bad command line */
    EXIT_IO = 3,       /* a file could not be read or written */
    EXIT_INPUT = 4,    /* an input file is malformed or its values are invalid */
    EXIT_NUMERIC = 5   /* a computation failed (singular system, no convergence) */
};

int cli_exit_code(jt_status st);
/* Prints "jettison: <located message>" to stderr and returns the exit code for err. */
int cli_report(const jt_error *err);
/* Prints "jettison: <command>: <message>" and a hint to see --help; returns EXIT_USAGE. */
int cli_usage_error(const char *command, const char *fmt, ...) JT_PRINTF(2, 3);
#if defined(__clang_analyzer__) /* shown to the analyser, which cannot see cli_common.c */
#define cli_usage_error(...) (cli_usage_error(__VA_ARGS__), EXIT_USAGE)
#endif
/* A warning sink that prints "warning: path:line: field: message" to stderr. */
jt_sink cli_warning_sink(void);
/* Warns of each file the configuration at path names out of its folder (jt_cfg_warn_outside). */
void cli_warn_outside(const char *path);
/* The store on its carriage against the clearance's meshes: within clearance.mount.gap of its
 * mount part (jt_clear_case_check_carriage); warnings to stderr. */
typedef struct jt_drop_case jt_drop_case;
typedef struct jt_clear_case jt_clear_case;
jt_status cli_check_carriage(const jt_drop_case *dc, const jt_clear_case *cc, jt_error *err);

/* A small argument walker: flags are --name VALUE, --name=VALUE, -o VALUE, or bare --name. */
typedef struct cli_args {
    int argc, i;
    char **argv;
    const char *command; /* for messages, e.g. "polar build" */
} cli_args;
/* True while arguments remain; sets *arg to the next one. */
bool cli_next(cli_args *a, const char **arg);
/* If arg is the option name (or name=...), sets *value (consuming the next argument when
 * needed) and returns 1; returns 0 when arg is not that option; -1 when the value is missing. */
int cli_option(cli_args *a, const char *arg, const char *name, const char **value);
bool cli_is_help(const char *arg);
/* The tail of every option loop: an unknown -option is a usage error; else arg fills *slot when
 * it is still NULL (the one positional argument), or is a usage error. */
int cli_positional(const cli_args *a, const char *arg, const char **slot);

/* Parses "A,B" (degrees) into two numbers. */
bool cli_parse_pair(const char *text, double *a, double *b);
/* A finite number (jt_parse_number), spaces around it allowed. */
bool cli_parse_number(const char *text, double *out);
/* The step (degrees) of the estimates' sphere of directions: >= 0.1 and dividing 90, the rule of
 * jt_estimate_sphere_grid, checked before any slow work. */
bool cli_parse_sphere_step(const char *text, double *step);
/* The program's own small text helpers (the library's are private to it). */
bool cli_ends_with(const char *s, const char *suffix);
/* snprintf for paths; false when the result did not fit (out is then truncated). */
bool cli_pathf(char *out, size_t size, const char *fmt, ...) JT_PRINTF(3, 4);
/* src into dst; JT_ERR_INPUT when it does not fit. */
jt_status cli_copy(char *dst, size_t size, const char *src, jt_error *err);
/* Prints s as a JSON string to stdout: quotes, backslashes and control characters escaped. */
void cli_json_string(const char *s);

int cmd_polar(int argc, char **argv);
int cmd_cfd(int argc, char **argv);
int cmd_estimate(int argc, char **argv);
/* `estimate fuselage` (cmd_estimate_fuselage.c); argv[0] is "fuselage". */
int cli_estimate_fuselage(int argc, char **argv);
int cmd_trim(int argc, char **argv);
int cmd_fly(int argc, char **argv);
int cmd_drop(int argc, char **argv);
int cmd_mesh(int argc, char **argv);
int cmd_distance(int argc, char **argv);
int cmd_clear(int argc, char **argv);
int cmd_run(int argc, char **argv);
int cmd_simulate(int argc, char **argv);
int cmd_plan(int argc, char **argv);
int cmd_example(int argc, char **argv);
int cmd_view(int argc, char **argv);   /* cmd_view.c */
int cmd_plot(int argc, char **argv);   /* cmd_plot.c */
int cmd_render(int argc, char **argv); /* cmd_render.c */
int cmd_report(int argc, char **argv); /* cmd_report.c */
/* run, simulate, plan and clear CASE.yaml (without trajectory files): the envelope. */
int cmd_envelope(int argc, char **argv, const char *verb);
int cmd_run_export(int argc, char **argv); /* `export` (cmd_polar.c has a static cmd_export) */

/* The flight-state options of trim and drop (--V --R --S --T --A; the manoeuvre's --turn-rate
 * or --bank, and --n), as given; NULL: not given. */
typedef struct cli_flight {
    const char *v, *r, *s, *t, *a;
    const char *h; /* --H: the height above the ground; NULL: no ground */
    const char *turn_rate, *bank, *n;
} cli_flight;
typedef struct jt_trim_query jt_trim_query;
typedef struct jt_units jt_units;
/* R, S, A zero and T ISA; V must be given. */
cli_flight cli_flight_defaults(void);
/* 1 when arg was one of the options (value stored), 0 when not, -1 when its value is missing. */
int cli_flight_option(cli_args *a, const char *arg, cli_flight *f);
/* The options in SI (bare numbers: kt, ft/min, deg, ft, deg/s; T as ISA+dT or absolute; a bank
 * becomes the level turn's rate, jt_bank_turn_rate; --H, bare ft, > 0, sets q->ground); a bad
 * one fails with JT_ERR_USAGE naming the option. */
jt_status cli_flight_state(const jt_units *u, const cli_flight *f, jt_trim_query *q,
                           jt_error *err);

#endif
