/* jettison trim CASE.yaml --V ... --R ... --S ... --T ... --A ... [--turn-rate ... | --bank ...]
 * [--n ...] [--autorotation] [--json] */
#include "cli.h"

#include "jettison/atmosphere.h"
#include "jettison/config.h"
#include "jettison/drop.h"
#include "jettison/helicopter.h"
#include "jettison/units.h"

#include <math.h>
#include <string.h>

static const char trim_help[] =
    "Usage: jettison trim CASE.yaml --V SPEED [--R RATE] [--S ANGLE] [--T TEMP] [--A ALT]\n"
    "                     [--H HEIGHT] [--turn-rate RATE | --bank ANGLE] [--n LOAD]\n"
    "                     [--autorotation] [--json]\n"
    "\n"
    "Trims the helicopter of CASE.yaml in steady flight (straight, or one of Padfield's steady\n"
    "manoeuvres: a turn, a pull-up or push-over) and prints the controls,\n"
    "attitudes, rotor inflow, flapping, thrust and power (docs/helicopter.md). CASE.yaml has a\n"
    "'helicopter:' section {data: HELI.yaml} (the built-in Padfield Level-1 model) or\n"
    "{trim_table: TRIMS.csv} (trims from your own tool, interpolated); a helicopter data file\n"
    "(data/helicopters/*.yaml) may be given directly. A case with a 'store:' section is\n"
    "trimmed carrying it (and its helicopter.stores), as a run trims it.\n"
    "\n"
    "  --V  horizontal airspeed        (e.g. 80kt, 41 m/s; a bare number is kt)\n"
    "  --R  rate of descent, + down    (e.g. 500ft/min, -2.5 m/s; bare: ft/min; default 0)\n"
    "  --S  sideslip, + wind from the right (e.g. 5deg; bare: deg; default 0)\n"
    "  --T  temperature: ISA, ISA+15, ISA-10, 288.15 K, 15 degC (bare: degC; default ISA)\n"
    "  --A  geopotential altitude      (e.g. 5000ft, 1500 m; bare: ft; default 0)\n"
    "  --H  height of the c.g. above the ground (e.g. 20ft, 6 m; bare: ft; default: no\n"
    "       ground): the main rotor in ground effect\n"
    "  --turn-rate  heading rate of a turn, + right (e.g. 6deg/s; bare: deg/s; default 0;\n"
    "       in hover: a pirouette)\n"
    "  --bank  bank angle of a coordinated level turn, + right: the turn rate g tan(bank) / V\n"
    "       (e.g. 30deg; bare: deg); the trim solves its own bank at that rate\n"
    "  --n  load factor of a pull-up (> 1) or push-over (< 1), > 0; needs V > 0 and no turn\n"
    "       (default 1)\n"
    "  --autorotation  find the rate of descent at which the rotors need no power (main and\n"
    "       tail rotor together) at this V, S, T, A, and print it with its trim; no --R\n"
    "\n"
    "Angles are printed in degrees. 'validity' lists why the state lies outside a model's\n"
    "range (e.g. negative-power: beyond autorotation; vortex-ring); the trim still stands.\n"
    "Exit code 5 when the trim does not converge (the message names the largest residual and\n"
    "the flight state) or --autorotation finds no power-off descent (it names the powers at\n"
    "the ends of its search).\n";

typedef struct trim_args {
    const char *path;
    cli_flight flight;
    bool json, autorotation, r_given;
} trim_args;

