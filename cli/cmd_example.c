/* jettison example DIR: writes the built-in example case folder (docs/example.md). */
#include "cli.h"

#include "jettison/example.h"

#include <string.h>

static const char example_help[] =
    "Usage: jettison example DIR [--full] [--resolution F] [--force]\n"
    "\n"
    "Writes a complete, self-contained case folder: DIR/case.yaml (commented), the Puma data\n"
    "set DIR/puma.yaml, the drop tank's polar DIR/tank.h5 (Jorgensen's estimate of its shape),\n"
    "the fuselage's difference vector at the mount DIR/mount.h5 (a source panel method) and\n"
    "the helicopter's and the tank's meshes DIR/meshes/*.stl, and a camera DIR/camera.yaml\n"
    "for jettison render. Then\n"
    "  jettison run DIR/case.yaml\n"
    "runs its envelope (series part-full and empty) with no data of your own.\n"
    "--full       the full envelope (1300 states) instead of the quick one (240)\n"
    "--resolution the meshes' refinement factor, (0, 8]; default 1\n"
    "--force      write into DIR even when it is not empty (the example's files are replaced)\n"
    "DIR is created; a DIR that holds anything is refused without --force (exit 4).\n";

typedef struct example_args {
    const char *dir, *resolution;
    bool full, force;
} example_args;

static int parse_args(int argc, char **argv, example_args *e)
{
    cli_args a = {.argc = argc, .i = 1, .argv = argv, .command = "example"};
    const char *arg, *v = NULL;
    while (cli_next(&a, &arg)) {
        int r = 0;
        if (cli_is_help(arg)) {
            fputs(example_help, stdout);
            return -1;
        }
        if ((r = cli_option(&a, arg, "--resolution", &v)) > 0) {
            e->resolution = v;
        } else if (r < 0) {
            return cli_usage_error("example", "%s needs a value", arg);
        } else if (strcmp(arg, "--full") == 0) {
            e->full = true;
        } else if (strcmp(arg, "--force") == 0) {
            e->force = true;
        } else if (cli_positional(&a, arg, &e->dir) != EXIT_OK) {
            return EXIT_USAGE;
        }
    }
    if (e->dir == NULL) {
        return cli_usage_error("example", "expected the folder DIR to write the case into");
    }
    return EXIT_OK;
}

int cmd_example(int argc, char **argv)
{
    example_args e = {0};
    int rc = parse_args(argc, argv, &e);
    if (rc != EXIT_OK) {
        return rc < 0 ? EXIT_OK : rc;
    }
    jt_example_case_opts o = {.full = e.full, .force = e.force};
    if (e.resolution != NULL && (!cli_parse_number(e.resolution, &o.geometry.resolution) ||
                                 !(o.geometry.resolution > 0 && o.geometry.resolution <= 8))) {
        return cli_usage_error("example", "--resolution expects a factor in (0, 8], found '%s'",
                               e.resolution);
    }
    jt_error err = {0};
    if (jt_example_write_case(e.dir, &o, &err) != JT_OK) {
        return cli_report(&err);
    }
    printf("wrote the example case (%s envelope) in %s:\n"
           "  %s/case.yaml       the case, commented\n"
           "  %s/puma.yaml       the helicopter data set\n"
           "  %s/tank.h5         the tank's polar (Jorgensen's estimate, rbf)\n"
           "  %s/mount.h5        the fuselage's difference vector at the mount (panel method)\n"
           "  %s/meshes/*.stl    9 helicopter parts and the tank\n"
           "  %s/camera.yaml     a camera on the airframe, for jettison render\n"
           "next: jettison run %s/case.yaml   (jettison plan %s/case.yaml --states lists its "
           "states)\n",
           e.full ? "full, 1300-state" : "quick, 240-state", e.dir, e.dir, e.dir, e.dir, e.dir,
           e.dir, e.dir, e.dir, e.dir);
    return EXIT_OK;
}
