/* Prints the key table of docs/cli.md, generated from the case schema (tests/keys_doc.sh). */
#include <stdio.h>

#include "case_schema.h"

int main(void) {
    return fb_case_write_key_table(stdout) == FB_OK ? 0 : 1;
}
