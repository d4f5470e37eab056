#include "sdre_status.h"

const char *sdre_status_name(sdre_status status)
{
    switch (status) {
    case SDRE_OK: return "ok";
    case SDRE_NOT_STABILIZABLE: return "not_stabilizable";
    case SDRE_NO_CONVERGENCE: return "no_convergence";
    case SDRE_INVALID_INPUT: return "invalid_input";
    case SDRE_STATUS_COUNT: /* not a status: the count of them */
    default: break;
    }
    return "unknown";
}
