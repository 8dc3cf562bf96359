/* jettison example DIR: writes the built-in example case folder (docs/example.md). */
#include "cli.h"

#include "jettison/example.h"

#include <string.h>

static const char example_help[] =
    "Usage: jettison example DIR [--side right|left|both] [--full] [--resolution F] [--force]\n"
    "\n"
    "Writes a complete, self-contained case folder: DIR/case.yaml (commented), the Puma data\n"
    "set DIR/puma.yaml, the drop tank's polar DIR/tank.h5 (Jorgensen's estimate of its shape),\n"
    "the fuselage's difference vector at the mount DIR/mount.h5 (a source panel method) and\n"
    "the helicopter's and the tank's meshes DIR/meshes/*.stl, and a camera DIR/camera.yaml\n"
    "for jettison render. Then\n"
    "  jettison run DIR/case.yaml\n"
    "runs its envelope (series part-full and empty) with no data of your own.\n"
    "--side       the side pylon the tank hangs on: right (the default), left (the mirror\n"
    "             image: the pylon, the mount and its difference vector on the left) or both\n"
    "             (both pylons and tanks, DIR/mount-right.h5 and DIR/mount-left.h5, and a\n"
    "             series per tank and fill, part-full-right, empty-right, part-full-left,\n"
    "             empty-left: each releases one tank while the other stays on)\n"
    "--full       the full envelope (1300 states a side) instead of the quick one (240)\n"
    "--resolution the meshes' refinement factor, (0, 8]; default 1\n"
    "--force      write into DIR even when it is not empty (the example's files are replaced)\n"
    "DIR is created; a DIR that holds anything is refused without --force (exit 4).\n";

typedef struct example_args {
    const char *dir, *resolution, *side;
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
        } else if (r == 0 && (r = cli_option(&a, arg, "--side", &v)) > 0) {
            e->side = v;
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

/* --side right|left|both (default right); -1 for anything else. */
static int parse_side(const char *text)
{
    static const char *const names[] = {"right", "left", "both"};
    for (int i = 0; i < 3; i++) {
        if (text == NULL || strcmp(text, names[i]) == 0) {
            return text == NULL ? JT_EXAMPLE_RIGHT : i;
        }
    }
    return -1;
}

static void print_written(const example_args *e, const jt_example_case_opts *o)
{
    const bool both = o->geometry.side == JT_EXAMPLE_BOTH;
    const int states = (e->full ? 1300 : 240) * (both ? 2 : 1);
    printf("wrote the example case (%s, %d-state envelope) in %s:\n"
           "  %s/case.yaml       the case, commented\n"
           "  %s/puma.yaml       the helicopter data set\n"
           "  %s/tank.h5         the tank's polar (Jorgensen's estimate, rbf)\n",
           e->full ? "full" : "quick", states, e->dir, e->dir, e->dir, e->dir);
    if (both) {
        printf("  %s/mount-right.h5, mount-left.h5   the fuselage's difference vector at each "
               "mount (panel method)\n"
               "  %s/meshes/*.stl    10 helicopter parts (both side pylons) and the tank\n",
               e->dir, e->dir);
    } else {
        printf("  %s/mount.h5        the fuselage's difference vector at the mount (panel "
               "method)\n"
               "  %s/meshes/*.stl    9 helicopter parts and the tank\n", e->dir, e->dir);
    }
    printf("  %s/camera.yaml     a camera on the airframe, for jettison render\n"
           "next: jettison run %s/case.yaml   (jettison plan %s/case.yaml --states lists its "
           "states)\n", e->dir, e->dir, e->dir);
}

int cmd_example(int argc, char **argv)
{
    example_args e = {0};
    int rc = parse_args(argc, argv, &e);
    if (rc != EXIT_OK) {
        return rc < 0 ? EXIT_OK : rc;
    }
    jt_example_case_opts o = {.full = e.full, .force = e.force};
    int side = parse_side(e.side);
    if (side < 0) {
        return cli_usage_error("example", "--side expects right, left or both, found '%s'",
                               e.side);
    }
    o.geometry.side = (jt_example_side)side;
    if (e.resolution != NULL && (!cli_parse_number(e.resolution, &o.geometry.resolution) ||
                                 !(o.geometry.resolution > 0 && o.geometry.resolution <= 8))) {
        return cli_usage_error("example", "--resolution expects a factor in (0, 8], found '%s'",
                               e.resolution);
    }
    jt_error err = {0};
    if (jt_example_write_case(e.dir, &o, &err) != JT_OK) {
        return cli_report(&err);
    }
    print_written(&e, &o);
    return EXIT_OK;
}
