/* What a case folder (jettison.case) or the mesh folder was written from: every setting, as
 * text, so that a setup or a run can tell a finished case from a stale one. Its own file, below
 * the setup (which writes the markers) and the case status (which compares them). */
#include "cfd/cfd_impl.h"

#include "core/util.h"

#include <stdarg.h>
#include <stdlib.h>
#include <string.h>

enum { TEXT_MAX = 1 << 16 };

void jt_cfd_append(char *buf, size_t size, const char *fmt, ...)
{
    size_t used = strlen(buf);
    if (used + 1 >= size) {
        return;
    }
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(buf + used, size - used, fmt, ap);
    va_end(ap);
}

static void append_commands(char *buf, size_t size, const char *what, const jt_cfd_commands *c)
{
    for (int i = 0; i < c->n; i++) {
        jt_cfd_append(buf, size, "%s:", what);
        for (int j = 0; j < c->cmd[i].argc; j++) {
            jt_cfd_append(buf, size, " %s", c->cmd[i].argv[j]);
        }
        jt_cfd_append(buf, size, "\n");
    }
}

char *jt_cfd_mesh_marker(const jt_cfd_job *job)
{
    char *m = calloc(1, TEXT_MAX);
    if (m != NULL) {
        jt_cfd_append(m, TEXT_MAX, "jettison mesh\ntemplate: %s\ntemplate_sha256: %s\n",
               job->template_dir, job->template_digest);
        append_commands(m, TEXT_MAX, "mesh", &job->mesh_commands);
    }
    return m;
}

char *jt_cfd_case_marker(const jt_cfd_job *job, int i)
{
    const jt_cfd_case_def *c = &job->cases[i];
    char *m = calloc(1, TEXT_MAX);
    if (m == NULL) {
        return NULL;
    }
    jt_cfd_append(m, TEXT_MAX, "jettison case %s\nalpha_deg: %.17g\nbeta_deg: %.17g\n", c->name,
           c->alpha_deg, c->beta_deg);
    jt_cfd_append(m, TEXT_MAX, "u_cfd: %.17g %.17g %.17g\ndensity: %.17g\n", c->u_cfd.x, c->u_cfd.y,
           c->u_cfd.z, job->density);
    jt_cfd_append(m, TEXT_MAX, "cofr: %.17g %.17g %.17g\nfarfield:", job->cofr_cfd.x,
           job->cofr_cfd.y, job->cofr_cfd.z);
    for (int k = 0; k < job->n_farfield; k++) { /* one patch: the marker as it always was */
        jt_cfd_append(m, TEXT_MAX, " %s", job->farfield[k]);
    }
    jt_cfd_append(m, TEXT_MAX, "\npatches:");
    for (int k = 0; k < job->n_patches; k++) {
        jt_cfd_append(m, TEXT_MAX, " %s", job->patches[k]);
    }
    jt_cfd_append(m, TEXT_MAX, "\nprobes:");
    for (int k = 0; k < job->n_probes; k++) {
        jt_vec3 p = job->probes_cfd[k];
        jt_cfd_append(m, TEXT_MAX, " (%.17g %.17g %.17g)", p.x, p.y, p.z);
    }
    jt_cfd_append(m, TEXT_MAX, "\niterations: %d\ntemplate: %s\ntemplate_sha256: %s\nmesh: %s\n",
           job->iterations, job->template_dir, job->template_digest, job->mesh_dir);
    append_commands(m, TEXT_MAX, "command", &job->commands);
    return m;
}
