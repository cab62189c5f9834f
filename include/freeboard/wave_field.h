/* The incident wave field of a model (waves.h) at fixed points: the elevation by time step,
 * the kinematics below it with the model's stretching, and records by FFT (docs/theory.md,
 * section "Waves"). */
#ifndef FREEBOARD_WAVE_FIELD_H
#define FREEBOARD_WAVE_FIELD_H

#include <stddef.h>

#include <freeboard/export.h>
#include <freeboard/status.h>
#include <freeboard/waves.h>

#ifdef __cplusplus
extern "C" {
#endif

/* ---- The field at points --------------------------------------------------------------- */

/** Points where the waves are wanted, with their filters and scratch: one caller's state. */
typedef struct fbWaveField fbWaveField;

/** fb_wave_field_create flags: FB_WAVE_FIELD_STEP precomputes each point's complex amplitudes
 * (16 bytes per point and component) for fb_wave_field_elevation / _kinematics; without it only
 * fb_wave_field_record may be called (memory: the points alone). */
#define FB_WAVE_FIELD_STEP 1

/** Makes a field at n points (x[i], y[i]) [m] in the global frame. `nu` (may be NULL) is a
 * linear filter: n * count factors [-], row-major by point, multiplying component j at point
 * i before summation (e.g. fb_waves_nu_per_component). The model must outlive the field.
 * Returns FB_ERR_INVALID (n < 1, non-finite x, y or nu), FB_ERR_NOMEM. */
FB_API fbStatus fb_wave_field_create(const fbWaves* waves, int n, const double* x, const double* y,
                                     const double* nu, int flags, fbWaveField** out, char* msg,
                                     size_t msg_size);

/** Frees a field. NULL is allowed. */
FB_API void fb_wave_field_destroy(fbWaveField* field);

/** Number of points of a field. */
FB_API int fb_wave_field_count(const fbWaveField* field);

/** Elevation [m] at every point at time t [s] (step path; needs FB_WAVE_FIELD_STEP). */
FB_API void fb_wave_field_elevation(fbWaveField* field, double t, double* zeta);

/** Elevation [m], particle velocity [m/s] and acceleration [m/s^2] (x, y, z components) at
 * every point i at depth z[i] [m, z up from the mean level] at time t [s], linear theory;
 * above the mean level with the model's stretching; above the surface (z > zeta) zero. Any of
 * zeta, vel, acc may be NULL. Needs FB_WAVE_FIELD_STEP. */
FB_API void fb_wave_field_kinematics(fbWaveField* field, double t, const double* z, double* zeta,
                                     double (*vel)[3], double (*acc)[3]);

/** Elevation records at every point: out[s * n + i] [m] at t0 + s dt, s = 0..samples-1 (time
 * major), by one inverse FFT over the repeat period per point (FFTW, planned with
 * FFTW_ESTIMATE). Memory: the caller's block plus 16 repeat periods of scratch, kept in the field
 * (with the plan) from call to call; call it block after block for long records (each block
 * costs one transform per point). When T_rep / dt is not a whole number, or the block is so
 * short that summing is cheaper, the components are summed directly instead (same values). Returns
 * FB_ERR_INVALID when dt exceeds fb_waves_max_dt or samples < 1, FB_ERR_NOMEM. Not to be called
 * from two threads at once (the FFTW planner is not thread-safe). */
FB_API fbStatus fb_wave_field_record(fbWaveField* field, double t0, double dt, int samples,
                                     double* out, char* msg, size_t msg_size);

#ifdef __cplusplus
}
#endif

#endif
