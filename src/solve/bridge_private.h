/* Private entry points of the bridge solver shared by the bridge run (src/solve/bridge_sim.c,
 * src/run/bridge_run.c). */
#ifndef FREEBOARD_BRIDGE_PRIVATE_H
#define FREEBOARD_BRIDGE_PRIVATE_H

#include <freeboard/bridge_sim.h>

/* fb_bridge_sim_create; `like` (may be NULL) is a model of the same bridge made before (the
 * same case with other deck loads: a run's baseline), whose pontoons give each pontoon its
 * radiation memory and, where the channels are the same, their wave-channel tables
 * (fb_sim_create_body), instead of these being computed again (src/solve/bridge_sim.c). */
fbStatus fb_bridge_sim_create_like(const fbBridgeSimDef* def, const fbPontoonDef* pontoon,
                                   const fbDeckDef* deck, const fbDeckModelDef* model,
                                   const fbWaterDef* water, const fbBodyDef* body,
                                   const fbSimDef* sim, const fbWaves* waves,
                                   const fbBridgeSim* like, fbBridgeSim** out, char* msg,
                                   size_t msg_size);

/* Turns the low-rank (Woodbury) update of the iteration matrix off (on = 0: every change of the
 * wet decks' blocks refactors the band, as before it existed) or on (the default), for tests
 * that compare the two (src/solve/bridge_sim.c). */
void fb_bridge_sim_state_low_rank(fbBridgeSimState* state, int on);

/* Holds the whole structure still (on = 1: every reduced dof's displacement, velocity and
 * acceleration stay zero, as a single pontoon's held dofs, while the waves and the decks' water
 * go on) or lets it move (0, the default), for tests that compare a bridge's pontoon with a
 * single pontoon held at its place (src/solve/bridge_sim.c). Holding puts the state at rest. */
void fb_bridge_sim_state_hold(const fbBridgeSim* model, fbBridgeSimState* state, int on);

#endif
