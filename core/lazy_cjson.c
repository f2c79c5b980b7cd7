/* lazy_cjson.c — cJSON (every JSON file the programs read and write), loaded
 * on first use (lazylib.h), as libsndfile, matio and PLplot are.
 *
 * Issue 12: `snowride-sim --version` must start in 3 ms; mapping libcjson
 * at start costs about as much as the rest of the program's start (an empty
 * program linking libc, libm and libcjson takes 1.3 ms more CPU than one
 * linking libc alone, perf stat). cJSON's functions are called all over the
 * project, so instead of a name-to-slot header this file defines each
 * function the project uses with cJSON's own prototype (cjson/cJSON.h) and
 * forwards it to the library opened by dlopen on the first call; the
 * programs are not linked against libcjson at all. A missing library is
 * fatal (every command reads or writes JSON): the message names the Debian
 * package, exit status 3. Add a function here when code starts to use one. */
#include <stdio.h>
#include <stdlib.h>
#include <cjson/cJSON.h>
#include "snowride/lazylib.h"

#define SR_CJSON_FUNCS(X) X(cJSON_ParseWithLengthOpts) X(cJSON_Print) X(cJSON_PrintUnformatted) X(cJSON_Delete) X(cJSON_GetArraySize) X(cJSON_GetArrayItem) X(cJSON_GetObjectItem) X(cJSON_GetObjectItemCaseSensitive) X(cJSON_IsTrue) X(cJSON_IsBool) X(cJSON_IsNull) X(cJSON_IsNumber) X(cJSON_IsString) X(cJSON_IsArray) X(cJSON_IsObject) X(cJSON_CreateNull) X(cJSON_CreateNumber) X(cJSON_CreateString) X(cJSON_CreateArray) X(cJSON_CreateObject) X(cJSON_CreateDoubleArray) X(cJSON_AddItemToArray) X(cJSON_AddItemToObject) X(cJSON_DetachItemFromObject) X(cJSON_DeleteItemFromObject) X(cJSON_DeleteItemFromObjectCaseSensitive) X(cJSON_ReplaceItemInArray) X(cJSON_ReplaceItemInObjectCaseSensitive) X(cJSON_Duplicate) X(cJSON_Compare) X(cJSON_AddNullToObject) X(cJSON_AddBoolToObject) X(cJSON_AddNumberToObject) X(cJSON_AddStringToObject) X(cJSON_AddObjectToObject) X(cJSON_AddArrayToObject) X(cJSON_SetNumberHelper) X(cJSON_free)

typedef struct sr_cjson_api {
    SR_CJSON_FUNCS(SR_LAZY_SLOT)
} sr_cjson_api;

const sr_cjson_api *sr_cjson(void);
const char *sr_cjson_why(void);
SR_LAZYLIB_DEFINE(cjson, CJSON, "libcjson1", "libcjson.so.1", "libcjson.so")

static const sr_cjson_api *api(void)
{
    const sr_cjson_api *a = sr_cjson();
    if (!a) {
        fprintf(stderr, "snowride: error: %s\n", sr_cjson_why());
        exit(3);
    }
    return a;
}

cJSON * cJSON_ParseWithLengthOpts(const char *value, size_t buffer_length, const char **return_parse_end, cJSON_bool require_null_terminated)
{
    return api()->cJSON_ParseWithLengthOpts(value, buffer_length, return_parse_end, require_null_terminated);
}

char * cJSON_Print(const cJSON *item)
{
    return api()->cJSON_Print(item);
}

char * cJSON_PrintUnformatted(const cJSON *item)
{
    return api()->cJSON_PrintUnformatted(item);
}

void cJSON_Delete(cJSON *item)
{
    api()->cJSON_Delete(item);
}

int cJSON_GetArraySize(const cJSON *array)
{
    return api()->cJSON_GetArraySize(array);
}

cJSON * cJSON_GetArrayItem(const cJSON *array, int index)
{
    return api()->cJSON_GetArrayItem(array, index);
}

cJSON * cJSON_GetObjectItem(const cJSON * const object, const char * const string)
{
    return api()->cJSON_GetObjectItem(object, string);
}

cJSON * cJSON_GetObjectItemCaseSensitive(const cJSON * const object, const char * const string)
{
    return api()->cJSON_GetObjectItemCaseSensitive(object, string);
}

