/* Events of a sampled signal: intervals where it is positive. */
#include <freeboard/stats.h>

#include <string.h>

fbEvents fb_events_init(void) {
    fbEvents e;
    memset(&e, 0, sizeof e);
    return e;
}

/* Time where the straight line through (t0, v0) and (t1, v1) crosses zero. */
static double crossing(double t0, double v0, double t1, double v1) {
    double dv = v1 - v0;
    return dv != 0.0 ? t0 + (t1 - t0) * (-v0) / dv : t1;
}

void fb_events_update(fbEvents* e, double t, double v) {
    int inside = v > 0.0;
    if (e->samples == 0) {
        /* A record that starts inside an event starts the event at its first sample. */
        if (inside) {
            e->active = 1;
            e->count = 1;
            e->last_start = t;
        }
    } else if (inside && !e->active) {
        e->active = 1;
        ++e->count;
        e->last_start = crossing(e->prev_t, e->prev_v, t, v);
    } else if (!inside && e->active) {
        e->active = 0;
        e->last_end = crossing(e->prev_t, e->prev_v, t, v);
        e->duration += e->last_end - e->last_start;
    }
    if (inside && v > e->peak) {
        e->peak = v;
        e->peak_t = t;
    }
    e->prev_t = t;
    e->prev_v = v;
    ++e->samples;
}

void fb_events_finish(fbEvents* e) {
    if (e->active && e->samples > 0) {
        e->active = 0;
        e->last_end = e->prev_t;
        e->duration += e->last_end - e->last_start;
    }
}
