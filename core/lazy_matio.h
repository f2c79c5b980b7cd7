/* lazy_matio.h — libmatio (MATLAB export), loaded on first use (core/lazylib.h).
 * Private to core. Include after <matio.h>; the names below then call through
 * the table. Defined in lazy_libs.c. */
#ifndef SNOWRIDE_LAZY_MATIO_H
#define SNOWRIDE_LAZY_MATIO_H

#include <matio.h>
#include "snowride/lazylib.h"

#define SR_MATIO_FUNCS(X) X(Mat_Close) X(Mat_CreateVer) X(Mat_VarCreate) X(Mat_VarCreateStruct) X(Mat_VarFree) X(Mat_VarSetStructFieldByName) X(Mat_VarWrite)

typedef struct sr_matio_api {
    SR_MATIO_FUNCS(SR_LAZY_SLOT)
} sr_matio_api;

/* The table, loaded once (thread-safe); NULL when the library cannot be
 * loaded, and then sr_matio_why() says why and which package provides it. */
const sr_matio_api *sr_matio(void);
const char *sr_matio_why(void);

/* Mat_CreateVer loads the library and returns NULL when it cannot be loaded
 * (sr_matio_why() says why); the others take what it returned. */
mat_t *sr_lazy_Mat_CreateVer(const char *path, const char *header, enum mat_ft ver);

#ifndef SR_LAZY_MATIO_IMPL
#define Mat_Close (sr_matio()->Mat_Close)
#define Mat_CreateVer sr_lazy_Mat_CreateVer
#define Mat_VarCreate (sr_matio()->Mat_VarCreate)
#define Mat_VarCreateStruct (sr_matio()->Mat_VarCreateStruct)
#define Mat_VarFree (sr_matio()->Mat_VarFree)
#define Mat_VarSetStructFieldByName (sr_matio()->Mat_VarSetStructFieldByName)
#define Mat_VarWrite (sr_matio()->Mat_VarWrite)
#endif

#endif
