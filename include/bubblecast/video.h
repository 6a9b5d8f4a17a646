/* bubblecast: a sequence of pictures (a motion's frames) as a video file, encoded with
 * FFmpeg's libraries (libavcodec, libavformat, libswscale).
 *
 *   bc_video_def d = bc_video_def_default();
 *   d.width = 640, d.height = 560, d.fps = 25, d.pixels = BC_VIDEO_ARGB32;
 *   bc_video *v = NULL;
 *   if (bc_video_open("out/motion.webm", &d, &v) == BC_OK) {
 *       for (k = 0; k < n && s == BC_OK; k++)
 *           s = bc_video_frame(v, frame[k], stride);
 *       s = s == BC_OK ? bc_video_close(v) : (bc_video_abort(v), s);
 *   }
 *
 * Formats: WebM (VP9, libvpx-vp9, yuv420p: plays in browsers), MP4 (H.264 by libx264 when
 * the FFmpeg build has it, else MPEG-4 part 2; yuv420p), animated GIF (a palette of 255
 * colours: greys, a coarse cube and the first frame's own; no dither) and animated PNG
 * (lossless RGB). The file is written under a
 * hidden name in its directory (DIR/.NAME.tmp) and renamed when bc_video_close has
 * finished it: a failure or bc_video_abort leaves nothing behind. The same frames give the
 * same bytes (one thread, no dates in the container). FFmpeg's own messages are not
 * printed: the last of its errors ends bubblecast's message (the library installs an
 * FFmpeg log callback, av_log_set_callback, when a video is first opened). */
#ifndef BUBBLECAST_VIDEO_H
#define BUBBLECAST_VIDEO_H

#include "bubblecast/base.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct bc_video bc_video;

typedef enum bc_video_format {
    BC_VIDEO_AUTO = 0, ///< from the path's extension: .webm, .mp4, .gif, .apng (or .png)
    BC_VIDEO_WEBM = 1, ///< VP9 in WebM
    BC_VIDEO_MP4 = 2,  ///< H.264 (libx264) or else MPEG-4 part 2, in MP4
    BC_VIDEO_GIF = 3,  ///< animated GIF, looping
    BC_VIDEO_APNG = 4, ///< animated PNG, looping, lossless
} bc_video_format;

/* The layout of the pixels given to bc_video_frame. Frames are opaque: alpha is dropped. */
typedef enum bc_video_pixels {
    BC_VIDEO_RGBA = 0,   ///< 4 bytes a pixel: R, G, B, A
    BC_VIDEO_RGB = 1,    ///< 3 bytes a pixel: R, G, B
    BC_VIDEO_ARGB32 = 2, ///< a native-endian 32-bit word 0xAARRGGBB a pixel: cairo's
                         ///< CAIRO_FORMAT_ARGB32 and CAIRO_FORMAT_RGB24 image surfaces
} bc_video_pixels;

typedef struct bc_video_def {
    bc_video_format format; ///< BC_VIDEO_AUTO (default): by the path's extension
    int width;              ///< of the frames [px], 1 to 8192; WebM and MP4 store an odd
                            ///< width or height padded to even (the last column or row
                            ///< repeated)
    int height;             ///< [px], 1 to 8192
    double fps;             ///< frames per second [1/s], in [0.1, 1000]; typ. 25 (default)
    bc_video_pixels pixels; ///< BC_VIDEO_RGBA (default)
} bc_video_def;

bc_video_def bc_video_def_default(void);

/* The format named "webm", "mp4", "gif" or "apng" (any case), or -1. */
int bc_video_format_find(const char *name);
/* "webm", "mp4", "gif", "apng" (the file's extension), "auto"; never NULL. */
const char *bc_video_format_name(bc_video_format format);

/* Open path for writing: BC_ERR_INVALID for a bad definition, an unknown extension or a
 * format whose encoder this FFmpeg build lacks, BC_ERR_IO if the file cannot be made,
 * BC_ERR_NOMEM; *out is NULL then. */
int bc_video_open(const char *path, const bc_video_def *def, bc_video **out);
/* Add one frame: def.height rows of def.width pixels, row r at pixels + r * stride
 * [bytes] (stride >= the row's bytes). BC_ERR_INVALID, BC_ERR_IO or BC_ERR_NOMEM; after
 * a failure the video can only be aborted. */
int bc_video_frame(bc_video *v, const unsigned char *pixels, int stride);
/* Finish the file (at least one frame), rename it into place, release everything (always,
 * even on failure, when nothing is left at path). NULL: BC_OK. */
int bc_video_close(bc_video *v);
/* Release everything and remove the unfinished file. NULL: nothing. */
void bc_video_abort(bc_video *v);

/* The encoder in use ("libvpx-vp9", "libx264", "mpeg4", "gif", "apng"). */
const char *bc_video_encoder(const bc_video *v);
/* The hidden name the file is written under until bc_video_close (for a caller that
 * removes unfinished files when a signal stops it). */
const char *bc_video_temp_path(const bc_video *v);
/* The frames added so far. */
int bc_video_frame_count(const bc_video *v);

#ifdef __cplusplus
}
#endif
#endif