static int parse_args(int argc, char **argv, trim_args *c)
{
    cli_args a = {.argc = argc, .i = 1, .argv = argv, .command = "trim"};
    const char *arg;
    *c = (trim_args){.flight = cli_flight_defaults()};
    while (cli_next(&a, &arg)) {
        if (cli_is_help(arg)) {
            fputs(trim_help, stdout);
            return -1;
        }
        c->r_given = c->r_given || strcmp(arg, "--R") == 0 || strncmp(arg, "--R=", 4) == 0;
        int r = cli_flight_option(&a, arg, &c->flight);
        if (r == -1) {
            return cli_usage_error("trim", "option %s needs a value", arg);
        }
        if (r == 1) {
            continue;
        }
        if (strcmp(arg, "--json") == 0) {
            c->json = true;
        } else if (strcmp(arg, "--autorotation") == 0) {
            c->autorotation = true;
        } else if (cli_positional(&a, arg, &c->path) != EXIT_OK) {
            return EXIT_USAGE;
        }
    }
    if (c->path == NULL || c->flight.v == NULL) {
        return cli_usage_error("trim", "expected CASE.yaml and --V SPEED");
    }
    bool turn = c->flight.turn_rate != NULL || c->flight.bank != NULL || c->flight.n != NULL;
    if (c->autorotation && turn) {
        return cli_usage_error("trim", "--autorotation is straight 1 g flight: give no "
                                       "--turn-rate, --bank or --n");
    }
    if (c->autorotation && c->r_given) {
        return cli_usage_error("trim", "--autorotation finds the rate of descent: give no --R");
    }
    return EXIT_OK;
}

/* JSON has no NaN: a value the source does not give (a table's missing column) is null. */
static void jnum(const char *key, double v, bool first)
{
    printf(first ? "{" : ", ");
    if (isfinite(v)) {
        printf("\"%s\": %.17g", key, v);
    } else {
        printf("\"%s\": null", key);
    }
}

/* What the trim carried: the total mass and its c.g. from the reference point (NaN for a trim
 * table, which does not say). */
typedef struct trim_load {
    double mass;
    jt_vec3 cg_heli;
    int stores;
} trim_load;

/* The trim's validity list as a JSON array of names. */
static void print_validity_json(unsigned flags)
{
    printf(", \"validity\": [");
    for (int id = 0, n = 0; id < JT_VALIDITY_COUNT; id++) {
        if (flags & (1u << (unsigned)id)) {
            fputs(n++ > 0 ? ", " : "", stdout);
            cli_json_string(jt_validity_name(id));
        }
    }
    printf("]");
}

static void print_json(const jt_trim_query *q, const jt_trim *t, double rho, const trim_load *l,
                       bool autorotation)
{
    const double d = 180 / 3.14159265358979323846;
    const struct {
        const char *key;
        double v;
    } f[] = {{"mass_kg", l->mass},
             {"cg_x", l->cg_heli.x},
             {"cg_y", l->cg_heli.y},
             {"cg_z", l->cg_heli.z},
             {"stores", l->stores},
             {"V", q->V},
             {"R", q->R},
             {"S_deg", q->S * d},
             {"dT", q->dt},
             {"A", q->altitude},
             {"turn_rate_deg_s", q->turn_rate * d},
             {"n", 1 + q->delta_n},
             {"p_deg_s", t->omega_heli.x * d},
             {"q_deg_s", t->omega_heli.y * d},
             {"r_deg_s", t->omega_heli.z * d},
             {"density", rho},
             {"theta0_deg", t->x.theta0 * d},
             {"theta1s_deg", t->x.theta1s * d},
             {"theta1c_deg", t->x.theta1c * d},
             {"theta0t_deg", t->x.theta0t * d},
             {"theta_deg", t->x.theta * d},
             {"phi_deg", t->x.phi * d},
             {"psi_deg", t->psi * d},
             {"u", t->v_heli.x},
             {"v", t->v_heli.y},
             {"w", t->v_heli.z},
             {"alpha_fus_deg", t->alpha_fus * d},
             {"lambda0", t->lambda0},
             {"vi", t->v_i},
             {"mu", t->mu},
             {"mu_z", t->mu_z},
             {"chi_deg", t->chi * d},
             {"v_flow", t->v_flow},
             {"beta0_deg", t->beta0 * d},
             {"beta1c_deg", t->beta1c * d},
             {"beta1s_deg", t->beta1s * d},
             {"thrust", t->thrust},
             {"ct", t->ct},
             {"thrust_tail", t->thrust_tail},
             {"vi_tail", t->v_i_tail},
             {"power", t->power},
             {"power_main", t->power_main},
             {"power_tail", t->power_tail},
             {"force_residual", t->force_residual},
             {"moment_residual", t->moment_residual},
             {"iterations", t->iterations}};
    for (size_t i = 0; i < sizeof f / sizeof f[0]; i++) {
        jnum(f[i].key, f[i].v, i == 0);
    }
    printf(", \"inflow\": ");
    cli_json_string(jt_inflow_state_name(t->inflow));
    printf(", \"autorotation\": %s", autorotation ? "true" : "false");
    print_validity_json(t->validity);
    printf("}\n");
}

