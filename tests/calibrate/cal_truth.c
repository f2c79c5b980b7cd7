/* cal_truth.c — see cal_truth.h. */
#include "cal_truth.h"

#include <math.h>
#include <stdio.h>

#include "snowride/json.h"

sr_vehicle *cal_truth_vehicle(const char *day)
{
    char path[1100];
    snprintf(path, sizeof path, "%s/manifest.json", day);
    cJSON *m = NULL;
    sr_error e;
    sr_vehicle *v = NULL;
    if (sr_json_read_file(path, &m, &e) != SR_OK || sr_vehicle_load_default(&v, &e) != SR_OK) {
        cJSON_Delete(m);
        return NULL;
    }
    const cJSON *ch;
    cJSON_ArrayForEach(ch, sr_json_path(m, "truth_vehicle.changes"))
        sr_vehicle_set(v, sr_json_string_or(ch, "path", ""), sr_json_number_or(ch, "value", NAN), &e);
    cJSON_Delete(m);
    return v;
}
