/* Readings of a state for the supervisor's frozen, residual and limit checks (SI), shared by
 * the supervisor's unit tests. */
#ifndef SDRE_TEST_MEASUREMENT_H
#define SDRE_TEST_MEASUREMENT_H

#include <string.h>
#include "sdre_acquisition.h"

static inline void set_meas(sdre_measurement *m, double y, double pa, double pb, double ve)
{
    memset(m, 0, sizeof *m);
    m->position_m = y;
    m->pressure_a_Pa = pa;
    m->pressure_b_Pa = pb;
    m->spool_V = ve;
}

#endif /* SDRE_TEST_MEASUREMENT_H */
