/* Loading a 200k-triangle mesh: a UV sphere written as binary and as ASCII STL into a temporary
 * folder, loaded (assimp, welding, edge counts, report) and its mass properties computed. */
#define _POSIX_C_SOURCE 200809L
#include "bench_common.h"

#include "jettison/mesh.h"

#include <math.h>
#include <stdint.h>
#include <string.h>

enum { BANDS = 224, RUNS = 5 }; /* 4 n (n - 1) = 199808 triangles */

static void point(int i, int j, float p[3])
{
    const double pi = 3.14159265358979323846;
    double th = pi * i / BANDS, ph = pi * (j % (2 * BANDS)) / BANDS;
    double s = (i == 0 || i == BANDS) ? 0.0 : sin(th);
    p[0] = (float)(s * cos(ph));
    p[1] = (float)(s * sin(ph));
    p[2] = (float)(i == 0 ? 1.0 : i == BANDS ? -1.0 : cos(th));
}

static void facet(FILE *bin, FILE *txt, const float *a, const float *b, const float *c)
{
    static const float n[3] = {0, 0, 0};
    static const uint16_t attr = 0;
    fwrite(n, sizeof n, 1, bin);
    fwrite(a, sizeof(float), 3, bin);
    fwrite(b, sizeof(float), 3, bin);
    fwrite(c, sizeof(float), 3, bin);
    fwrite(&attr, sizeof attr, 1, bin);
    fprintf(txt, "facet normal 0 0 0\nouter loop\nvertex %.9g %.9g %.9g\nvertex %.9g %.9g %.9g\n"
                 "vertex %.9g %.9g %.9g\nendloop\nendfacet\n",
            a[0], a[1], a[2], b[0], b[1], b[2], c[0], c[1], c[2]);
}

static int write_sphere(const char *bin_path, const char *txt_path)
{
    FILE *bin = fopen(bin_path, "wb"), *txt = fopen(txt_path, "w");
    if (bin == NULL || txt == NULL) {
        return -1;
    }
    char header[80] = "bench_mesh sphere";
    uint32_t n = 4u * BANDS * (BANDS - 1);
    fwrite(header, sizeof header, 1, bin);
    fwrite(&n, sizeof n, 1, bin);
    fprintf(txt, "solid sphere\n");
    for (int i = 0; i < BANDS; i++) {
        for (int j = 0; j < 2 * BANDS; j++) {
            float a[3], b[3], c[3], d[3];
            point(i, j, a);
            point(i + 1, j, b);
            point(i + 1, j + 1, c);
            point(i, j + 1, d);
            if (i > 0) {
                facet(bin, txt, a, b, d);
            }
            if (i < BANDS - 1) {
                facet(bin, txt, b, c, d);
            }
        }
    }
    fprintf(txt, "endsolid sphere\n");
    return (fclose(bin) != 0) | (fclose(txt) != 0) ? -1 : 0;
}

static int time_load(const char *path, const char *label)
{
    double t_load[RUNS], t_mass[RUNS], med, min;
    int tris = 0;
    for (int r = 0; r < RUNS; r++) {
        jt_mesh *m = NULL;
        jt_error err = {0};
        double t0 = bench_now();
        if (jt_mesh_load(path, NULL, &m, &err) != JT_OK) {
            fprintf(stderr, "%s: %s\n", path, err.message);
            return 1;
        }
        double t1 = bench_now();
        jt_solid_props p;
        if (jt_mesh_mass_props(m, 1.0, 0, NULL, &p, &err) != JT_OK) {
            fprintf(stderr, "%s: %s\n", path, err.message);
            return 1;
        }
        t_load[r] = t1 - t0;
        t_mass[r] = bench_now() - t1;
        tris = jt_mesh_triangle_count(m);
        jt_mesh_destroy(m);
    }
    bench_stats(t_load, RUNS, &med, &min);
    printf("%-12s %d triangles: load median %.1f ms, min %.1f ms", label, tris, 1e3 * med,
           1e3 * min);
    bench_stats(t_mass, RUNS, &med, &min);
    printf("; mass properties median %.2f ms\n", 1e3 * med);
    return 0;
}

int main(void)
{
    bench_print_machine();
    char dir[512], bin[600], txt[600];
    bench_mkdtemp(dir, sizeof dir);
    snprintf(bin, sizeof bin, "%s/sphere_bin.stl", dir);
    snprintf(txt, sizeof txt, "%s/sphere_txt.stl", dir);
    int rc = write_sphere(bin, txt);
    rc = rc != 0 ? rc : time_load(bin, "binary STL");
    rc = rc != 0 ? rc : time_load(txt, "ASCII STL");
    remove(bin);
    remove(txt);
    rmdir(dir);
    return rc;
}
