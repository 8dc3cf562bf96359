/* jettison cfd: setup, run, status and collect of the OpenFOAM cases behind a polar. */
#define _XOPEN_SOURCE 700 /* realpath */
#include "cli.h"

#include "jettison/cfd.h"
#include "jettison/units.h"

#include <limits.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

static const char cfd_help[] =
    "Usage: jettison cfd SUBCOMMAND CONFIG [OPTIONS]\n"
    "\n"
    "OpenFOAM cases for a polar, from the configuration's 'cfd:' section (docs/cfd.md):\n"
    "  setup    make the mesh (once) and write one case per alpha/beta pair, the SLURM\n"
    "           array script WORK/slurm.sh and the case list WORK/cases.txt\n"
    "  run      run the cases that are not done, N at a time (-j N); resumable\n"
    "  status   the state of every case: pending, ready, running, interrupted, done,\n"
    "           failed, stale\n"
    "  collect  check that every case is done, write WORK/angles.csv and build the\n"
    "           configuration's polars (as 'jettison polar build CONFIG')\n"
    "\n"
    "Run 'jettison cfd SUBCOMMAND --help' for its options.\n";

static const char setup_help[] =
    "Usage: jettison cfd setup CONFIG [--force]\n"
    "\n"
    "Makes the mesh when cfd.mesh.commands are given and it is not made yet, then writes\n"
    "every case that is not written or whose settings changed. --force rewrites finished\n"
    "cases too (their results are lost).\n";

static const char run_help[] =
    "Usage: jettison cfd run CONFIG [-j N | --jobs N] [--case NAME]... [--index I]\n"
    "\n"
    "Runs every case that is not done, N at a time (default 1); a failed, interrupted or\n"
    "stale case starts again from a fresh copy. --case runs only the named case(s), --index\n"
    "only the I-th of WORK/cases.txt (0-based; what the SLURM array tasks use).\n"
    "Exit status 0 when every case run is done, 4 when some failed (see the table).\n";

static const char status_help[] =
    "Usage: jettison cfd status CONFIG\n"
    "\n"
    "Prints a table of the cases: name, alpha, beta, state, wall time, and for failed\n"
    "cases the command, its exit status and the log's first error line.\n";

static const char collect_help[] =
    "Usage: jettison cfd collect CONFIG [--no-build]\n"
    "\n"
    "Fails, listing them, when some cases are not done. Otherwise writes WORK/angles.csv\n"
    "(case_dir,alpha_deg,beta_deg) and builds the polars of CONFIG (skip with --no-build).\n";


typedef struct cfd_cli {
    const char *config;
    int jobs;
    bool force, no_build;
    int n_names, index;
    const char *names[64];
} cfd_cli;

static int parse(cli_args *a, cfd_cli *c, const char *help)
{
    const char *arg, *v;
    while (cli_next(a, &arg)) {
        int r;
        if (cli_is_help(arg)) {
            fputs(help, stdout);
            return -1;
        }
        bool glued = strncmp(arg, "-j", 2) == 0 && arg[2] >= '0' && arg[2] <= '9'; /* -j4 */
        if (glued) {
            v = arg + 2;
            r = 1;
        }
        if (glued || (r = cli_option(a, arg, "-j", &v)) != 0 ||
            (r = cli_option(a, arg, "--jobs", &v)) != 0) {
            double n = 0;
            if (r < 0 || !cli_parse_number(v, &n) || n < 1 || n > 4096 || n != (int)n) {
                return cli_usage_error(a->command, "-j expects a number of cases at once >= 1");
            }
            c->jobs = (int)n;
        } else if ((r = cli_option(a, arg, "--case", &v)) != 0) {
            if (r < 0 || c->n_names == 64) {
                return cli_usage_error(a->command, "--case expects a case name (at most 64)");
            }
            c->names[c->n_names++] = v;
        } else if ((r = cli_option(a, arg, "--index", &v)) != 0) {
            double n = -1;
            if (r < 0 || !cli_parse_number(v, &n) || n < 0 || n != (int)n) {
                return cli_usage_error(a->command, "--index expects a case number >= 0");
            }
            c->index = (int)n;
        } else if (strcmp(arg, "--force") == 0) {
            c->force = true;
        } else if (strcmp(arg, "--no-build") == 0) {
            c->no_build = true;
        } else if (cli_positional(a, arg, &c->config) != EXIT_OK) {
            return EXIT_USAGE;
        }
    }
    return c->config != NULL ? EXIT_OK : cli_usage_error(a->command, "expected a CONFIG file");
}

