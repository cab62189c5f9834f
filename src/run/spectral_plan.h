/* A model's frequency-domain solve prepared once for many (private to spectral: the refined
 * grid's passes and a scatter diagram's sea states on one model). The plan holds every
 * component's loads per unit amplitude factor, the pontoons' elevation rows (when they fit in
 * 64 MB), the bridge's band work and the girder stations' maps; a solve weights the components by
 * fbSpectralDef.amplitude and gives the result fb_spectral_sim / fb_spectral_bridge give (the
 * same numbers). */
#ifndef FREEBOARD_SPECTRAL_PLAN_H
#define FREEBOARD_SPECTRAL_PLAN_H

#include <freeboard/spectral.h>

typedef struct fbSpectralPlan fbSpectralPlan;

/* The plan of one pontoon's model (fb_spectral_sim's arguments); the model must outlive it. */
fbStatus fb_spectral_plan_sim(const fbSim* sim, double alpha, fbSpectralPlan** out, char* msg,
                              size_t msg_size);

/* The plan of a bridge (fb_spectral_bridge's arguments); the model and the stations must outlive
 * it. `many` (a plan solved many times: a scatter diagram's sea states) keeps the impedance
 * without the drag at each frequency once made and the pontoons' elevation rows, each when it
 * takes at most 64 MB: a pass then copies the impedance instead of assembling it, a result reads
 * the rows from the plan. A plan solved once or a few times (fb_spectral_bridge, the refined
 * grid's) assembles the impedance each pass and reads the rows from the forcing (which holds
 * them, unless it synthesises them): the memory would cost more to fault in than it saves
 * (docs/theory.md, "Cost"). */
fbStatus fb_spectral_plan_bridge(const fbBridgeSim* model, double alpha,
                                 const fbBridgeStation* stations, int station_count, int many,
                                 fbSpectralPlan** out, char* msg, size_t msg_size);

/* The fixed point of a solve (or with def->fixed its one pass) without the channels: `sigma`
 * (may be NULL) receives FB_SPECTRAL_SIGMAS per pontoon (fbSpectralResult.sigma), `change` (may
 * be NULL) the last relative change. Errors as fb_spectral_bridge. */
fbStatus fb_spectral_plan_iterate(fbSpectralPlan* plan, const fbSpectralDef* def, double* sigma,
                                  double* change, char* msg, size_t msg_size);

/* The result of the last fb_spectral_plan_iterate (def: its amplitudes and `coherent`, as
 * given to it), once: it takes the pass's variances per frequency (fbSpectralResult.variance_w)
 * instead of copying them; a second call before the next iterate is FB_ERR_INVALID.
 * FB_ERR_NOMEM. */
fbStatus fb_spectral_plan_result(fbSpectralPlan* plan, const fbSpectralDef* def,
                                 fbSpectralResult** out, char* msg, size_t msg_size);

/* One solve: fb_spectral_plan_iterate then fb_spectral_plan_result (fb_spectral_sim /
 * fb_spectral_bridge with `def`). Not concurrently on one plan. */
fbStatus fb_spectral_plan_solve(fbSpectralPlan* plan, const fbSpectralDef* def,
                                fbSpectralResult** out, char* msg, size_t msg_size);

/* Frees a plan. NULL is allowed. */
void fb_spectral_plan_destroy(fbSpectralPlan* plan);

#endif
