/* detect.h — detectability of known vehicle differences (issue 13). When
 * the day's field vehicle is known to differ from the simulated default (the
 * embedded test day's truth vehicle: manifest "truth_vehicle", copied into
 * pipeline.json), each difference must show in a metric, in the expected
 * direction:
 *   centre.spring.scale  Dcs mean,    Sim_track/field: > 1 when the truth's
 *                        spring is stiffer (Hooke: it compresses less)
 *   front.spring.scale   Dll and Dlr mean, Sim_track/field: < 1 when softer
 *   traction.scale       phi_pb mean (drive-axle speed), Sim_track/field: < 1
 *                        when the truth grips less (at the same speed it
 *                        turns its track faster: more slip, eq. 3.15)
 *   drag.rail.mu         tau_b mean, Sim_track/field: < 1 when the truth's
 *                        rail drags more (eq. 3.3; the default, mu 0.02,
 *                        needs less torque to ride at the same speed)
 * Sim_track is used because it rides at the field run's speed. */
#ifndef SNOWRIDE_DETECT_H
#define SNOWRIDE_DETECT_H

#include <stddef.h>
#include "snowride/compare.h"
#include "snowride/json.h"
#include "snowride/vreport.h"

/* metrics.json "detectability" array for the changes of truth_vehicle
 * ({"changes": [{"path", "value", "why"}]}) over the comparisons; NULL when
 * there is nothing to detect. */
cJSON *sr_detect_json(const cJSON *truth_vehicle, const sr_cmp *const *cmps,
                      const char *const *runs, size_t n);
/* The report's table of the same. */
void sr_detect_html(sr_html *h, const cJSON *detect);

#endif
