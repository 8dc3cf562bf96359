/* jettison mesh info FILE: a mesh's load-time checks, its parts and what a case entry's include
 * and exclude patterns would select of them, and, given a mass or density, its mass
 * properties. */
#include "cli.h"

#include "jettison/mesh.h"
#include "jettison/units.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

static const char mesh_help[] =
    "Usage: jettison mesh info FILE [--mass M | --density RHO] [--scale S | --units U]\n"
    "                          [--axes X,Y,Z] [--parts] [--include PATTERN]...\n"
    "                          [--exclude PATTERN]... [--json]\n"
    "\n"
    "Loads a mesh (STL ASCII or binary, OBJ, PLY, glTF, AC3D, ...) and prints its parts with\n"
    "their triangle counts, bounding box, degenerate triangles dropped, open, non-manifold\n"
    "and inconsistently oriented edges, and warnings (a size outside 0.1-100 m suggests the\n"
    "wrong units). With --mass (default unit kg, e.g. 45kg) or --density (kg/m3, e.g.\n"
    "800kg/m3) it prints the volume, centre of gravity, inertia tensor about it and the\n"
    "principal moments of the solid the closed mesh bounds (docs/clearance.md, \"Meshes\").\n"
    "--scale is the file's unit: a length (mm, in, 0.001) in metres; default m.\n"
    "--units and --axes are a case's mesh entry's units: and axes: (docs/clearance.md, \"Axes\n"
    "and units of a mesh entry\"), read by the same code: --units names the file's length unit\n"
    "(mm, cm, m, in, ft); --axes says where the file's x, y, z point in the case's frame, three\n"
    "of forward, aft, right, left, down, up (a flight simulator's x aft, y up: aft,up,left). A\n"
    "reflection is allowed (a mirrored part) and warned of. The box, the parts and the mass\n"
    "properties are then in the case's frame (helicopter or store axes), as the case sees them.\n"
    "Parts with no inside (open, or flat: a shadow plane, a rotor disc as one polygon) are\n"
    "listed as thin shells: distances to them are exact, they never contain anything.\n"
    "--parts says of each part whether it is selected, and by which pattern: --include and\n"
    "--exclude (repeatable, fnmatch globs on the part names the file gives, case-sensitive;\n"
    "exclude wins) are a case's mesh entry's include: and exclude: lists, and imply --parts.\n"
    "A pattern that selects nothing is refused (exit 2), as a case refuses it. With patterns,\n"
    "--mass and --density are of the selected parts.\n"
    "Numbers are SI (m, m3, kg, kg m2), printed with 17 significant digits under --json.\n";

#define MAX_CLI_PATTERNS 64

typedef struct mesh_args {
    const char *file, *mass, *density, *scale, *units, *axes;
    const char *include[MAX_CLI_PATTERNS], *exclude[MAX_CLI_PATTERNS];
    int n_include, n_exclude;
    bool json, parts;
} mesh_args;

/* --include P / --exclude P: one pattern each, appended; 1 when arg is one of them, 0 when not,
 * -1 on an error (reported). */
