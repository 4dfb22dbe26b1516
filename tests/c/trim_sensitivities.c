/* Prints the trim JSON with sensitivities of the built-in case at argv[1]
 * (C_T) and argv[2] (Z/d). */
#include "coax_bemt.h"
#include <stdio.h>
#include <stdlib.h>

int main(int argc, char **argv) {
    if (argc != 3) return 2;
    uint64_t c = 0;
    if (coax_case_builtin("ramasamy", &c) != COAX_OK) return 1;
    char *json = NULL;
    int rc = coax_trim_sensitivities_json(c, atof(argv[1]), atof(argv[2]), &json);
    if (rc != COAX_OK) {
        fprintf(stderr, "coax_trim_sensitivities_json: %d\n", rc);
        return 1;
    }
    printf("%s\n", json);
    coax_string_free(json);
    coax_case_free(c);
    return 0;
}