static int load(const cfd_cli *c, jt_cfd_job **job)
{
    jt_error err = {0};
    jt_units *u = NULL;
    jt_status st = jt_units_create(&u, &err);
    if (st == JT_OK) {
        st = jt_cfd_job_load(c->config, u, job, &err);
    }
    if (st == JT_OK) {
        cli_warn_outside(c->config);
    }
    jt_units_destroy(u);
    return st == JT_OK ? EXIT_OK : cli_report(&err);
}

static void print_row(const jt_cfd_job *job, int i, const jt_cfd_status *s)
{
    jt_cfd_case k = jt_cfd_job_case(job, i);
    printf("  %-24s %8.3g %8.3g  %-11s", k.name, k.alpha_deg, k.beta_deg,
           jt_cfd_state_name(s->state));
    if (s->state == JT_CFD_DONE || s->state == JT_CFD_FAILED) {
        printf(" %8.1f s", s->seconds);
    } else {
        printf(" %10s", "");
    }
    printf("%s%s\n", s->detail[0] != '\0' ? "  " : "", s->detail);
}

static int print_table(const jt_cfd_job *job)
{
    int count[JT_CFD_STATE_COUNT] = {0};
    printf("  %-24s %8s %8s  %-11s %10s\n", "case", "alpha", "beta", "state", "time");
    for (int i = 0; i < jt_cfd_job_count(job); i++) {
        jt_cfd_status s;
        jt_error err = {0};
        if (jt_cfd_case_status(job, i, &s, &err) != JT_OK) {
            return cli_report(&err);
        }
        count[s.state]++;
        print_row(job, i, &s);
    }
    printf("%d cases:", jt_cfd_job_count(job));
    for (int s = 0; s < JT_CFD_STATE_COUNT; s++) {
        if (count[s] > 0) {
            printf(" %d %s", count[s], jt_cfd_state_name((jt_cfd_state)s));
        }
    }
    printf("\n");
    return EXIT_OK;
}

static int cmd_setup(const cfd_cli *c, jt_cfd_job *job)
{
    char exe[PATH_MAX];
    ssize_t n = readlink("/proc/self/exe", exe, sizeof exe - 1);
    exe[n > 0 ? n : 0] = '\0';
    jt_cfd_setup_opts o = {.program = n > 0 ? exe : NULL, .force = c->force};
    jt_sink sink = cli_warning_sink();
    jt_error err = {0};
    if (jt_cfd_setup(job, &o, &sink, &err) != JT_OK) {
        return cli_report(&err);
    }
    printf("wrote %d cases in %s (SLURM: sbatch %s/slurm.sh)\n", jt_cfd_job_count(job),
           jt_cfd_job_work_dir(job), jt_cfd_job_work_dir(job));
    return print_table(job);
}

static void progress(void *ctx, const jt_cfd_job *job, int i, const jt_cfd_status *s,
                     int finished, int total)
{
    (void)ctx;
    jt_cfd_case k = jt_cfd_job_case(job, i);
    fprintf(stderr, "[%d/%d] %s %s (%.1f s)%s%s\n", finished, total, k.name,
            jt_cfd_state_name(s->state), s->seconds, s->detail[0] != '\0' ? ": " : "",
            s->detail);
}

