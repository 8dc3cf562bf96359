/* jettison mesh info FILE: a mesh's load-time checks and, given a mass or density, its mass
 * properties. */
#include "cli.h"

#include "jettison/mesh.h"
#include "jettison/units.h"

#include <string.h>

static const char mesh_help[] =
    "Usage: jettison mesh info FILE [--mass M | --density RHO] [--scale S] [--json]\n"
    "\n"
    "Loads a mesh (STL ASCII or binary, OBJ, PLY, glTF, ...) and prints its parts with\n"
    "their triangle counts, bounding box, degenerate triangles dropped, open, non-manifold\n"
    "and inconsistently oriented edges, and warnings (a size outside 0.1-100 m suggests the\n"
    "wrong units). With --mass (default unit kg, e.g. 45kg) or --density (kg/m3, e.g.\n"
    "800kg/m3) it prints the volume, centre of gravity, inertia tensor about it and the\n"
    "principal moments of the solid the closed mesh bounds (docs/clearance.md, \"Meshes\").\n"
    "--scale is the file's unit: a length (mm, in, 0.001) in metres; default m.\n"
    "Numbers are SI (m, m3, kg, kg m2), printed with 17 significant digits under --json.\n";

typedef struct mesh_args {
    const char *file, *mass, *density, *scale;
    bool json;
} mesh_args;

static int parse_args(int argc, char **argv, mesh_args *m)
{
    cli_args a = {.argc = argc, .i = 2, .argv = argv, .command = "mesh info"};
    const char *arg, *v = NULL;
    while (cli_next(&a, &arg)) {
        int r = 0;
        if (cli_is_help(arg)) {
            fputs(mesh_help, stdout);
            return -1;
        }
        if ((r = cli_option(&a, arg, "--mass", &v)) > 0) {
            m->mass = v;
        } else if (r == 0 && (r = cli_option(&a, arg, "--density", &v)) > 0) {
            m->density = v;
        } else if (r == 0 && (r = cli_option(&a, arg, "--scale", &v)) > 0) {
            m->scale = v;
        } else if (r < 0) {
            return cli_usage_error("mesh info", "%s needs a value", arg);
        } else if (strcmp(arg, "--json") == 0) {
            m->json = true;
        } else if (cli_positional(&a, arg, &m->file) != EXIT_OK) {
            return EXIT_USAGE;
        }
    }
    if (m->file == NULL) {
        return cli_usage_error("mesh info", "expected a mesh FILE");
    }
    if (m->mass != NULL && m->density != NULL) {
        return cli_usage_error("mesh info", "give --mass or --density, not both");
    }
    return EXIT_OK;
}

/* A scale is a bare number (metres per unit) or a length unit's name. */
static jt_status parse_scale(const jt_units *u, const char *text, double *out, jt_error *err)
{
    if (cli_parse_number(text, out)) {
        return *out > 0 ? JT_OK
                        : jt_fail(err, JT_ERR_USAGE, "", 0, "--scale", "expected a positive "
                                  "scale, got %s", text);
    }
    return jt_units_convert(u, 1.0, text, "m", out, err);
}


static void vec_text(FILE *fp, jt_vec3 v, bool json)
{
    fprintf(fp, json ? "[%.17g, %.17g, %.17g]" : "(%.6g, %.6g, %.6g)", v.x, v.y, v.z);
}

static void print_part(const jt_mesh_part *p, bool json)
{
    if (json) {
        printf("    {\"name\": ");
        cli_json_string(p->name);
        printf(", \"file\": ");
        cli_json_string(p->path);
        printf(", \"triangles\": %d, \"degenerate\": %d, "
               "\"ignored\": %d, \"open_edges\": %d, \"nonmanifold_edges\": %d, "
               "\"misoriented_edges\": %d, \"bbox_min\": ",
               p->triangles, p->degenerate, p->ignored, p->open_edges,
               p->nonmanifold_edges, p->misoriented_edges);
        vec_text(stdout, p->bbox_min, true);
        printf(", \"bbox_max\": ");
        vec_text(stdout, p->bbox_max, true);
        printf("}");
        return;
    }
    printf("  part %s: %d triangles, %d degenerate dropped, %d open, %d non-manifold, "
           "%d misoriented edges%s\n",
           p->name, p->triangles, p->degenerate, p->open_edges, p->nonmanifold_edges,
           p->misoriented_edges, p->open_edges == 0 ? " (closed)" : " (not closed)");
}

