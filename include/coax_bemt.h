/* coax-bemt C API (cargo feature `capi`).
 *
 * Build the shared library:
 *   cargo rustc --release --lib --features capi --crate-type cdylib
 * and link with -Ltarget/release -lcoax_bemt.
 *
 * Every function returns COAX_OK (0) or an error code; after an error,
 * coax_last_error() gives the message (valid until this thread's next call).
 * Cases are integer handles: a stale or freed handle is COAX_ERROR_HANDLE,
 * never undefined behaviour. Strings the library returns are freed with
 * coax_string_free (a double free is COAX_ERROR_HANDLE).
 *
 * Kept in sync with src/capi.rs by tests/capi.rs.
 */
#ifndef COAX_BEMT_H
#define COAX_BEMT_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

#define COAX_OK 0
#define COAX_ERROR_OUTPUT 1
#define COAX_ERROR_INPUT 2
#define COAX_ERROR_NO_CONVERGENCE 3
#define COAX_ERROR_NULL 4
#define COAX_ERROR_UTF8 5
#define COAX_ERROR_HANDLE 6
#define COAX_ERROR_PANIC 7

/* Bits of `undefined`: the value is 0 and has no meaning. */
#define COAX_UNDEFINED_THRUST_RATIO (1u << 0)
#define COAX_UNDEFINED_FM_COAX_EQ23 (1u << 1)
#define COAX_UNDEFINED_FM_COAX_EQ24 (1u << 2)
#define COAX_UNDEFINED_KAPPA_SEP (1u << 3)
#define COAX_UNDEFINED_KAPPA_INT (1u << 4)
#define COAX_UNDEFINED_KAPPA_UPPER (1u << 5)
#define COAX_UNDEFINED_KAPPA_LOWER (1u << 6)
#define COAX_UNDEFINED_FM_UPPER (1u << 7)
#define COAX_UNDEFINED_FM_LOWER (1u << 8)

/* One rotor of a trimmed point. */
typedef struct CoaxRotorResult {
    double collective_deg; /* pitch at 0.75 R, degrees */
    double ct;
    double cp;             /* = C_Q */
    double cp_induced;
    double cp_profile;
    double fm;
} CoaxRotorResult;

/* The scalar outputs of a trimmed point (the JSON form has everything). */
typedef struct CoaxTrimResult {
    double z_over_d;
    double ct_required;
    double climb_ratio;
    double ku;
    double kl;
    double thrust_ratio;   /* C_Tl / C_Tu */
    double fm_coax_eq23;
    double fm_coax_eq24;
    double kappa_sep;
    double kappa_int;
    double kappa_upper;
    double kappa_lower;
    double trim_residual;
    CoaxRotorResult upper;
    CoaxRotorResult lower;
    uint32_t trim_iterations;
    uint32_t coupling_sweeps;
    uint32_t solved_by;    /* 0 nested, 1 Newton, 2 Newton fallback, 3 not solved (coax_sweep), 4 nested fallback */
    uint32_t undefined;    /* COAX_UNDEFINED_* bits */
} CoaxTrimResult;

/* The isolated (upper) rotor at a collective. */
typedef struct CoaxSingleResult {
    double theta_deg;
    double ct;
    double cp;
    double cp_induced;
    double cp_profile;
    double fm;
    double climb_ratio;
    uint32_t undefined;    /* COAX_UNDEFINED_FM_UPPER when fm is undefined */
} CoaxSingleResult;

const char *coax_version(void);
const char *coax_last_error(void);

/* Cases: from case-file TOML, from JSON with the same keys, or built in
 * ("ramasamy", "harrington-1", "harrington-2"). base_dir (may be NULL)
 * resolves polar file paths. Every model a case file selects is selectable
 * here, e.g. [coupling] model = "vortex" (the two-way vortex-theory
 * coupling) or a linear airfoil's Reynolds drag keys n and Re_ref. */
int coax_case_from_toml(const char *toml, const char *base_dir, uint64_t *out_case);
int coax_case_from_json(const char *json, const char *base_dir, uint64_t *out_case);
int coax_case_builtin(const char *name, uint64_t *out_case);
int coax_case_free(uint64_t case_handle);

/* A trimmed point (in the case's trim mode) at ct and z_over_d. */
int coax_trim(uint64_t case_handle, double ct, double z_over_d, CoaxTrimResult *out);
int coax_trim_json(uint64_t case_handle, double ct, double z_over_d, char **out_json);
/* The same JSON with "sensitivities" (output -> parameter -> derivative,
 * per-rotor parameters included) and "non_differentiable" (a list of
 * reasons, empty when the point is differentiable). */
int coax_trim_sensitivities_json(uint64_t case_handle, double ct, double z_over_d, char **out_json);
/* The case's Z/d list at one C_T: one result per separation into out
 * (room for `capacity`; *out_count = the number of separations). Call with
 * out = NULL and capacity = 0 to size the buffer: that call sets *out_count,
 * solves nothing and returns COAX_OK. With a buffer smaller than the count,
 * nothing is written and the call returns COAX_ERROR_INPUT. Unsolved points
 * have solved_by = 3 and make the call return COAX_ERROR_NO_CONVERGENCE after
 * the rest. */
int coax_sweep(uint64_t case_handle, double ct, CoaxTrimResult *out, size_t capacity, size_t *out_count);
/* The case's sweeps (its Z/d list at each of its C_T). */
int coax_sweep_json(uint64_t case_handle, int sections, char **out_json);
/* The upper rotor alone at a collective (degrees), or trimmed to a C_T. */
int coax_single(uint64_t case_handle, double pitch_deg, CoaxSingleResult *out);
int coax_single_at_thrust(uint64_t case_handle, double ct, CoaxSingleResult *out);
int coax_single_json(uint64_t case_handle, double pitch_deg, char **out_json);

/* The report folder `coax-bemt run` writes (sweep.csv, sweep.json, the SVG
 * figures), written to out_dir (created if missing). Points that cannot be
 * trimmed are left out and make the call return COAX_ERROR_NO_CONVERGENCE
 * after writing the rest; a file that cannot be written is
 * COAX_ERROR_OUTPUT. */
int coax_write_report(uint64_t case_handle, const char *out_dir);

int coax_string_free(char *s);

#ifdef __cplusplus
}
#endif

#endif /* COAX_BEMT_H */
