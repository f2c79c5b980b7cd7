/* imu_geometry.c — sensor geometry files for the ski and the frame
 * (seed §2.4.1, Fig. 2.4; see imu_geometry.h for the JSON keys). */
#include "snowride/imu_geometry.h"

#include <math.h>
#include <string.h>
#include <cjson/cJSON.h>
#include "snowride/json.h"
#include "snowride/units.h"

void sr_imu_geometry_default_ski(sr_imu_geometry *g)
{
    memset(g, 0, sizeof *g);
    g->kind = SR_IMU_SKI;
    g->ref_height = 0.10;
    g->lever_ax[0] = 0.03;
    g->lever_ax[1] = 0.06;
    g->lever_az[0] = 0.05;
    g->lever_az[1] = 0.06;
    g->ax_offset = 0.0;
    g->az_offset = SR_IMU_AZ_OFFSET_SEED;
    g->gravity = SR_G0;
    g->ski_length = 1.10;
    g->pivot_from_tail = 0.60;
}

void sr_imu_geometry_default_frame(sr_imu_geometry *g)
{
    sr_imu_geometry_default_ski(g);
    g->kind = SR_IMU_FRAME;
    g->ref_height = 0.0;
    g->lever_ax[0] = g->lever_ax[1] = 0.0;
    g->lever_az[0] = g->lever_az[1] = 0.0;
    g->ski_length = 0.0;
    g->pivot_from_tail = 0.0;
}

static sr_status read_pair(const cJSON *root, const char *key, double v[2], const char *path,
                           sr_error *err)
{
    const cJSON *a = cJSON_GetObjectItemCaseSensitive(root, key);
    if (!a)
        return SR_OK;
    if (!cJSON_IsArray(a) || cJSON_GetArraySize(a) != 2 ||
        !cJSON_IsNumber(cJSON_GetArrayItem(a, 0)) || !cJSON_IsNumber(cJSON_GetArrayItem(a, 1)))
        return sr_error_set(err, SR_E_FORMAT, path, -1, -1,
                            "\"%s\" must be an array of two numbers [x, z] in metres", key);
    v[0] = cJSON_GetArrayItem(a, 0)->valuedouble;
    v[1] = cJSON_GetArrayItem(a, 1)->valuedouble;
    return SR_OK;
}

static sr_status read_num(const cJSON *root, const char *key, double *v, double lo, double hi,
                          const char *path, sr_error *err)
{
    const cJSON *a = cJSON_GetObjectItemCaseSensitive(root, key);
    if (!a)
        return SR_OK;
    if (!cJSON_IsNumber(a))
        return sr_error_set(err, SR_E_FORMAT, path, -1, -1, "\"%s\" must be a number", key);
    if (!(a->valuedouble >= lo && a->valuedouble <= hi))
        return sr_error_set(err, SR_E_RANGE, path, -1, -1, "\"%s\" = %g outside [%g, %g]", key,
                            a->valuedouble, lo, hi);
    *v = a->valuedouble;
    return SR_OK;
}

/* Every key of the file must be one of these (issue 15: a typo such as
 * "ref_height" for "ref_height_m" silently kept the default). */
static const char *const geometry_keys[] = {
    "kind", "ref_height_m", "ax_lever_m", "az_lever_m", "ax_offset_mps2", "az_offset_mps2",
    "gravity_mps2", "ski_length_m", "pivot_from_tail_m"};

static sr_status check_keys(const cJSON *root, const char *path, sr_error *err)
{
    const cJSON *it;
    cJSON_ArrayForEach(it, root) {
        bool ok = false;
        for (size_t k = 0; !ok && k < sizeof geometry_keys / sizeof geometry_keys[0]; k++)
            ok = it->string && !strcmp(it->string, geometry_keys[k]);
        if (!ok)
            return sr_error_set(err, SR_E_FORMAT, path, -1, -1,
                                "unknown key \"%s\" (known: kind, ref_height_m, ax_lever_m, "
                                "az_lever_m, ax_offset_mps2, az_offset_mps2, gravity_mps2, "
                                "ski_length_m, pivot_from_tail_m)",
                                it->string ? it->string : "");
    }
    const cJSON *kind = cJSON_GetObjectItemCaseSensitive(root, "kind");
    if (kind && !cJSON_IsString(kind))
        return sr_error_set(err, SR_E_FORMAT, path, -1, -1, "\"kind\" must be a string");
    return SR_OK;
}

