/* The one place where other sign conventions are mapped to freeboard's body frame
 * (docs/conventions.md, "Other frames"). */
#include <freeboard/frame.h>

#include <string.h>

fbStatus fb_frame_parse(const char* name, fbFrame* frame) {
    if (strcmp(name, "freeboard") == 0) {
        *frame = FB_FRAME_FREEBOARD;
    } else if (strcmp(name, "memo") == 0) {
        *frame = FB_FRAME_MEMO;
    } else if (strcmp(name, "long-x") == 0) {
        *frame = FB_FRAME_LONG_X;
    } else {
        return FB_ERR_INVALID;
    }
    return FB_OK;
}

const char* fb_frame_name(fbFrame frame) {
    switch (frame) {
        case FB_FRAME_MEMO:
            return "memo";
        case FB_FRAME_LONG_X:
            return "long-x";
        case FB_FRAME_FREEBOARD:
        default:
            return "freeboard";
    }
}

void fb_frame_motion_to_body(fbFrame frame, const double in[6], double out[6]) {
    double v[6];
    memcpy(v, in, sizeof v);
    switch (frame) {
        case FB_FRAME_MEMO:
            /* The memo's roll lowers the +y side (eq. 4: z_p = eta3 - y eta4_memo). */
            v[3] = -in[3];
            break;
        case FB_FRAME_LONG_X:
            /* Host axes: x_h = y, y_h = -x, z_h = z. A rotation (or translation) vector with host
             * components (a, b, c) has body components (-b, a, c). */
            v[0] = -in[1];
            v[1] = in[0];
            v[3] = -in[4];
            v[4] = in[3];
            break;
        case FB_FRAME_FREEBOARD:
        default:
            break;
    }
    memcpy(out, v, sizeof v);
}

void fb_frame_load_from_body(fbFrame frame, const double in[6], double out[6]) {
    double v[6];
    memcpy(v, in, sizeof v);
    switch (frame) {
        case FB_FRAME_MEMO:
            /* The memo's roll moment has the opposite sign (its F_z is positive downward too,
             * but as a signed force it is ours; only the roll axis is reversed). */
            v[3] = -in[3];
            break;
        case FB_FRAME_LONG_X:
            /* Body components (a, b, c) have host components (b, -a, c). */
            v[0] = in[1];
            v[1] = -in[0];
            v[3] = in[4];
            v[4] = -in[3];
            break;
        case FB_FRAME_FREEBOARD:
        default:
            break;
    }
    memcpy(out, v, sizeof v);
}
