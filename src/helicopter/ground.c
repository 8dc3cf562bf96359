/* The main rotor in ground effect (include/jettison/helicopter.h, docs/helicopter.md "Ground
 * effect"): Cheeseman & Bennett's image-source result, the factor on the induced velocity. */
#include "jettison/helicopter.h"

#include <math.h>

double jt_ground_effect_factor(double radius, double hub_height, double mu_over_lambda)
{
    if (!(hub_height > 0) || !isfinite(hub_height)) {
        return 1.0;
    }
    double q = radius / (4.0 * hub_height);
    double k = 1.0 - q * q / (1.0 + mu_over_lambda * mu_over_lambda);
    return k > 0.5 ? k : 0.5;
}
