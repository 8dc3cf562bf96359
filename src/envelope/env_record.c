/* run.json: the small machine-readable record of a run (inputs' hashes, program version,
 * counts, wall times), beside the summaries. */
#define _POSIX_C_SOURCE 200809L
#include "envelope/env_run.h"

#include "core/util.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static void json_string(FILE *fp, const char *s)
{
    fputc('"', fp);
    for (const unsigned char *p = (const unsigned char *)s; *p != '\0'; p++) {
        if (*p == '"' || *p == '\\') {
            fprintf(fp, "\\%c", *p);
        } else if (*p < 0x20) {
            fprintf(fp, "\\u%04x", *p);
        } else {
            fputc(*p, fp);
        }
    }
    fputc('"', fp);
}

static void write_inputs(FILE *fp, const env_inputs *in)
{
    fprintf(fp, "  \"inputs\": [");
    for (int i = 0; i < in->n; i++) {
        fprintf(fp, "%s\n    {\"path\": ", i > 0 ? "," : "");
        json_string(fp, in->file[i].path);
        fprintf(fp, ", \"sha256\": \"%s\", \"outside_case_folder\": %s}", in->file[i].hash,
                in->file[i].outside ? "true" : "false");
    }
    fprintf(fp, "\n  ],\n");
}

/* The series' sampling (docs/uncertainty.md): what N samples can show, and each parameter. */
static void write_sampling(FILE *fp, const env_series *ser)
{
    if (ser->n_samples == 0) {
        return;
    }
    double low, high;
    jt_uq_clopper_pearson(0, ser->n_samples, 0.95, &low, &high, NULL);
    fprintf(fp, ",\n     \"uncertainty\": {\"samples\": %d, \"seed\": %llu, "
                "\"sampling\": \"latin-hypercube\", \"confidence\": 0.95, "
                "\"p_collision_high_when_none\": %.6g, \"parameters\": [",
            ser->n_samples, (unsigned long long)jt_uq_seed(ser->uq), high);
    for (int k = 0; k < jt_uq_parameters(ser->uq); k++) {
        char d[256];
        jt_uq_describe(ser->uq, k, d, sizeof d);
        fprintf(fp, "%s\n       {\"key\": ", k > 0 ? "," : "");
        json_string(fp, jt_uq_key(ser->uq, k));
        fprintf(fp, ", \"unit\": ");
        json_string(fp, jt_uq_unit(ser->uq, k));
        fprintf(fp, ", \"samples_file_unit\": ");
        json_string(fp, ser->si_unit[k]);
        char nom[40];
        fprintf(fp, ", \"nominal\": %s, \"draws\": %s}",
                jt_format_exact(jt_uq_nominal(ser->uq, k), nom, sizeof nom), d);
    }
    fprintf(fp, "]}");
}

static void write_series(FILE *fp, const jt_run *r, const env_counts *c)
{
    fprintf(fp, "  \"series\": [");
    for (int s = 0; s < r->e->n_series; s++) {
        const env_series *ser = &r->e->series[s];
        fprintf(fp, "%s\n    {\"name\": ", s > 0 ? "," : "");
        json_string(fp, ser->name);
        fprintf(fp, ", \"states\": %d, \"clear\": %ld, \"margin\": %ld, \"collision\": %ld, "
                    "\"hang_up\": %ld, \"undetermined\": %ld, "
                    "\"failed\": %ld, \"pending\": %ld, \"extrapolated\": %ld, "
                    "\"trajectory_setup\": \"%s\", "
                    "\"clearance_setup\": \"%s\"",
                ser->n_states, c[s].clear, c[s].margin, c[s].collisions, c[s].hang_ups,
                c[s].undetermined, c[s].failed, c[s].pending, c[s].extrapolated, ser->sim_hash,
                ser->clear_hash);
        write_sampling(fp, ser);
        fputc('}', fp);
    }
    fprintf(fp, "\n  ],\n");
}

