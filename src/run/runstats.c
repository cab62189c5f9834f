/* The one statistics accumulator of a run (run.h): the running statistics of channels and of a
 * pontoon's deck, for a single pontoon (fbRunStats, run.c) and each pontoon of a bridge
 * (fbBridgeRunStats, bridge_run.c). */
#include <math.h>

#include <freeboard/run.h>
#include "run_private.h"

void fb_channel_add(fbChannelStats* c, double v) {
    c->n++;
    c->min = v < c->min ? v : c->min;
    c->max = v > c->max ? v : c->max;
    double d = v - c->mean;
    c->mean += d / c->n;
    c->m2 += d * (v - c->mean);
}

double fb_channel_std(const fbChannelStats* c) {
    return c->n > 1 ? sqrt(c->m2 / (c->n - 1)) : 0.0;
}

void fb_channels_init(fbChannelStats* ch, int count) {
    for (int c = 0; c < count; ++c) {
        ch[c] = (fbChannelStats){0, INFINITY, -INFINITY, 0.0, 0.0};
    }
}

void fb_channels_add(fbChannelStats* ch, int count, const double* values) {
    for (int c = 0; c < count; ++c) {
        fb_channel_add(&ch[c], values[c]);
    }
}

void fb_deck_stats_init(fbDeckStats* d) {
    *d = (fbDeckStats){0};
    d->exceedance = fb_events_init();
    d->submerged = fb_events_init();
    d->clearance_min = INFINITY;
}

void fb_deck_stats_add(fbDeckStats* d, double t, const fbDeckLoads* loads) {
    fb_events_update(&d->exceedance, t, loads->exceedance);
    if (loads->H_max > d->H_max) {
        d->H_max = loads->H_max;
        d->H_max_t = t;
    }
    if (loads->Fz < d->Fz_min) {
        d->Fz_min = loads->Fz;
        d->Fz_min_t = t;
    }
    fb_events_update(&d->submerged, t, -loads->clearance_min);
    if (loads->clearance_min < d->clearance_min) {
        d->clearance_min = loads->clearance_min;
        d->clearance_min_t = t;
    }
}

void fb_deck_stats_finish(fbDeckStats* d) {
    fb_events_finish(&d->exceedance);
    fb_events_finish(&d->submerged);
}