cJSON_bool cJSON_IsTrue(const cJSON * const item)
{
    return api()->cJSON_IsTrue(item);
}

cJSON_bool cJSON_IsBool(const cJSON * const item)
{
    return api()->cJSON_IsBool(item);
}

cJSON_bool cJSON_IsNull(const cJSON * const item)
{
    return api()->cJSON_IsNull(item);
}

cJSON_bool cJSON_IsNumber(const cJSON * const item)
{
    return api()->cJSON_IsNumber(item);
}

cJSON_bool cJSON_IsString(const cJSON * const item)
{
    return api()->cJSON_IsString(item);
}

cJSON_bool cJSON_IsArray(const cJSON * const item)
{
    return api()->cJSON_IsArray(item);
}

cJSON_bool cJSON_IsObject(const cJSON * const item)
{
    return api()->cJSON_IsObject(item);
}

cJSON * cJSON_CreateNull(void)
{
    return api()->cJSON_CreateNull();
}

cJSON * cJSON_CreateNumber(double num)
{
    return api()->cJSON_CreateNumber(num);
}

cJSON * cJSON_CreateString(const char *string)
{
    return api()->cJSON_CreateString(string);
}

cJSON * cJSON_CreateArray(void)
{
    return api()->cJSON_CreateArray();
}

cJSON * cJSON_CreateObject(void)
{
    return api()->cJSON_CreateObject();
}

cJSON * cJSON_CreateDoubleArray(const double *numbers, int count)
{
    return api()->cJSON_CreateDoubleArray(numbers, count);
}

cJSON_bool cJSON_AddItemToArray(cJSON *array, cJSON *item)
{
    return api()->cJSON_AddItemToArray(array, item);
}

cJSON_bool cJSON_AddItemToObject(cJSON *object, const char *string, cJSON *item)
{
    return api()->cJSON_AddItemToObject(object, string, item);
}

cJSON * cJSON_DetachItemFromObject(cJSON *object, const char *string)
{
    return api()->cJSON_DetachItemFromObject(object, string);
}

void cJSON_DeleteItemFromObject(cJSON *object, const char *string)
{
    api()->cJSON_DeleteItemFromObject(object, string);
}

void cJSON_DeleteItemFromObjectCaseSensitive(cJSON *object, const char *string)
{
    api()->cJSON_DeleteItemFromObjectCaseSensitive(object, string);
}

cJSON_bool cJSON_ReplaceItemInArray(cJSON *array, int which, cJSON *newitem)
{
    return api()->cJSON_ReplaceItemInArray(array, which, newitem);
}

cJSON_bool cJSON_ReplaceItemInObjectCaseSensitive(cJSON *object,const char *string,cJSON *newitem)
{
    return api()->cJSON_ReplaceItemInObjectCaseSensitive(object, string, newitem);
}

cJSON * cJSON_Duplicate(const cJSON *item, cJSON_bool recurse)
{
    return api()->cJSON_Duplicate(item, recurse);
}

cJSON_bool cJSON_Compare(const cJSON * const a, const cJSON * const b, const cJSON_bool case_sensitive)
{
    return api()->cJSON_Compare(a, b, case_sensitive);
}

cJSON* cJSON_AddNullToObject(cJSON * const object, const char * const name)
{
    return api()->cJSON_AddNullToObject(object, name);
}

cJSON* cJSON_AddBoolToObject(cJSON * const object, const char * const name, const cJSON_bool boolean)
{
    return api()->cJSON_AddBoolToObject(object, name, boolean);
}

cJSON* cJSON_AddNumberToObject(cJSON * const object, const char * const name, const double number)
{
    return api()->cJSON_AddNumberToObject(object, name, number);
}

cJSON* cJSON_AddStringToObject(cJSON * const object, const char * const name, const char * const string)
{
    return api()->cJSON_AddStringToObject(object, name, string);
}

cJSON* cJSON_AddObjectToObject(cJSON * const object, const char * const name)
{
    return api()->cJSON_AddObjectToObject(object, name);
}

cJSON* cJSON_AddArrayToObject(cJSON * const object, const char * const name)
{
    return api()->cJSON_AddArrayToObject(object, name);
}

double cJSON_SetNumberHelper(cJSON *object, double number)
{
    return api()->cJSON_SetNumberHelper(object, number);
}

void cJSON_free(void *object)
{
    api()->cJSON_free(object);
}
