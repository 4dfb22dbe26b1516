/* Writes the report folder of a built-in case through the C API, as a C
 * user would, and checks that bad arguments are error codes; tests/it/capi.rs
 * compares the folder with the one `coax-bemt run` writes.
 *
 * usage: write_report CASE OUT_DIR  → the report folder in OUT_DIR
 */
#include <stdio.h>
#include <string.h>
#include "coax_bemt.h"

static int fail(const char *what, int code) {
    fprintf(stderr, "%s failed (%d): %s\n", what, code, coax_last_error());
    return 1;
}

int main(int argc, char **argv) {
    if (argc != 3) {
        fprintf(stderr, "usage: %s CASE OUT_DIR\n", argv[0]);
        return 2;
    }
    uint64_t c;
    int rc = coax_case_builtin(argv[1], &c);
    if (rc != COAX_OK) return fail("coax_case_builtin", rc);

    if (coax_write_report(c, NULL) != COAX_ERROR_NULL) return fail("NULL folder not rejected", -1);
    if (coax_write_report(c + 1000, argv[2]) != COAX_ERROR_HANDLE) return fail("bad handle not rejected", -1);
    /* A folder inside a file cannot be created. */
    char blocked[4096];
    if (snprintf(blocked, sizeof blocked, "%s/sweep.csv/inside", argv[2]) >= (int)sizeof blocked) return 2;

    rc = coax_write_report(c, argv[2]);
    if (rc != COAX_OK) return fail("coax_write_report", rc);
    if (coax_write_report(c, blocked) != COAX_ERROR_OUTPUT) return fail("unwritable folder not rejected", -1);
    if (strstr(coax_last_error(), "cannot write") == NULL) return fail("write error message", -1);
    if (coax_case_free(c) != COAX_OK) return fail("coax_case_free", -1);
    return 0;
}
