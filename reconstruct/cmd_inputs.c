/* cmd_inputs.c — the input check that `profile` and `motion` share (cmd.h). */
#include "snowride/fsutil.h"
#include "snowride/status.h"
#include "cmd.h"

int rc_inputs_exist(const char *const *in, int n)
{
    for (int k = 0; k < n; k++)
        if (!sr_path_exists(in[k])) {
            sr_error err;
            sr_error_set(&err, SR_E_NOTFOUND, in[k], -1, -1, "no such file or directory");
            sr_error_print(&err);
            return 1;
        }
    return 0;
}
