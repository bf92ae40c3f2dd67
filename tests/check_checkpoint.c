/* check_checkpoint FILE... -- validate checkpoint files (solver/checkpoint.h); exit 1 if any is invalid,
 * 2 without a file (a caller's glob that matched nothing must not pass as "all valid"). */
#include <hdf5.h>
#include <stdio.h>

#include "checkpoint.h"

int main(int argc, char **argv)
{
    if (argc < 2) {
        fprintf(stderr, "usage: check_checkpoint FILE...  (no checkpoint given: nothing checked)\n");
        return 2;
    }
    int bad = 0;
    H5Eset_auto2(H5E_DEFAULT, NULL, NULL);
    for (int i = 1; i < argc; i++) {
        char msg[512];
        int rc = checkpoint_check_file(argv[i], msg, sizeof msg);
        printf("  %s: %s\n", argv[i], rc ? msg : "valid");
        bad |= rc != 0;
    }
    return bad;
}
