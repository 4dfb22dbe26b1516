/* Trims the built-in Ramasamy case through the C API, as a C user would,
 * checks torque balance and total thrust, and prints the scalar results
 * (%.17g) and the JSON for tests/it/capi.rs to compare with the CLI.
 *
 * usage: trim_ramasamy CT Z_OVER_D  → stdout: "key value" lines, then the JSON
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "coax_bemt.h"

static int fail(const char *what, int code) {
    fprintf(stderr, "%s failed (%d): %s\n", what, code, coax_last_error());
    return 1;
}

int main(int argc, char **argv) {
    if (argc != 3) {
        fprintf(stderr, "usage: %s CT Z_OVER_D\n", argv[0]);
        return 2;
    }
    double ct = atof(argv[1]), z = atof(argv[2]);
    uint64_t c;
    int rc = coax_case_builtin("ramasamy", &c);
    if (rc != COAX_OK) return fail("coax_case_builtin", rc);

    CoaxTrimResult r;
    rc = coax_trim(c, ct, z, &r);
    if (rc != COAX_OK) return fail("coax_trim", rc);
    if (fabs(r.upper.cp - r.lower.cp) > 1e-8) {
        fprintf(stderr, "torque not balanced: %g vs %g\n", r.upper.cp, r.lower.cp);
        return 1;
    }
    if (fabs(r.upper.ct + r.lower.ct - ct) > 1e-8) {
        fprintf(stderr, "thrust not trimmed: %g\n", r.upper.ct + r.lower.ct);
        return 1;
    }
    printf("theta_upper_deg %.17g\n", r.upper.collective_deg);
    printf("theta_lower_deg %.17g\n", r.lower.collective_deg);
    printf("ct_upper %.17g\nct_lower %.17g\n", r.upper.ct, r.lower.ct);
    printf("cp_upper %.17g\ncp_lower %.17g\n", r.upper.cp, r.lower.cp);
    printf("ku %.17g\n", r.ku);
    if (!(r.undefined & COAX_UNDEFINED_FM_COAX_EQ23)) printf("fm_coax_eq23 %.17g\n", r.fm_coax_eq23);
    if (!(r.undefined & COAX_UNDEFINED_KAPPA_INT)) printf("kappa_int %.17g\n", r.kappa_int);

    /* Errors are codes and messages, never crashes. */
    CoaxTrimResult dummy;
    if (coax_trim(c, -1.0, z, &dummy) != COAX_ERROR_INPUT) return fail("negative C_T not rejected", -1);
    if (coax_trim(c + 1000, ct, z, &dummy) != COAX_ERROR_HANDLE) return fail("bad handle not rejected", -1);
    if (coax_trim(c, ct, z, NULL) != COAX_ERROR_NULL) return fail("NULL output not rejected", -1);
    uint64_t other;
    if (coax_case_builtin("\xff\xfe", &other) != COAX_ERROR_UTF8) return fail("non-UTF-8 not rejected", -1);
    if (coax_case_from_toml("[rotor]\nblades = 0\n", NULL, &other) != COAX_ERROR_INPUT)
        return fail("invalid case not rejected", -1);
    if (strstr(coax_last_error(), "operating") == NULL && strstr(coax_last_error(), "blades") == NULL)
        return fail("error message names no field", -1);

    /* The built-in case's Z/d list at this C_T, sized by a first call. */
    size_t count = 0;
    if (coax_sweep(c, ct, NULL, 0, &count) != COAX_OK || count < 2) return fail("sizing coax_sweep", -1);
    CoaxTrimResult one_slot;
    if (coax_sweep(c, ct, &one_slot, 1, &count) != COAX_ERROR_INPUT) return fail("a too small buffer not rejected", -1);
    CoaxTrimResult *points = malloc(count * sizeof *points);
    if (!points) return 1;
    rc = coax_sweep(c, ct, points, count, &count);
    if (rc != COAX_OK) return fail("coax_sweep", rc);
    for (size_t i = 0; i < count; i++) {
        if (fabs(points[i].upper.cp - points[i].lower.cp) > 1e-8 ||
            fabs(points[i].upper.ct + points[i].lower.ct - ct) > 1e-8) {
            fprintf(stderr, "sweep point %zu not trimmed\n", i);
            return 1;
        }
    }
    printf("sweep_points %zu\n", count);
    free(points);
    CoaxSingleResult one;
    rc = coax_single_at_thrust(c, 0.007, &one);
    if (rc != COAX_OK) return fail("coax_single_at_thrust", rc);
    if (fabs(one.ct - 0.007) > 1e-8) return fail("single rotor not trimmed", -1);

    char *json = NULL;
    rc = coax_trim_json(c, ct, z, &json);
    if (rc != COAX_OK) return fail("coax_trim_json", rc);
    printf("%s\n", json);
    if (coax_string_free(json) != COAX_OK) return fail("coax_string_free", -1);
    if (coax_string_free(json) != COAX_ERROR_HANDLE) return fail("double free not refused", -1);
    if (coax_case_free(c) != COAX_OK) return fail("coax_case_free", -1);
    return 0;
}
