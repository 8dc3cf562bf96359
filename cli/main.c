/* jettison: the command-line program over libjettison. */
#include "cli.h"

#include <cblas.h>
#include <string.h>

typedef struct command {
    const char *name, *summary;
    int (*run)(int argc, char **argv);
} command;

/* In the order of the pipeline's steps. */
static const command commands[] = {
    {"cfd", "write, run and collect the OpenFOAM cases behind a polar", cmd_cfd},
    {"polar", "build, inspect and query spherical aerodynamic polars from CFD results",
     cmd_polar},
    {"estimate", "estimate a store's polar samples without CFD (Jorgensen)", cmd_estimate},
    {"trim", "trim the helicopter at one flight state (V, R, S, T, A)", cmd_trim},
    {"fly", "fly a free rigid body in 6DoF (the NASA check cases), write its CSV", cmd_fly},
    {"drop", "trim, release the store and fly it at one flight state", cmd_drop},
    {"mesh", "check a mesh (parts, box, open edges) and its mass properties", cmd_mesh},
    {"distance", "distance, margin or collision of two meshes at listed poses", cmd_distance},
    {"clear", "check the meshes along stored trajectories: of an envelope run, or drop files",
     cmd_clear},
    {"plan", "list an envelope's series and states and check every input", cmd_plan},
    {"simulate", "trim and fly every state of an envelope into its run database", cmd_simulate},
    {"run", "the whole envelope: simulate, clear, summaries (resumable, threads, MPI)", cmd_run},
    {"export", "write a run folder's stored trajectories as CSV or HDF5", cmd_run_export},
    {"view", "one flight state of a run as an animated 3D file (glTF binary)", cmd_view},
    {"plot", "envelope maps of a run, and a state's distance and trajectory plots", cmd_plot},
    {"report", "a run's clearance report: one static HTML folder", cmd_report},
    {"render", "wireframe images of a state from a camera, over a photograph", cmd_render},
    {"example", "write a complete example case folder (Puma, drop tank, envelope)", cmd_example},
};
enum { N_COMMANDS = sizeof commands / sizeof commands[0] };

static const command *find_command(const char *name)
{
    for (int i = 0; i < N_COMMANDS; i++) {
        if (strcmp(commands[i].name, name) == 0) {
            return &commands[i];
        }
    }
    return NULL;
}

static void print_help(FILE *fp)
{
    fprintf(fp, "Usage: jettison [--version] [--help] COMMAND [ARGS]\n"
                "\n"
                "Proves, for whole flight envelopes, that a store can be jettisoned from a\n"
                "helicopter without striking it.\n"
                "\n"
                "Commands (step 1, database generation: cfd, polar; step 2, trajectories: trim,\n"
                "fly, drop; step 3, clearance: mesh, distance, clear):\n");
    for (int i = 0; i < N_COMMANDS; i++) {
        fprintf(fp, "  %-8s %s\n", commands[i].name, commands[i].summary);
    }
    fprintf(fp, "\n"
                "Run 'jettison COMMAND --help' for a command's options.\n"
                "\n"
                "Exit codes:\n"
                "  0  success\n"
                "  1  internal error or out of memory (a bug: please report it)\n"
                "  2  bad command line\n"
                "  3  a file could not be read or written\n"
                "  4  an input file is malformed or holds invalid values\n"
                "  5  a computation failed (singular system, no convergence)\n"
                "Messages name the file, line and field at fault: file:line:column: field: "
                "message.\n");
}

int main(int argc, char **argv)
{
    /* OpenBLAS splits larger products across its own threads, and the split changes the last
     * bits of the results: a polar built on a 2-core laptop and on a 64-core node would differ.
     * The program wants bit-identical outputs on every machine, and Jettison's matrices are
     * small, so OpenBLAS works on one thread. (A process-wide setting: the program may make
     * it, the library may not.) */
    openblas_set_num_threads(1);
    if (argc < 2) {
        print_help(stderr);
        return EXIT_USAGE;
    }
    const char *cmd = argv[1];
    if (strcmp(cmd, "help") == 0 && argc > 2) {
        const command *c = find_command(argv[2]);
        char help[] = "--help";
        char *sub[] = {argv[2], help};
        if (c == NULL) {
            fprintf(stderr, "jettison: unknown command '%s'\n", argv[2]);
            return EXIT_USAGE;
        }
        return c->run(2, sub);
    }
    if (cli_is_help(cmd) || strcmp(cmd, "help") == 0) {
        print_help(stdout);
        return EXIT_OK;
    }
    if (strcmp(cmd, "--version") == 0 || strcmp(cmd, "version") == 0) {
        printf("jettison %s (commit %s)\n", jt_version(), jt_version_commit());
        return EXIT_OK;
    }
    const command *c = find_command(cmd);
    if (c != NULL) {
        return c->run(argc - 1, argv + 1);
    }
    fprintf(stderr, "jettison: unknown command '%s'\nTry 'jettison --help'.\n", cmd);
    return EXIT_USAGE;
}