static int pattern_option(cli_args *a, const char *arg, mesh_args *m)
{
    const char *v = NULL;
    bool inc = true;
    int r = cli_option(a, arg, "--include", &v);
    if (r == 0) {
        inc = false;
        r = cli_option(a, arg, "--exclude", &v);
    }
    if (r <= 0) {
        return r < 0 ? (cli_usage_error("mesh info", "%s needs a value", arg), -1) : 0;
    }
    int *n = inc ? &m->n_include : &m->n_exclude;
    if (*n == MAX_CLI_PATTERNS || v[0] == '\0') {
        cli_usage_error("mesh info", "%s: expected a pattern (at most %d of each)", arg,
                        MAX_CLI_PATTERNS);
        return -1;
    }
    (inc ? m->include : m->exclude)[(*n)++] = v;
    m->parts = true;
    return 1;
}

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
        if ((r = pattern_option(&a, arg, m)) != 0) {
            if (r < 0) {
                return EXIT_USAGE;
            }
        } else if ((r = cli_option(&a, arg, "--mass", &v)) > 0) {
            m->mass = v;
        } else if (r == 0 && (r = cli_option(&a, arg, "--density", &v)) > 0) {
            m->density = v;
        } else if (r == 0 && (r = cli_option(&a, arg, "--scale", &v)) > 0) {
            m->scale = v;
        } else if (r == 0 && (r = cli_option(&a, arg, "--units", &v)) > 0) {
            m->units = v;
        } else if (r == 0 && (r = cli_option(&a, arg, "--axes", &v)) > 0) {
            m->axes = v;
        } else if (r < 0) {
            return cli_usage_error("mesh info", "%s needs a value", arg);
        } else if (strcmp(arg, "--json") == 0) {
            m->json = true;
        } else if (strcmp(arg, "--parts") == 0) {
            m->parts = true;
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
    if (m->scale != NULL && m->units != NULL) {
        return cli_usage_error("mesh info", "give --scale (a length per file unit) or --units "
                               "(its name), not both");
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

/* ---- --axes and --units: a case's mesh entry's axes: and units:, read by its code ---- */

/* The reflection's warning, said of the command line's --axes rather than of the YAML text the
 * options were put in. */
typedef struct axes_sink {
    jt_sink out;
    const char *file;
} axes_sink;

static void axes_warning(void *ctx, const char *path, int line, const char *field,
                         const char *message)
{
    const axes_sink *s = ctx;
    (void)path;
    (void)line;
    (void)field;
    jt_warn(&s->out, s->file, 0, "--axes", "%s", message);
}

/* The entry's YAML: --axes' words (letters only, so that they go in as they are; separated by
 * commas, blanks or brackets) and --units' name (single-quoted). */
static jt_status entry_text(const mesh_args *a, char *text, size_t size, jt_error *err)
{
    size_t n = 0;
    if (a->axes != NULL) {
        n += (size_t)snprintf(text, size, "axes: [");
        const char *p = a->axes;
        for (int k = 0; *p != '\0'; k++) {
            p += strspn(p, " ,[]");
            size_t w = strcspn(p, " ,[]");
            for (size_t i = 0; i < w; i++) {
                if (!((p[i] >= 'a' && p[i] <= 'z') || (p[i] >= 'A' && p[i] <= 'Z'))) {
                    return jt_fail(err, JT_ERR_USAGE, a->file, 0, "--axes", "expected where the "
                                   "file's x, y, z point, three of forward, aft, right, left, "
                                   "down, up (e.g. aft,up,left), found '%s'", a->axes);
                }
            }
            if (w > 0 && n + w + 3 < size) {
                n += (size_t)snprintf(text + n, size - n, "%s%.*s", k > 0 ? ", " : "", (int)w, p);
            }
            p += w;
        }
        n += (size_t)snprintf(text + n, size - n, "]\n");
    }
    if (a->units != NULL) {
        if (strpbrk(a->units, "'\n\r\t") != NULL || strlen(a->units) > 64) {
            return jt_fail(err, JT_ERR_USAGE, a->file, 0, "--units", "expected the name of the "
                           "file's length unit (mm, cm, m, in, ft), found '%s'", a->units);
        }
        snprintf(text + n, size - n, "units: '%s'\n", a->units);
    }
    return JT_OK;
}

/* A refusal of the shared code, said of the option: the command line's fault (exit 2). */
static jt_status option_error(const mesh_args *a, jt_error *err)
{
    bool axes = strncmp(err->field, "axes", 4) == 0;
    snprintf(err->path, sizeof err->path, "%s", a->file);
    err->line = err->column = 0;
    snprintf(err->field, sizeof err->field, "%s", axes ? "--axes" : "--units");
    err->status = JT_ERR_USAGE;
    return JT_ERR_USAGE;
}

/* The frame the options give (the identity and metres without them) into frame's scale,
 * transform and frame_from_file. */
static jt_status read_entry_frame(const mesh_args *a, const jt_units *u, const jt_sink *sink,
                                  jt_mesh_source *frame, jt_error *err)
{
    char text[512];
    if (a->axes == NULL && a->units == NULL) {
        return JT_OK;
    }
    jt_status st = entry_text(a, text, sizeof text, err);
    if (st != JT_OK) {
        return st;
    }
    jt_cfg *cfg = NULL;
    axes_sink as = {.out = *sink, .file = a->file};
    jt_sink said = {axes_warning, &as};
    st = jt_cfg_parse(text, strlen(text), "command line", &cfg, err);
    st = st == JT_OK ? jt_mesh_entry_frame(jt_cfg_root(cfg), u, &said, frame, err) : st;
    jt_cfg_destroy(cfg);
    return st == JT_ERR_INPUT ? option_error(a, err) : st;
}

static void vec_text(FILE *fp, jt_vec3 v, bool json)
{
    fprintf(fp, json ? "[%.17g, %.17g, %.17g]" : "(%.6g, %.6g, %.6g)", v.x, v.y, v.z);
}

/* What --parts says of a part: selected or not, and by which pattern (-1: none). */
typedef struct part_choice {
    bool selected;
    int include, exclude;
} part_choice;

static void json_pattern(const char *key, const char *const *patterns, int k)
{
    printf(", \"%s\": ", key);
    if (k >= 0) {
        cli_json_string(patterns[k]);
    } else {
        printf("null");
    }
}

static void print_part_json(const jt_mesh_part *p, const part_choice *c, const mesh_args *a)
{
    printf("    {\"name\": ");
    cli_json_string(p->name);
    printf(", \"file\": ");
    cli_json_string(p->path);
    printf(", \"triangles\": %d, \"degenerate\": %d, "
           "\"ignored\": %d, \"open_edges\": %d, \"nonmanifold_edges\": %d, "
           "\"misoriented_edges\": %d, \"thickness\": %.17g, \"flat\": %s, "
           "\"thin_shell\": %s, \"bbox_min\": ",
           p->triangles, p->degenerate, p->ignored, p->open_edges, p->nonmanifold_edges,
           p->misoriented_edges, p->thickness, p->flat ? "true" : "false",
           p->thin_shell ? "true" : "false");
    vec_text(stdout, p->bbox_min, true);
    printf(", \"bbox_max\": ");
    vec_text(stdout, p->bbox_max, true);
    if (c != NULL) {
        printf(", \"selected\": %s", c->selected ? "true" : "false");
        json_pattern("include", a->include, c->include);
        json_pattern("exclude", a->exclude, c->exclude);
    }
    printf("}");
}

static void print_choice(const part_choice *c, const mesh_args *a)
{
    if (c->exclude >= 0) {
        printf(": left out by exclude '%s'\n", a->exclude[c->exclude]);
    } else if (c->include >= 0) {
        printf(": selected by include '%s'\n", a->include[c->include]);
    } else if (a->n_include > 0) {
        printf(": left out (no include pattern matches)\n");
    } else {
        printf(": selected (no include patterns)\n");
    }
}

static void print_part(const jt_mesh_part *p, const part_choice *c, const mesh_args *a)
{
    if (a->json) {
        print_part_json(p, c, a);
        return;
    }
    printf("  part %s: %d triangles, %d degenerate dropped, %d open, %d non-manifold, "
           "%d misoriented edges%s%s",
           p->name, p->triangles, p->degenerate, p->open_edges, p->nonmanifold_edges,
           p->misoriented_edges, p->open_edges == 0 ? " (closed)" : " (not closed)",
           p->flat ? ", flat" : "");
    if (c != NULL) {
        print_choice(c, a);
    } else {
        putchar('\n');
    }
}

/* One line per part with no inside: said once, where the parts are listed. */
static void print_thin_shells(const jt_mesh *m)
{
    for (int i = 0; i < jt_mesh_part_count(m); i++) {
        const jt_mesh_part *p = jt_mesh_get_part(m, i);
        if (p->flat) {
            printf("  thin shell: part %s is flat (its vertices within %.3g m of a plane): "
                   "exact for distances, it contains nothing\n", p->name, p->thickness);
        } else if (p->thin_shell) {
            printf("  thin shell: part %s is open (%d open edges): exact for distances, it "
                   "contains nothing\n", p->name, p->open_edges);
        }
    }
}

/* The parts --parts selects: how many, their triangles and box. */
static void print_selection(const jt_mesh *m, const part_choice *c, bool json)
{
    int n = 0, tri = 0;
    jt_vec3 lo = {INFINITY, INFINITY, INFINITY}, hi = {-INFINITY, -INFINITY, -INFINITY};
    for (int i = 0; i < jt_mesh_part_count(m); i++) {
        const jt_mesh_part *p = jt_mesh_get_part(m, i);
        if (c[i].selected && p->triangles > 0) {
            n++;
            tri += p->triangles;
            lo = (jt_vec3){fmin(lo.x, p->bbox_min.x), fmin(lo.y, p->bbox_min.y),
                           fmin(lo.z, p->bbox_min.z)};
            hi = (jt_vec3){fmax(hi.x, p->bbox_max.x), fmax(hi.y, p->bbox_max.y),
                           fmax(hi.z, p->bbox_max.z)};
        }
    }
    if (json) {
        printf(",\n  \"selected_parts\": %d, \"selected_triangles\": %d, "
               "\"selected_bbox_min\": ", n, tri);
    } else {
        printf("selected: %d of %d parts, %d triangles, box ", n, jt_mesh_part_count(m), tri);
    }
    vec_text(stdout, lo, json);
    printf(json ? ", \"selected_bbox_max\": " : " to ");
    vec_text(stdout, hi, json);
    printf(json ? "" : " m\n");
}

/* What --axes and --units made of the file: said first, since every number after is in it. */
static void print_frame(const mesh_args *a, const jt_mesh_source *f)
{
    const jt_mat3 *m = &f->frame_from_file;
    if (a->json) {
        printf(", \"scale\": %.17g, \"frame_from_file\": [[%g, %g, %g], [%g, %g, %g], "
               "[%g, %g, %g]]", f->scale, m->m[0][0], m->m[0][1], m->m[0][2], m->m[1][0],
               m->m[1][1], m->m[1][2], m->m[2][0], m->m[2][1], m->m[2][2]);
        return;
    }
    printf("  frame: %.9g m per file unit%s%s%s; the box, parts and masses below are in the "
           "case's frame (x forward, y right, z down)\n", f->scale,
           a->axes != NULL ? ", the file's x, y, z pointing " : "",
           a->axes != NULL ? a->axes : "", jt_mat3_det(*m) < 0 ? " (a reflection)" : "");
}

static void print_report_json(const jt_mesh *m, const part_choice *c, const mesh_args *a,
                              const jt_mesh_source *frame)
{
    const jt_mesh_report *r = jt_mesh_get_report(m);
    printf("{\"file\": ");
    cli_json_string(a->file);
    if (frame != NULL) {
        print_frame(a, frame);
    }
    printf(", \"triangles\": %d, \"vertices\": %d, \"degenerate\": %d, "
           "\"open_edges\": %d, \"nonmanifold_edges\": %d, \"misoriented_edges\": %d, "
           "\"largest_extent\": %.17g, \"units_suspect\": %s, \"bbox_min\": ",
           r->triangles, r->vertices, r->degenerate, r->open_edges, r->nonmanifold_edges,
           r->misoriented_edges, r->largest_extent, r->units_suspect ? "true" : "false");
    vec_text(stdout, r->bbox_min, true);
    printf(", \"bbox_max\": ");
    vec_text(stdout, r->bbox_max, true);
    printf(",\n  \"parts\": [\n");
    for (int i = 0; i < r->parts; i++) {
        print_part(jt_mesh_get_part(m, i), c != NULL ? &c[i] : NULL, a);
        printf(i + 1 < r->parts ? ",\n" : "\n");
    }
    printf("  ]");
    if (c != NULL) {
        print_selection(m, c, true);
    }
}

static void print_report(const jt_mesh *m, const part_choice *c, const mesh_args *a,
                         const jt_mesh_source *frame)
{
    bool framed = a->axes != NULL || a->units != NULL;
    if (a->json) {
        print_report_json(m, c, a, framed ? frame : NULL);
        return;
    }
    const jt_mesh_report *r = jt_mesh_get_report(m);
    printf("%s: %d triangles, %d vertices, %d parts\n", a->file, r->triangles, r->vertices,
           r->parts);
    if (framed) {
        print_frame(a, frame);
    }
    printf("  box ");
    vec_text(stdout, r->bbox_min, false);
    printf(" to ");
    vec_text(stdout, r->bbox_max, false);
    printf(" m, largest extent %.6g m%s\n", r->largest_extent,
           r->units_suspect ? " (outside 0.1-100 m: check the units)" : "");
    for (int i = 0; i < r->parts; i++) {
        print_part(jt_mesh_get_part(m, i), c != NULL ? &c[i] : NULL, a);
    }
    print_thin_shells(m);
    if (c != NULL) {
        print_selection(m, c, false);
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

/* The file with the options' frame (scale, axes) and, with patterns, their selection. */
static jt_mesh_source source_of(const mesh_args *a, const jt_mesh_source *frame, bool patterns)
{
    return (jt_mesh_source){.path = a->file, .scale = frame->scale,
                            .transform = frame->transform,
                            .frame_from_file = frame->frame_from_file, .origin = frame->origin,
                            .include = patterns ? a->include : NULL,
                            .n_include = patterns ? a->n_include : 0,
                            .exclude = patterns ? a->exclude : NULL,
                            .n_exclude = patterns ? a->n_exclude : 0};
}

/* Each part's choice under the patterns; a pattern that selects nothing is the command line's
 * fault (exit 2), named by its option. */
static jt_status choose_parts(const jt_mesh *m, const mesh_args *a, const jt_mesh_source *frame,
                              part_choice **out, jt_error *err)
{
    jt_mesh_source src = source_of(a, frame, true);
    jt_status st = jt_mesh_check_patterns(&src, m, err);
    if (st != JT_OK) {
        if (st == JT_ERR_INPUT) {
            bool inc = strncmp(err->field, "include", 7) == 0;
            snprintf(err->field, sizeof err->field, "%s", inc ? "--include" : "--exclude");
            err->status = JT_ERR_USAGE;
        }
        return err->status;
    }
    int np = jt_mesh_part_count(m);
    *out = calloc((size_t)np, sizeof **out);
    if (*out == NULL) {
        return jt_fail(err, JT_ERR_NOMEM, "", 0, "", "no memory");
    }
    for (int i = 0; i < np; i++) {
        part_choice *c = &(*out)[i];
        c->selected = jt_mesh_source_selects(&src, jt_mesh_get_part(m, i)->name, &c->include,
                                             &c->exclude);
    }
    return JT_OK;
}

/* The mass properties, of the selected parts when there are patterns (loaded again with them,
 * as a case would). */
static jt_status mass_of(const jt_mesh *m, const mesh_args *a, const jt_mesh_opts *opts,
                         const jt_mesh_source *frame, double mass, double density,
                         jt_solid_props *p, jt_error *err)
{
    if (a->n_include == 0 && a->n_exclude == 0) {
        return jt_mesh_mass_props(m, mass, density, &opts->sink, p, err);
    }
    jt_mesh *sel = NULL;
    jt_mesh_source src = source_of(a, frame, true);
    jt_mesh_opts quiet = *opts; /* its warnings were given on the whole file */
    quiet.sink = (jt_sink){0};
    jt_status st = jt_mesh_load_sources(&src, 1, &quiet, &sel, err);
    st = st == JT_OK ? jt_mesh_mass_props(sel, mass, density, &opts->sink, p, err) : st;
    jt_mesh_destroy(sel);
    return st;
}

static jt_status run_info(const mesh_args *a, jt_error *err)
{
    jt_units *u = NULL;
    jt_mesh *m = NULL;
    part_choice *choice = NULL;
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
    jt_mesh_source frame = {.scale = opts.scale, .frame_from_file = jt_mat3_identity()};
    st = st == JT_OK ? read_entry_frame(a, u, &opts.sink, &frame, err) : st;
    jt_mesh_source all = source_of(a, &frame, false);
    st = st == JT_OK ? jt_mesh_load_sources(&all, 1, &opts, &m, err) : st;
    st = st == JT_OK && a->parts ? choose_parts(m, a, &frame, &choice, err) : st;
    jt_solid_props p;
    bool want_mass = a->mass != NULL || a->density != NULL;
    st = st == JT_OK && want_mass ? mass_of(m, a, &opts, &frame, mass, density, &p, err) : st;
    if (st == JT_OK) {
        print_report(m, choice, a, &frame);
        if (want_mass) {
            print_mass(&p, a->json);
        }
        printf(a->json ? "\n}\n" : "");
    }
    free(choice);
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