static void write_stats(FILE *fp, const jt_run_stats *st)
{
    fprintf(fp, "  \"states\": %ld, \"simulated\": %ld, \"cleared\": %ld, "
                "\"found_simulated\": %ld, \"found_cleared\": %ld,\n",
            st->states, st->simulated, st->cleared, st->skipped_simulate, st->skipped_clear);
    fprintf(fp, "  \"failed\": %ld, \"collisions\": %ld, \"margin_violations\": %ld, "
                "\"hang_ups\": %ld, \"undetermined\": %ld, \"clear\": %ld, "
                "\"pending\": %ld, \"extrapolated\": %ld,\n",
            st->failed, st->collisions, st->margin_violations, st->hang_ups, st->undetermined,
            st->clear, st->pending, st->extrapolated);
    fprintf(fp, "  \"threads\": %d, \"ranks\": %d,\n", st->threads, st->ranks);
    fprintf(fp, "  \"wall_time_s\": {\"simulate\": %.3f, \"clear\": %.3f, \"total\": %.3f}\n",
            st->wall_simulate, st->wall_clear, st->wall_total);
}

static jt_status write_json(const jt_run *r, const jt_run_stats *stats, const env_counts *c,
                            jt_error *err)
{
    char path[4096];
    bool main_set = strcmp(r->e->result_set, "main") == 0;
    if (!(main_set ? jt_pathf(path, sizeof path, "%s/run.json", r->dir)
                   : jt_pathf(path, sizeof path, "%s/%s/run.json", r->dir, r->e->result_set))) {
        return jt_fail(err, JT_ERR_USAGE, r->dir, 0, "", "run folder path too long");
    }
    jt_atomic_file f;
    jt_status st = jt_atomic_open(&f, path, err);
    if (st != JT_OK) {
        return st;
    }
    fprintf(f.fp, "{\n  \"program\": \"jettison\", \"version\": ");
    json_string(f.fp, jt_version());
    fprintf(f.fp, ", \"commit\": ");
    json_string(f.fp, jt_version_commit());
    fprintf(f.fp, ",\n  \"case\": ");
    json_string(f.fp, r->e->real_path);
    fprintf(f.fp, ",\n  \"result_set\": ");
    json_string(f.fp, r->e->result_set);
    fprintf(f.fp, ",\n  \"helicopter\": ");
    json_string(f.fp, r->e->helicopter);
    fprintf(f.fp, ",\n  \"database\": \"jettison.db\",\n");
    write_inputs(f.fp, &r->e->inputs);
    write_series(f.fp, r, c);
    write_stats(f.fp, stats);
    fprintf(f.fp, "}\n");
    return jt_atomic_commit(&f, err);
}

jt_status jt_run_write_outputs(jt_run *r, jt_run_stats *stats, jt_error *err)
{
    env_counts *c = calloc((size_t)r->e->n_series, sizeof *c);
    if (c == NULL) {
        return jt_fail(err, JT_ERR_NOMEM, "", 0, "", "no memory");
    }
    jt_status st = env_write_summaries(r, c, err);
    stats->states = stats->failed = stats->collisions = stats->margin_violations = 0;
    stats->pending = stats->extrapolated = stats->hang_ups = stats->undetermined = 0;
    stats->clear = 0;
    for (int s = 0; s < r->e->n_series; s++) {
        stats->states += r->e->series[s].n_states;
        stats->failed += c[s].failed;
        stats->collisions += c[s].collisions;
        stats->margin_violations += c[s].margin;
        stats->hang_ups += c[s].hang_ups;
        stats->undetermined += c[s].undetermined;
        stats->clear += c[s].clear;
        stats->pending += c[s].pending;
        stats->extrapolated += c[s].extrapolated;
    }
    st = st == JT_OK ? write_json(r, stats, c, err) : st;
    free(c);
    return st;
}