static void print_report(const jt_mesh *m, const char *file, bool json)
{
    const jt_mesh_report *r = jt_mesh_get_report(m);
    if (json) {
        printf("{\"file\": ");
        cli_json_string(file);
        printf(", \"triangles\": %d, \"vertices\": %d, \"degenerate\": %d, "
               "\"open_edges\": %d, \"nonmanifold_edges\": %d, \"misoriented_edges\": %d, "
               "\"largest_extent\": %.17g, \"units_suspect\": %s, \"bbox_min\": ",
               r->triangles, r->vertices, r->degenerate, r->open_edges,
               r->nonmanifold_edges, r->misoriented_edges, r->largest_extent,
               r->units_suspect ? "true" : "false");
        vec_text(stdout, r->bbox_min, true);
        printf(", \"bbox_max\": ");
        vec_text(stdout, r->bbox_max, true);
        printf(",\n  \"parts\": [\n");
        for (int i = 0; i < r->parts; i++) {
            print_part(jt_mesh_get_part(m, i), true);
            printf(i + 1 < r->parts ? ",\n" : "\n");
        }
        printf("  ]");
        return;
    }
    printf("%s: %d triangles, %d vertices, %d parts\n", file, r->triangles, r->vertices, r->parts);
    printf("  box ");
    vec_text(stdout, r->bbox_min, false);
    printf(" to ");
    vec_text(stdout, r->bbox_max, false);
    printf(" m, largest extent %.6g m%s\n", r->largest_extent,
           r->units_suspect ? " (outside 0.1-100 m: check the units)" : "");
    for (int i = 0; i < r->parts; i++) {
        print_part(jt_mesh_get_part(m, i), false);
    }
}

static void print_mass(const jt_solid_props *p, bool json)
{
    const double (*I)[3] = p->inertia.m;
    if (json) {
        printf(",\n  \"volume\": %.17g, \"mass\": %.17g, \"density\": %.17g, \"centroid\": ",
               p->volume, p->mass, p->density);
        vec_text(stdout, p->centroid, true);
        printf(",\n  \"inertia\": [[%.17g, %.17g, %.17g], [%.17g, %.17g, %.17g], "
               "[%.17g, %.17g, %.17g]],\n  \"principal\": [%.17g, %.17g, %.17g]",
               I[0][0], I[0][1], I[0][2], I[1][0], I[1][1], I[1][2], I[2][0], I[2][1], I[2][2],
               p->principal[0], p->principal[1], p->principal[2]);
        return;
    }
    printf("volume %.9g m3, mass %.9g kg, density %.9g kg/m3\n", p->volume, p->mass, p->density);
    printf("centre of gravity ");
    vec_text(stdout, p->centroid, false);
    printf(" m\ninertia about it (kg m2, products with their minus sign):\n");
    for (int i = 0; i < 3; i++) {
        printf("  %14.8g %14.8g %14.8g\n", I[i][0], I[i][1], I[i][2]);
    }
    printf("principal moments %.8g %.8g %.8g kg m2\n", p->principal[0], p->principal[1],
           p->principal[2]);
}

static jt_status run_info(const mesh_args *a, jt_error *err)
{
    jt_units *u = NULL;
    jt_mesh *m = NULL;
    jt_mesh_opts opts = jt_mesh_opts_default();
    opts.sink = cli_warning_sink();
    double mass = 0, density = 0;
    jt_status st = jt_units_create(&u, err);
    if (st == JT_OK && a->scale != NULL) {
        st = parse_scale(u, a->scale, &opts.scale, err);
    }
    if (st == JT_OK && a->mass != NULL) {
        st = jt_units_parse(u, a->mass, "kg", "kg", &mass, err);
    }
    if (st == JT_OK && a->density != NULL) {
        st = jt_units_parse(u, a->density, "kg/m3", "kg/m3", &density, err);
    }
    if (st == JT_OK) {
        st = jt_mesh_load(a->file, &opts, &m, err);
    }
    jt_solid_props p;
    bool want_mass = a->mass != NULL || a->density != NULL;
    if (st == JT_OK && want_mass) {
        st = jt_mesh_mass_props(m, mass, density, &opts.sink, &p, err);
    }
    if (st == JT_OK) {
        print_report(m, a->file, a->json);
        if (want_mass) {
            print_mass(&p, a->json);
        }
        printf(a->json ? "\n}\n" : "");
    }
    jt_mesh_destroy(m);
    jt_units_destroy(u);
    return st;
}

int cmd_mesh(int argc, char **argv)
{
    if (argc < 2 || cli_is_help(argv[1])) {
        fputs(mesh_help, argc < 2 ? stderr : stdout);
        return argc < 2 ? EXIT_USAGE : EXIT_OK;
    }
    if (strcmp(argv[1], "info") != 0) {
        return cli_usage_error("mesh", "unknown subcommand '%s' (expected info)", argv[1]);
    }
    mesh_args a = {0};
    int rc = parse_args(argc, argv, &a);
    if (rc != EXIT_OK) {
        return rc < 0 ? EXIT_OK : rc;
    }
    jt_error err = {0};
    jt_status st = run_info(&a, &err);
    return st == JT_OK ? EXIT_OK : cli_report(&err);
}
