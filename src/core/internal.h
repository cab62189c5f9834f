/* Private helpers shared by the library's sources. */
#ifndef FREEBOARD_INTERNAL_H
#define FREEBOARD_INTERNAL_H

#include <stddef.h>

#include <freeboard/status.h>

/* pi, since strict C11 has no M_PI. */
#define FB_PI 3.14159265358979323846

/* Writes a formatted sentence into a caller's message buffer (may be NULL) and returns
 * `status`: the one helper behind every module's error messages (src/core/status.c). */
#if defined(__GNUC__)
__attribute__((format(printf, 4, 5)))
#endif
fbStatus
fb_fail(fbStatus status, char* msg, size_t msg_size, const char* fmt, ...);

/* G = Q^T A Q with Q = diag(R, R), R's rows a body's axes in the global frame: a body-frame
 * 6x6 matrix (row-major) in the global frame (src/solve/bridge_sim.c; used by bridge_modes.c too).
 */
void fb_bridge_rotate_block(const double R[9], const double A[36], double G[36]);

#endif