static void print_text(const char *source, const jt_trim_query *q, const jt_trim *t, double rho,
                       const trim_load *l, bool autorotation)
{
    const double d = 180 / 3.14159265358979323846;
    printf("%s\n", source);
    if (isfinite(l->mass)) {
        printf("mass       %.1f kg with %d carried store%s, c.g. (%.4f, %.4f, %.4f) m from the "
               "data set's\n",
               l->mass, l->stores, l->stores == 1 ? "" : "s", l->cg_heli.x, l->cg_heli.y,
               l->cg_heli.z);
    }
    printf("flight     V %.2f m/s (%.1f kt)  R %.3f m/s  S %.2f deg  dT %.2f K  A %.1f m  "
           "rho %.4f kg/m3\n",
           q->V, q->V * 3600 / 1852, q->R, q->S * d, q->dt, q->altitude, rho);
    if (q->turn_rate != 0 || q->delta_n != 0) {
        printf("manoeuvre  turn rate %.3f deg/s  n %.4f  rates p %.3f  q %.3f  r %.3f deg/s\n",
               q->turn_rate * d, 1 + q->delta_n, t->omega_heli.x * d, t->omega_heli.y * d,
               t->omega_heli.z * d);
    }
    printf("controls   theta0 %.3f  theta1s %.3f  theta1c %.3f  theta0T %.3f deg\n",
           t->x.theta0 * d, t->x.theta1s * d, t->x.theta1c * d, t->x.theta0t * d);
    printf("attitude   theta %.3f  phi %.3f  psi %.3f deg (heading from the air's track)\n",
           t->x.theta * d, t->x.phi * d, t->psi * d);
    printf("velocity   u %.3f  v %.3f  w %.3f m/s (body axes)  alpha_fus %.3f deg\n", t->v_heli.x,
           t->v_heli.y, t->v_heli.z, t->alpha_fus * d);
    if (autorotation) {
        printf("autorot.   R %.3f m/s (%.0f ft/min): no shaft power at V %.1f kt (the main "
               "rotor's %.1f kW drives the tail rotor)\n",
               q->R, q->R / 0.00508, q->V * 3600 / 1852, t->power_main / 1e3);
    }
    printf("inflow     lambda0 %.5f  v_i %.3f m/s  mu %.4f  mu_z %.4f  chi %.2f deg\n", t->lambda0,
           t->v_i, t->mu, t->mu_z, t->chi * d);
    bool table = !isfinite(t->power); /* a trim table's: no rotor model behind it */
    if (table) {
        printf("           %s (from the table's chi)\n", jt_inflow_state_name(t->inflow));
    } else {
        printf("           %s: the air goes %s through the disc at %.3f m/s\n",
               jt_inflow_state_name(t->inflow), t->v_flow < 0 ? "up" : "down", fabs(t->v_flow));
    }
    printf("flapping   beta0 %.3f  beta1c %.3f  beta1s %.3f deg (shaft axes)\n", t->beta0 * d,
           t->beta1c * d, t->beta1s * d);
    printf("rotors     T %.0f N  CT %.5f  T_tail %.0f N  power %.1f kW (main %.1f, tail %.1f)\n",
           t->thrust, t->ct, t->thrust_tail, t->power / 1e3, t->power_main / 1e3,
           t->power_tail / 1e3);
    printf("residuals  force %.2g N  moment %.2g N m  after %d iterations\n", t->force_residual,
           t->moment_residual, t->iterations);
    char v[512];
    (void)jt_validity_format(t->validity, v, sizeof v);
    printf("validity   %s\n", t->validity ? v
                              : table     ? "not known (a trim table)"
                                          : "within every model's range");
}

