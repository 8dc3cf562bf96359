/* A polar's grid as JSBSim function tables, one <function> per coefficient.
 *
 * JSBSim (the open-source flight dynamics model) reads 2-D tables as
 *   <table> <independentVar lookup="row">aero/alpha-deg</independentVar>
 *           <independentVar lookup="column">aero/beta-deg</independentVar>
 *           <tableData> beta breakpoints on the first line, then one line per alpha </tableData>
 * and interpolates them bilinearly, as jt_polar_lookup does, so the exported tables give the
 * same numbers inside the grid. JSBSim's alpha = atan2(w, u) and beta = asin(v / V) are
 * Jettison's (docs/frames.md); its body axes are x forward, y right, z down, like the store's.
 * The functions sit in an <aerodynamics> element, ready to be referenced from an aircraft's
 * <axis> definitions (each is a coefficient: the user multiplies by qbar and S_ref, and l_ref).
 * A difference-vector polar gives one function per component, aero/difference-vector/<name>/dvx
 * (dvy, dvz): the fuselage's (U - U_inf) / |U_inf| in helicopter body axes over the helicopter's
 * own aero/alpha-deg and aero/beta-deg; the user multiplies by the airspeed for a velocity.
 * Numbers are printed with %.17g, so the tables round-trip the grid to the bit; the file is
 * written through jt_atomic_open/commit. */
#include "core/util.h"
#include "polar/polar_impl.h"

#include <string.h>

/* A JSBSim property name may hold letters, digits, '_' and '-'; anything else becomes '_'. */
static void put_property_word(FILE *fp, const char *s)
{
    for (; *s != '\0'; s++) {
        char c = *s;
        bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                  c == '_' || c == '-';
        fputc(ok ? c : '_', fp);
    }
}

/* What component k of the polar is, for its <description>. */
static const char *meaning_of(const jt_polar *p, int k)
{
    static const char *const aero[JT_NCOEF] = {
        "force coefficient along x, positive forward, store body axes, about the moment "
        "reference point",
        "force coefficient along y, positive right, store body axes, about the moment reference "
        "point",
        "force coefficient along z, positive down, store body axes, about the moment reference "
        "point",
        "rolling moment coefficient, positive right side down, store body axes, about the moment "
        "reference point",
        "pitching moment coefficient, positive nose up, store body axes, about the moment "
        "reference point",
        "yawing moment coefficient, positive nose right, store body axes, about the moment "
        "reference point"};
    static const char *const flow[3] = {
        "difference vector (U - U_inf) / |U_inf| along x, positive forward, helicopter body axes",
        "difference vector (U - U_inf) / |U_inf| along y, positive right, helicopter body axes",
        "difference vector (U - U_inf) / |U_inf| along z, positive down, helicopter body axes"};
    return p->kind == JT_KIND_FLOW ? flow[k] : aero[k];
}

static void write_table(FILE *fp, const jt_polar *p, int k)
{
    const char *comp = jt_component_name(p->kind, k);
    fprintf(fp, "  <function name=\"aero/%s/",
            p->kind == JT_KIND_FLOW ? "difference-vector" : "coefficient");
    put_property_word(fp, p->name);
    fprintf(fp, "/%s\">\n    <description>", comp);
    jt_put_markup_text(fp, p->name);
    fprintf(fp, " %s: %s</description>\n", comp, meaning_of(p, k));
    fputs("    <table>\n"
          "      <independentVar lookup=\"row\">aero/alpha-deg</independentVar>\n"
          "      <independentVar lookup=\"column\">aero/beta-deg</independentVar>\n"
          "      <tableData>\n               ",
          fp);
    for (int j = 0; j < p->n_beta; j++) {
        fprintf(fp, " %.17g", p->beta_deg[j]);
    }
    fputc('\n', fp);
    for (int i = 0; i < p->n_alpha; i++) {
        fprintf(fp, "        %.17g", p->alpha_deg[i]);
        for (int j = 0; j < p->n_beta; j++) {
            fprintf(fp, " %.17g", p->values[k][i * p->n_beta + j]);
        }
        fputc('\n', fp);
    }
    fputs("      </tableData>\n    </table>\n  </function>\n", fp);
}

static void write_aero_head(FILE *fp, const jt_polar *p)
{
    fprintf(fp, "<!-- Jettison %s polar tables: coefficients in store body axes (x forward, y "
                "right, z down) about the moment reference point; alpha and beta in degrees. -->\n",
            p->version);
    fputs("<aerodynamics name=\"", fp);
    jt_put_markup_text(fp, p->name);
    fprintf(fp, "\" generator=\"jettison %s\" method=\"%s\" S_ref_m2=\"%.17g\" l_ref_m=\"%.17g\" "
                "moment_reference_cfd_m=\"%.17g %.17g %.17g\">\n",
            p->version, jt_interp_name(p->interp.method), p->area, p->length, p->ref_point_cfd.x,
            p->ref_point_cfd.y, p->ref_point_cfd.z);
}

/* A difference vector has no reference values; the kind says what the tables are. */
static void write_flow_head(FILE *fp, const jt_polar *p)
{
    fprintf(fp, "<!-- Jettison %s difference-vector tables: (U - U_inf) / |U_inf| in helicopter "
                "body axes (x forward, y right, z down); alpha and beta of the helicopter in "
                "degrees. -->\n",
            p->version);
    fputs("<aerodynamics name=\"", fp);
    jt_put_markup_text(fp, p->name);
    fprintf(fp, "\" generator=\"jettison %s\" method=\"%s\" kind=\"%s\">\n", p->version,
            jt_interp_name(p->interp.method), jt_kind_name(p->kind));
}

static void write_document(FILE *fp, const jt_polar *p)
{
    fputs("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n", fp);
    if (p->kind == JT_KIND_FLOW) {
        write_flow_head(fp, p);
    } else {
        write_aero_head(fp, p);
    }
    for (int k = 0; k < jt_polar_components(p); k++) {
        write_table(fp, p, k);
    }
    fputs("</aerodynamics>\n", fp);
}

jt_status jt_polar_export_jsbsim(const jt_polar *p, const char *path, jt_error *err)
{
    if (p == NULL || path == NULL) {
        return jt_fail(err, JT_ERR_USAGE, "", 0, "", "jt_polar_export_jsbsim: NULL argument");
    }
    jt_atomic_file f;
    jt_status st = jt_atomic_open(&f, path, err);
    if (st != JT_OK) {
        return st;
    }
    write_document(f.fp, p);
    return jt_atomic_commit(&f, err);
}
