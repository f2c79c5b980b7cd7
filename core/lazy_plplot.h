/* lazy_plplot.h — PLplot (figures), loaded on first use (core/lazylib.h).
 * Private to core. Include after <plplot.h>; the names below then call through
 * the table. Defined in lazy_libs.c. */
#ifndef SNOWRIDE_LAZY_PLPLOT_H
#define SNOWRIDE_LAZY_PLPLOT_H

#include <plplot.h>
#include "snowride/lazylib.h"

#define SR_PLPLOT_FUNCS(X) X(pladv) X(plbox) X(plcol0) X(plcolorbar) X(plend1) X(plfill) X(plgstrm) X(plgvpd) X(plinit) X(pllab) X(pllegend) X(plline) X(plmkstrm) X(plmtex) X(plpoin) X(plschr) X(plscmap0) X(plscmap1l) X(plscol0a) X(plsdev) X(plsfnam) X(plshades) X(plspage) X(plsstrm) X(plstyl) X(plvpor) X(plvsta) X(plwidth) X(plwind) X(pltr1)

typedef struct sr_plplot_api {
    SR_PLPLOT_FUNCS(SR_LAZY_SLOT)
} sr_plplot_api;

/* The table, loaded once (thread-safe); NULL when the library cannot be
 * loaded, and then sr_plplot_why() says why and which package provides it. */
const sr_plplot_api *sr_plplot(void);
const char *sr_plplot_why(void);

/* Call sr_plplot() first (NULL: cannot draw, sr_plplot_why() says why). */

#ifndef SR_LAZY_PLPLOT_IMPL
#define c_pladv (sr_plplot()->c_pladv)
#define c_plbox (sr_plplot()->c_plbox)
#define c_plcol0 (sr_plplot()->c_plcol0)
#define c_plcolorbar (sr_plplot()->c_plcolorbar)
#define c_plend1 (sr_plplot()->c_plend1)
#define c_plfill (sr_plplot()->c_plfill)
#define c_plgstrm (sr_plplot()->c_plgstrm)
#define c_plgvpd (sr_plplot()->c_plgvpd)
#define c_plinit (sr_plplot()->c_plinit)
#define c_pllab (sr_plplot()->c_pllab)
#define c_pllegend (sr_plplot()->c_pllegend)
#define c_plline (sr_plplot()->c_plline)
#define c_plmkstrm (sr_plplot()->c_plmkstrm)
#define c_plmtex (sr_plplot()->c_plmtex)
#define c_plpoin (sr_plplot()->c_plpoin)
#define c_plschr (sr_plplot()->c_plschr)
#define c_plscmap0 (sr_plplot()->c_plscmap0)
#define c_plscmap1l (sr_plplot()->c_plscmap1l)
#define c_plscol0a (sr_plplot()->c_plscol0a)
#define c_plsdev (sr_plplot()->c_plsdev)
#define c_plsfnam (sr_plplot()->c_plsfnam)
#define c_plshades (sr_plplot()->c_plshades)
#define c_plspage (sr_plplot()->c_plspage)
#define c_plsstrm (sr_plplot()->c_plsstrm)
#define c_plstyl (sr_plplot()->c_plstyl)
#define c_plvpor (sr_plplot()->c_plvpor)
#define c_plvsta (sr_plplot()->c_plvsta)
#define c_plwidth (sr_plplot()->c_plwidth)
#define c_plwind (sr_plplot()->c_plwind)
#define pltr1 (sr_plplot()->pltr1) /* a callback, passed by address: not a macro in plplot.h */
#endif

#endif