/* The case's helicopter as a run trims it: carrying the case's store when it has one. */
static jt_status load_helicopter(const char *path, const jt_units *u, jt_heli_case *hc,
                                 jt_error *err)
{
    jt_cfg *cfg = NULL;
    jt_status st = jt_cfg_load(path, &cfg, err);
    if (st == JT_OK && jt_cfg_get(jt_cfg_root(cfg), "store") != NULL) {
        st = jt_drop_case_load_helicopter(cfg, u, hc, err);
    } else if (st == JT_OK) {
        st = jt_heli_case_load_cfg(cfg, u, hc, err);
    }
    jt_cfg_destroy(cfg);
    return st;
}

static trim_load loaded_mass(const jt_heli_case *hc)
{
    trim_load l = {NAN, {NAN, NAN, NAN}, 0};
    jt_mass_props mp;
    if (!hc->is_table && jt_heli_mass_props(&hc->heli, -1, &mp, NULL) == JT_OK) {
        l = (trim_load){mp.mass, mp.cg_body, hc->heli.n_stores};
    }
    return l;
}

/* The power-off descent at q's V, S and air: q->R becomes the rate found. */
static jt_status autorotation(const jt_heli_case *hc, jt_trim_query *q, double density, jt_trim *t,
                              jt_error *err)
{
    if (hc->is_table) {
        return jt_fail(err, JT_ERR_USAGE, hc->source, 0, "--autorotation",
                       "a trim table gives no power: --autorotation needs the built-in model "
                       "(helicopter: {data: HELI.yaml})");
    }
    jt_flight f = {
        .V = q->V, .R = 0, .S = q->S, .density = density, .ground = q->ground, .height = q->height};
    jt_status st = jt_trim_autorotation(&hc->heli, &f, NULL, &q->R, t, err);
    if (st != JT_OK && err != NULL) {
        (void)jt_error_locate(err, hc->source, 0, "");
    }
    return st;
}

int cmd_trim(int argc, char **argv)
{
    trim_args c;
    int rc = parse_args(argc, argv, &c);
    if (rc != EXIT_OK) {
        return rc < 0 ? EXIT_OK : rc;
    }
    jt_error err = {0};
    jt_units *u = NULL;
    jt_heli_case hc = {0};
    jt_trim_query q = {0};
    jt_trim t;
    jt_air air = {0};
    jt_status st = jt_units_create(&u, &err);
    if (st == JT_OK) {
        st = cli_flight_state(u, &c.flight, &q, &err);
    }
    if (st == JT_OK) {
        st = load_helicopter(c.path, u, &hc, &err);
    }
    if (st == JT_OK) {
        cli_warn_outside(c.path);
    }
    if (st == JT_OK) {
        st = jt_atmosphere(q.altitude, q.dt, &air, &err);
    }
    if (st == JT_OK && c.autorotation) {
        st = autorotation(&hc, &q, air.density, &t, &err);
    } else if (st == JT_OK) {
        st = jt_heli_case_trim(&hc, &q, NULL, &t, &err);
    }
    trim_load l = loaded_mass(&hc);
    if (st == JT_OK && c.json) {
        print_json(&q, &t, air.density, &l, c.autorotation);
    } else if (st == JT_OK) {
        print_text(hc.source, &q, &t, air.density, &l, c.autorotation);
    }
    jt_heli_case_free(&hc);
    jt_units_destroy(u);
    return st == JT_OK ? EXIT_OK : cli_report(&err);
}
