/* freeboard: water on the deck of floating-bridge pontoons. The umbrella header. */
#ifndef FREEBOARD_FREEBOARD_H
#define FREEBOARD_FREEBOARD_H

#include <freeboard/version.h>
#include <freeboard/export.h>
#include <freeboard/status.h>
#include <freeboard/frame.h>
#include <freeboard/water.h>
#include <freeboard/geometry.h>
#include <freeboard/deck.h>
#include <freeboard/swe.h>
#include <freeboard/stats.h>
#include <freeboard/numeric.h>
#include <freeboard/case.h>
#include <freeboard/motions.h>
#include <freeboard/output.h>
#include <freeboard/harmonic.h>
#include <freeboard/forces.h>
#include <freeboard/coefficients.h>
#include <freeboard/hydro.h>
#include <freeboard/radiation_ss.h>
#include <freeboard/wamit.h>
#include <freeboard/wave_field.h>
#include <freeboard/waves.h>
#include <freeboard/waves_io.h>
#include <freeboard/sim.h>
#include <freeboard/run.h>
#include <freeboard/extremes.h>
#include <freeboard/sweep.h>
#include <freeboard/beam.h>
#include <freeboard/bridge.h>
#include <freeboard/bridge_sim.h>
#include <freeboard/bridge_modes.h>
#include <freeboard/bridge_run.h>
#include <freeboard/runner.h>
#include <freeboard/series.h>
#include <freeboard/spectral.h>

#endif
