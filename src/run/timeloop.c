/* The one time loop of a run (timeloop.h): a single pontoon's or a bridge's, through the
 * structure's adapter. */
#include <assert.h>
#include <math.h>

#include "timeloop.h"

fbStatus fb_timeloop_run(fbTimeLoopModel* model, fbTimeLoopFn on_step, void* user, int* stopped,
                         char* msg, size_t msg_size) {
    assert(model && model->ops && model->stride > 0);
    const fbTimeLoopOps* ops = model->ops;
    void* self = model->self;
    if (stopped) {
        *stopped = 0;
    }
    fbStatus status = FB_OK;
    int stop = 0;
    for (long k = 0; k <= model->steps && !stop; ++k) {
        /* One step (the initial state is sample 0). */
        if (k > 0) {
            status = ops->step(self, msg, msg_size);
            if (status != FB_OK) {
                break;
            }
        }

        /* On the output grid (build-up included); recorded at t >= 0 (the build-up is not). */
        double t = ops->sample(self);
        long m = lround(t / model->dt);
        int on_grid = m % model->stride == 0;
        int recorded = m >= 0 && on_grid;
        status = ops->check(self, on_grid, msg, msg_size);
        if (status != FB_OK) {
            break;
        }
        ops->record(self, m, recorded);
        if (on_step) {
            fbTimeLoopStep s = {t, recorded, k, model->steps};
            stop = on_step(user, model, &s) != 0;
        }
    }

    /* Closed statistics only for a complete run. */
    ops->finish(self, status == FB_OK && !stop);
    if (stopped) {
        *stopped = stop;
    }
    ops->destroy(self);
    model->self = NULL;
    return status;
}