static int select_cases(const cfd_cli *c, const jt_cfd_job *job, int *only, int *n)
{
    *n = 0;
    if (c->index >= 0) {
        only[(*n)++] = c->index;
    }
    for (int k = 0; k < c->n_names; k++) {
        int found = -1;
        for (int i = 0; i < jt_cfd_job_count(job) && found < 0; i++) {
            found = strcmp(jt_cfd_job_case(job, i).name, c->names[k]) == 0 ? i : -1;
        }
        if (found < 0) {
            return cli_usage_error("cfd run", "no case named '%s' (see 'jettison cfd status')",
                                   c->names[k]);
        }
        only[(*n)++] = found;
    }
    return EXIT_OK;
}

static int cfd_cmd_run(const cfd_cli *c, jt_cfd_job *job)
{
    int only[65], n_only = 0, n_failed = 0;
    int rc = select_cases(c, job, only, &n_only);
    if (rc != EXIT_OK) {
        return rc;
    }
    jt_cfd_run_opts o = jt_cfd_run_opts_default();
    o.jobs = c->jobs > 0 ? c->jobs : 1;
    o.only = n_only > 0 ? only : NULL;
    o.n_only = n_only;
    o.progress = progress;
    jt_error err = {0};
    if (jt_cfd_run(job, &o, &n_failed, &err) != JT_OK) {
        return cli_report(&err);
    }
    rc = print_table(job);
    if (rc == EXIT_OK && n_failed > 0) {
        fprintf(stderr, "jettison: cfd run: %d case%s failed (logs in the case folders)\n",
                n_failed, n_failed > 1 ? "s" : "");
        return EXIT_INPUT;
    }
    return rc;
}

static int cmd_collect(const cfd_cli *c, jt_cfd_job *job)
{
    jt_error err = {0};
    if (jt_cfd_collect(job, &err) != JT_OK) {
        return cli_report(&err);
    }
    printf("all %d cases done; wrote %s/angles.csv\n", jt_cfd_job_count(job),
           jt_cfd_job_work_dir(job));
    if (c->no_build) {
        return EXIT_OK;
    }
    char polar[] = "polar", build[] = "build", *config = (char *)c->config;
    char *argv[] = {polar, build, config, NULL};
    return cmd_polar(3, argv);
}

typedef struct subcommand {
    const char *name, *help;
    int (*run)(const cfd_cli *c, jt_cfd_job *job);
} subcommand;

static int cmd_status(const cfd_cli *c, jt_cfd_job *job)
{
    (void)c;
    return print_table(job);
}

static const subcommand subcommands[] = {
    {"setup", setup_help, cmd_setup},
    {"run", run_help, cfd_cmd_run},
    {"status", status_help, cmd_status},
    {"collect", collect_help, cmd_collect},
};

int cmd_cfd(int argc, char **argv)
{
    if (argc < 2 || cli_is_help(argv[1])) {
        fputs(cfd_help, argc < 2 ? stderr : stdout);
        return argc < 2 ? EXIT_USAGE : EXIT_OK;
    }
    for (size_t i = 0; i < sizeof subcommands / sizeof subcommands[0]; i++) {
        const subcommand *sc = &subcommands[i];
        if (strcmp(argv[1], sc->name) != 0) {
            continue;
        }
        char cmd[32];
        snprintf(cmd, sizeof cmd, "cfd %s", sc->name);
        cfd_cli c = {.index = -1};
        cli_args a = {.argc = argc, .i = 2, .argv = argv, .command = cmd};
        int rc = parse(&a, &c, sc->help);
        if (rc != EXIT_OK) {
            return rc < 0 ? EXIT_OK : rc;
        }
        jt_cfd_job *job = NULL;
        rc = load(&c, &job);
        if (rc == EXIT_OK) {
            rc = sc->run(&c, job);
        }
        jt_cfd_job_destroy(job);
        return rc;
    }
    fprintf(stderr, "jettison cfd: unknown subcommand '%s'\nTry 'jettison cfd --help'.\n",
            argv[1]);
    return EXIT_USAGE;
}
