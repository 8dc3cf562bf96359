/* The flight-state options shared by trim and drop: --V --R --S --T --A --H with unit strings. */
#include "cli.h"

#include "jettison/atmosphere.h"
#include "jettison/helicopter.h"
#include "jettison/units.h"

#include <stdio.h>
#include <string.h>

cli_flight cli_flight_defaults(void)
{
    return (cli_flight){.r = "0", .s = "0", .t = "ISA", .a = "0"};
}

int cli_flight_option(cli_args *a, const char *arg, cli_flight *f)
{
    const char *names[] = {"--V", "--R",         "--S",    "--T", "--A",
                           "--H", "--turn-rate", "--bank", "--n"};
    const char **slots[] = {&f->v, &f->r,         &f->s,    &f->t, &f->a,
                            &f->h, &f->turn_rate, &f->bank, &f->n};
    const char *v = NULL;
    for (int i = 0; i < 9; i++) {
        int r = cli_option(a, arg, names[i], &v);
        if (r == 1) {
            *slots[i] = v;
        }
        if (r != 0) {
            return r;
        }
    }
    return 0;
}

/* What no steady pull-up or push-over has: n <= 0, no forward speed, a turn as well. */
static jt_status check_load(const jt_trim_query *q, const char **field, jt_error *err)
{
    double n = 1 + q->delta_n;
    const char *why = !(n > 0)            ? "expected a load factor n > 0"
                      : q->delta_n == 0   ? NULL
                      : !(q->V > 0)       ? "a pull-up or push-over needs forward speed (--V > 0)"
                      : q->turn_rate != 0 ? "a pull-up or push-over in a turn is no steady "
                                            "manoeuvre: give --n 1 with a turn"
                                          : NULL;
    if (why == NULL) {
        return JT_OK;
    }
    *field = "--n";
    return jt_fail(err, JT_ERR_USAGE, "", 0, "", "n %g: %s", n, why);
}

/* --turn-rate or --bank (one of them) and --n into q (SI); *field names a bad one. */
static jt_status manoeuvre(const jt_units *u, const cli_flight *f, jt_trim_query *q,
                           const char **field, jt_error *err)
{
    jt_status st = JT_OK;
    double n = 1, bank = 0;
    if (f->turn_rate != NULL && f->bank != NULL) {
        *field = "--bank";
        return jt_fail(err, JT_ERR_USAGE, "", 0, "", "give --turn-rate or --bank, not both");
    }
    if (f->turn_rate != NULL) {
        *field = "--turn-rate";
        st = jt_units_parse(u, f->turn_rate, "rad/s", "deg/s", &q->turn_rate, err);
    }
    if (st == JT_OK && f->bank != NULL) {
        *field = "--bank";
        st = jt_units_parse(u, f->bank, "rad", "deg", &bank, err);
        st = st == JT_OK ? jt_bank_turn_rate(bank, q->V, &q->turn_rate, err) : st;
    }
    if (st == JT_OK && f->n != NULL) {
        *field = "--n";
        st = jt_units_parse(u, f->n, "1", "1", &n, err);
        q->delta_n = n - 1;
    }
    return st == JT_OK ? check_load(q, field, err) : st;
}

jt_status cli_flight_state(const jt_units *u, const cli_flight *f, jt_trim_query *q, jt_error *err)
{
    jt_temperature_spec ts;
    jt_status st = jt_units_parse(u, f->v, "m/s", "kt", &q->V, err);
    const char *field = "--V";
    if (st == JT_OK && (st = jt_units_parse(u, f->r, "m/s", "ft/min", &q->R, err)) != JT_OK) {
        field = "--R";
    }
    if (st == JT_OK && (st = jt_units_parse(u, f->s, "rad", "deg", &q->S, err)) != JT_OK) {
        field = "--S";
    }
    if (st == JT_OK && (st = jt_units_parse(u, f->a, "m", "ft", &q->altitude, err)) != JT_OK) {
        field = "--A";
    }
    if (st == JT_OK && (st = jt_units_parse_temperature(u, f->t, &ts, err)) != JT_OK) {
        field = "--T";
    }
    if (st == JT_OK && f->h != NULL) {
        q->ground = true;
        if ((st = jt_units_parse(u, f->h, "m", "ft", &q->height, err)) == JT_OK &&
            !(q->height > 0)) {
            st = jt_fail(err, JT_ERR_USAGE, "", 0, "--H",
                         "expected a height above the ground > 0, found '%s'", f->h);
        }
        field = "--H";
    }
    if (st == JT_OK) {
        st = manoeuvre(u, f, q, &field, err);
    }
    if (st != JT_OK) {
        err->status = JT_ERR_USAGE;
        snprintf(err->field, sizeof err->field, "%s", field);
        return st;
    }
    q->dt = ts.isa_offset ? ts.value : jt_atmosphere_offset(q->altitude, ts.value);
    return JT_OK;
}