/* The values a file gives, with their ranges: lever arms and heights of a
 * sensor enclosure on a snowmobile are well under 2 m, the reference point
 * lies above the contact (a negative height puts the pivot under the
 * snow); gravity anywhere on Earth is 9.76-9.84 m/s^2. */
static sr_status read_values(const cJSON *root, sr_imu_geometry *g, const char *path,
                             sr_error *err)
{
    sr_status s;
    if ((s = read_num(root, "ref_height_m", &g->ref_height, 0, 2, path, err)) ||
        (s = read_pair(root, "ax_lever_m", g->lever_ax, path, err)) ||
        (s = read_pair(root, "az_lever_m", g->lever_az, path, err)) ||
        (s = read_num(root, "ax_offset_mps2", &g->ax_offset, -100, 100, path, err)) ||
        (s = read_num(root, "az_offset_mps2", &g->az_offset, -100, 100, path, err)) ||
        (s = read_num(root, "gravity_mps2", &g->gravity, 9.7, 9.9, path, err)) ||
        (s = read_num(root, "ski_length_m", &g->ski_length, 0, 5, path, err)) ||
        (s = read_num(root, "pivot_from_tail_m", &g->pivot_from_tail, 0, 5, path, err)))
        return s;
    for (int k = 0; k < 2; k++)
        if (fabs(g->lever_ax[k]) > 2 || fabs(g->lever_az[k]) > 2)
            return sr_error_set(err, SR_E_RANGE, path, -1, -1,
                                "lever arms must be within 2 m of the reference point");
    if (g->kind == SR_IMU_SKI && g->pivot_from_tail > g->ski_length)
        return sr_error_set(err, SR_E_RANGE, path, -1, -1,
                            "pivot_from_tail_m %g exceeds ski_length_m %g", g->pivot_from_tail,
                            g->ski_length);
    if (g->kind == SR_IMU_FRAME &&
        (cJSON_GetObjectItemCaseSensitive(root, "ski_length_m") ||
         cJSON_GetObjectItemCaseSensitive(root, "pivot_from_tail_m")))
        return sr_error_set(err, SR_E_FORMAT, path, -1, -1,
                            "ski_length_m and pivot_from_tail_m belong to \"kind\": \"ski\"");
    return SR_OK;
}

sr_status sr_imu_geometry_read(const char *path, sr_imu_geometry *g, sr_error *err)
{
    cJSON *root = NULL;
    sr_status s = sr_json_read_file(path, &root, err);
    if (s)
        return s;
    if (!cJSON_IsObject(root))
        s = sr_error_set(err, SR_E_FORMAT, path, -1, -1, "top level must be an object");
    if (!s)
        s = check_keys(root, path, err);
    if (!s) {
        const char *kind = sr_json_string_or(root, "kind", "ski");
        if (!strcmp(kind, "ski"))
            sr_imu_geometry_default_ski(g);
        else if (!strcmp(kind, "frame"))
            sr_imu_geometry_default_frame(g);
        else /* the message is made before the JSON (which owns kind) is freed */
            s = sr_error_set(err, SR_E_FORMAT, path, -1, -1,
                             "\"kind\" is \"%s\"; expected \"ski\" or \"frame\"", kind);
    }
    if (!s)
        s = read_values(root, g, path, err);
    cJSON_Delete(root);
    return s;
}

sr_status sr_imu_geometry_write(const char *path, const sr_imu_geometry *g, bool force,
                                sr_error *err)
{
    cJSON *root = cJSON_CreateObject();
    if (!root)
        return sr_error_set(err, SR_E_NOMEM, path, -1, -1, "out of memory");
    cJSON_AddStringToObject(root, "kind", g->kind == SR_IMU_SKI ? "ski" : "frame");
    sr_json_add_number(root, "ref_height_m", g->ref_height);
    sr_json_add_array(root, "ax_lever_m", g->lever_ax, 2);
    sr_json_add_array(root, "az_lever_m", g->lever_az, 2);
    sr_json_add_number(root, "ax_offset_mps2", g->ax_offset);
    sr_json_add_number(root, "az_offset_mps2", g->az_offset);
    sr_json_add_number(root, "gravity_mps2", g->gravity);
    if (g->kind == SR_IMU_SKI) {
        sr_json_add_number(root, "ski_length_m", g->ski_length);
        sr_json_add_number(root, "pivot_from_tail_m", g->pivot_from_tail);
    }
    sr_status s = sr_json_write_file(path, root, force, err);
    cJSON_Delete(root);
    return s;
}
