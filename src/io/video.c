/* A sequence of pictures as a video file, with FFmpeg's libraries (video.h).
 *
 * Each frame is copied into a staging picture of the encoder's size (the width and height
 * rounded up to even for the 4:2:0 formats, the last column and row repeated), converted
 * by libswscale to the encoder's pixel format (GIF: to its palette, below) and encoded; packets go
 * to the muxer with their timestamps in the stream's time base (frame k at k / fps, each lasting 1
 * / fps, so n frames play for n / fps).
 *
 *   format  encoder (first found)   pixels     quality
 *   WebM    libvpx-vp9, libvpx      yuv420p    constant quality (crf 23), real-time speed 6
 *   MP4     libx264, mpeg4          yuv420p    crf 18 (x264), qscale 2 (MPEG-4)
 *   GIF     gif                     pal8       a palette of 255 colours, no dither
 *   APNG    apng                    rgb24      lossless
 *
 * RGB to Y'CbCr is ITU-R BT.601 in the limited range, and the streams are tagged so
 * (SMPTE 170M), which is what browsers assume for untagged SD video too. Determinism: one
 * encoder thread, FFmpeg's bit-exact flags on the codec and the muxer (no creation date,
 * no random segment id in Matroska, no encoder version in the MP4), bit-exact swscale. */
#include "bubblecast/video.h"

#include "core/core.h"

#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/imgutils.h>
#include <libavutil/log.h>
#include <libavutil/opt.h>
#include <libswscale/swscale.h>

#include <dlfcn.h>
#include <errno.h>
#include <math.h>
#include <pthread.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#define VIDEO_PATH_MAX 4096

/* ---- FFmpeg, loaded when a video is first opened -------------------------------------------
 * Linking FFmpeg would make every program that links bubblecast map its libraries and
 * theirs (about a hundred: every codec's) at start-up, 3 ms of the tool's start growing to
 * 22 ms, for the one command that writes a video. So the libraries are opened with dlopen
 * by the sonames of the headers compiled against (libavcodec.so.59 for FFmpeg 5.1), and each
 * function called through a pointer of the type its header declares. */
#define FF_FUNCS(X)                                                                                \
    X(avutil, av_d2q)                                                                              \
    X(avutil, av_dict_free)                                                                        \
    X(avutil, av_dict_set)                                                                         \
    X(avutil, av_frame_alloc)                                                                      \
    X(avutil, av_frame_free)                                                                       \
    X(avutil, av_frame_get_buffer)                                                                 \
    X(avutil, av_frame_make_writable)                                                              \
    X(avutil, av_log_set_callback)                                                                 \
    X(avutil, av_strerror)                                                                         \
    X(swscale, sws_freeContext)                                                                    \
    X(swscale, sws_getCoefficients)                                                                \
    X(swscale, sws_getContext)                                                                     \
    X(swscale, sws_scale)                                                                          \
    X(swscale, sws_setColorspaceDetails)                                                           \
    X(avcodec, av_packet_alloc)                                                                    \
    X(avcodec, av_packet_free)                                                                     \
    X(avcodec, av_packet_rescale_ts)                                                               \
    X(avcodec, avcodec_alloc_context3)                                                             \
    X(avcodec, avcodec_find_encoder_by_name)                                                       \
    X(avcodec, avcodec_free_context)                                                               \
    X(avcodec, avcodec_open2)                                                                      \
    X(avcodec, avcodec_parameters_from_context)                                                    \
    X(avcodec, avcodec_receive_packet)                                                             \
    X(avcodec, avcodec_send_frame)                                                                 \
    X(avformat, av_interleaved_write_frame)                                                        \
    X(avformat, av_write_trailer)                                                                  \
    X(avformat, avformat_alloc_output_context2)                                                    \
    X(avformat, avformat_free_context)                                                             \
    X(avformat, avformat_new_stream)                                                               \
    X(avformat, avformat_write_header)                                                             \
    X(avformat, avio_closep)                                                                       \
    X(avformat, avio_open)

#define FF_POINTER(lib, name) static __typeof__(&name) ff_##name;
FF_FUNCS(FF_POINTER)
#undef FF_POINTER

#define FF_STR_(x) #x
#define FF_STR(x)  FF_STR_(x)
static const char *const k_ff_libs[4][2] = {
    {"avutil", "libavutil.so." FF_STR(LIBAVUTIL_VERSION_MAJOR)},
    {"swscale", "libswscale.so." FF_STR(LIBSWSCALE_VERSION_MAJOR)},
    {"avcodec", "libavcodec.so." FF_STR(LIBAVCODEC_VERSION_MAJOR)},
    {"avformat", "libavformat.so." FF_STR(LIBAVFORMAT_VERSION_MAJOR)},
};

static pthread_once_t g_ff_once = PTHREAD_ONCE_INIT;
static char g_ff_error[300]; /* empty once loaded */

static void ff_load(void)
{
    void *handle[4];
    for (int k = 0; k < 4; k++) {
        handle[k] = dlopen(k_ff_libs[k][1], RTLD_NOW | RTLD_LOCAL);
        if (!handle[k]) {
            const char *e = dlerror();
            snprintf(g_ff_error, sizeof g_ff_error, "FFmpeg's %s could not be loaded (%s)",
                     k_ff_libs[k][1], e ? e : "no reason given");
            return;
        }
    }
#define FF_LOAD(lib, name)                                                                         \
    for (int k = 0; k < 4; k++)                                                                    \
        if (strcmp(k_ff_libs[k][0], #lib) == 0)                                                    \
            *(void **)(&ff_##name) = dlsym(handle[k], #name);                                      \
    if (!ff_##name) {                                                                              \
        snprintf(g_ff_error, sizeof g_ff_error, "FFmpeg's " #lib " has no function " #name);       \
        return;                                                                                    \
    }
    FF_FUNCS(FF_LOAD)
#undef FF_LOAD
    /* the libraries stay loaded for the life of the process */
}

/* The calls below go through the pointers. */
#define av_d2q                          ff_av_d2q
#define av_dict_free                    ff_av_dict_free
#define av_dict_set                     ff_av_dict_set
#define av_frame_alloc                  ff_av_frame_alloc
#define av_frame_free                   ff_av_frame_free
#define av_frame_get_buffer             ff_av_frame_get_buffer
#define av_frame_make_writable          ff_av_frame_make_writable
#define av_log_set_callback             ff_av_log_set_callback
#define av_strerror                     ff_av_strerror
#define sws_freeContext                 ff_sws_freeContext
#define sws_getCoefficients             ff_sws_getCoefficients
#define sws_getContext                  ff_sws_getContext
#define sws_scale                       ff_sws_scale
#define sws_setColorspaceDetails        ff_sws_setColorspaceDetails
#define av_packet_alloc                 ff_av_packet_alloc
#define av_packet_free                  ff_av_packet_free
#define av_packet_rescale_ts            ff_av_packet_rescale_ts
#define avcodec_alloc_context3          ff_avcodec_alloc_context3
#define avcodec_find_encoder_by_name    ff_avcodec_find_encoder_by_name
#define avcodec_free_context            ff_avcodec_free_context
#define avcodec_open2                   ff_avcodec_open2
#define avcodec_parameters_from_context ff_avcodec_parameters_from_context
#define avcodec_receive_packet          ff_avcodec_receive_packet
#define avcodec_send_frame              ff_avcodec_send_frame
#define av_interleaved_write_frame      ff_av_interleaved_write_frame
#define av_write_trailer                ff_av_write_trailer
#define avformat_alloc_output_context2  ff_avformat_alloc_output_context2
#define avformat_free_context           ff_avformat_free_context
#define avformat_new_stream             ff_avformat_new_stream
#define avformat_write_header           ff_avformat_write_header
#define avio_closep                     ff_avio_closep
#define avio_open                       ff_avio_open

/* BC_OK once FFmpeg is loaded, else BC_ERR_INVALID naming what is missing. */
static int ff_ready(const char *path)
{
    pthread_once(&g_ff_once, ff_load);
    if (g_ff_error[0])
        return bc_error(BC_ERR_INVALID,
                        "video path '%s': %s: install FFmpeg's libraries "
                        "(Debian: libavcodec59 libavformat59 libswscale6 libavutil57)",
                        path, g_ff_error);
    return BC_OK;
}

struct bc_video {
    bc_video_def def;
    bc_video_format format;
    char path[VIDEO_PATH_MAX];
    char tmp[VIDEO_PATH_MAX + 8];
    const AVCodec *codec;
    AVFormatContext *fmt;
    AVCodecContext *enc;
    AVStream *st;
    struct SwsContext *sws;
    AVFrame *stage; ///< the input's pixel format at the encoder's size
    AVFrame *picture;
    AVPacket *pkt;
    int width, height; ///< the encoder's (even for 4:2:0)
    int frames;
    int failed;
    int io_open;
    int muxing; ///< the header written, the trailer not yet
    uint32_t palette[256];  ///< GIF: 0xAARRGGBB, made from the first frame
    unsigned char *inverse; ///< GIF: the palette entry of each 5-bit-a-channel cell
};

/* ---- FFmpeg's messages: kept, not printed ------------------------------------------------ */

static _Thread_local char g_av_message[200];

static void quiet_log(void *avcl, int level, const char *fmt, va_list vl)
{
    (void)avcl;
    if (level > AV_LOG_ERROR)
        return;
    char text[sizeof g_av_message];
    vsnprintf(text, sizeof text, fmt, vl);
    size_t n = strlen(text);
    while (n > 0 && (text[n - 1] == '\n' || text[n - 1] == '\r' || text[n - 1] == ' '))
        text[--n] = '\0';
    if (n > 0)
        memcpy(g_av_message, text, sizeof g_av_message);
}

/* "video path 'P': WHAT: FFmpeg's reason (its last message)". */
static int av_fail(int status, const bc_video *v, const char *what, int err)
{
    char reason[AV_ERROR_MAX_STRING_SIZE] = "";
    if (err < 0)
        av_strerror(err, reason, sizeof reason);
    char extra[sizeof g_av_message + 8] = "";
    if (g_av_message[0])
        snprintf(extra, sizeof extra, " (%s)", g_av_message);
    return bc_error(status, "video path '%s': %s%s%s%s", v->path, what, reason[0] ? ": " : "",
                    reason, extra);
}

/* ---- formats ------------------------------------------------------------------------------ */

typedef struct format_info {
    const char *name;        ///< the format's name and extension
    const char *muxer;       ///< libavformat's
    const char *encoders[3]; ///< in order of preference, NULL-terminated
    const char *describe;    ///< for messages
} format_info;

static const format_info k_formats[] = {
    [BC_VIDEO_WEBM] = {"webm",
                       "webm",
                       {"libvpx-vp9", "libvpx", NULL},
                       "VP9 (libvpx-vp9) or VP8 (libvpx)"},
    [BC_VIDEO_MP4] = {"mp4",
                      "mp4",
                      {"libx264", "mpeg4", NULL},
                      "H.264 (libx264) or MPEG-4 (mpeg4)"},
    [BC_VIDEO_GIF] = {"gif", "gif", {"gif", NULL, NULL}, "GIF (gif)"},
    [BC_VIDEO_APNG] = {"apng", "apng", {"apng", NULL, NULL}, "APNG (apng)"},
};

bc_video_def bc_video_def_default(void)
{
    bc_video_def d;
    memset(&d, 0, sizeof d);
    d.format = BC_VIDEO_AUTO;
    d.width = 0;
    d.height = 0;
    d.fps = 25;
    d.pixels = BC_VIDEO_RGBA;
    return d;
}

int bc_video_format_find(const char *name)
{
    if (!name)
        return -1;
    for (int f = BC_VIDEO_WEBM; f <= BC_VIDEO_APNG; f++)
        if (strcasecmp(name, k_formats[f].name) == 0)
            return f;
    return -1;
}

const char *bc_video_format_name(bc_video_format format)
{
    return format >= BC_VIDEO_WEBM && format <= BC_VIDEO_APNG ? k_formats[format].name : "auto";
}

/* The format of a path's extension, or -1. */
static int format_of_path(const char *path)
{
    const char *slash = strrchr(path, '/');
    const char *dot = strrchr(path, '.');
    if (!dot || (slash && dot < slash))
        return -1;
    if (strcasecmp(dot + 1, "png") == 0)
        return BC_VIDEO_APNG;
    return bc_video_format_find(dot + 1);
}

static enum AVPixelFormat input_format(bc_video_pixels p)
{
    return p == BC_VIDEO_RGB      ? AV_PIX_FMT_RGB24
           : p == BC_VIDEO_ARGB32 ? AV_PIX_FMT_RGB32
                                  : AV_PIX_FMT_RGBA;
}

static int input_bytes(bc_video_pixels p) { return p == BC_VIDEO_RGB ? 3 : 4; }

static enum AVPixelFormat encoder_format(bc_video_format f)
{
    return f == BC_VIDEO_GIF    ? AV_PIX_FMT_PAL8
           : f == BC_VIDEO_APNG ? AV_PIX_FMT_RGB24
                                : AV_PIX_FMT_YUV420P;
}

/* ---- open --------------------------------------------------------------------------------- */

static void release(bc_video *v)
{
    if (v->io_open) {
        avio_closep(&v->fmt->pb);
        v->io_open = 0;
    }
    avcodec_free_context(&v->enc);
    avformat_free_context(v->fmt);
    v->fmt = NULL;
    sws_freeContext(v->sws);
    v->sws = NULL;
    av_frame_free(&v->stage);
    av_frame_free(&v->picture);
    av_packet_free(&v->pkt);
    bc_free(v->inverse);
    bc_free(v);
}

static int check_def(const char *path, const bc_video_def *d)
{
    if (!path || !path[0])
        return bc_error(BC_ERR_INVALID, "video path: must not be empty");
    if (strlen(path) >= VIDEO_PATH_MAX - 8)
        return bc_error(BC_ERR_INVALID, "video path '%.64s...': longer than %d characters", path,
                        VIDEO_PATH_MAX - 8);
    if (!d)
        return bc_error(BC_ERR_INVALID, "video '%s': the definition must not be NULL", path);
    if (d->width < 1 || d->width > 8192)
        return bc_error(BC_ERR_INVALID, "video width = %d px: must be in [1, 8192]", d->width);
    if (d->height < 1 || d->height > 8192)
        return bc_error(BC_ERR_INVALID, "video height = %d px: must be in [1, 8192]", d->height);
    int s = bc_check_range("video fps", d->fps, "1/s", 0.1, false, 1000, false);
    if (s)
        return s;
    if (d->pixels != BC_VIDEO_RGBA && d->pixels != BC_VIDEO_RGB && d->pixels != BC_VIDEO_ARGB32)
        return bc_error(BC_ERR_INVALID,
                        "video pixels = %d: must be BC_VIDEO_RGBA, BC_VIDEO_RGB or "
                        "BC_VIDEO_ARGB32",
                        (int)d->pixels);
    if (d->format < BC_VIDEO_AUTO || d->format > BC_VIDEO_APNG)
        return bc_error(BC_ERR_INVALID,
                        "video format = %d: must be BC_VIDEO_AUTO, _WEBM, _MP4, "
                        "_GIF or _APNG",
                        (int)d->format);
    return BC_OK;
}

/* The encoder's settings: quality, speed, one thread. */
static void encoder_options(bc_video *v, AVDictionary **opts)
{
    AVCodecContext *c = v->enc;
    const char *name = v->codec->name;
    c->thread_count = 1;
    c->flags |= AV_CODEC_FLAG_BITEXACT;
    int fps = (int)fmin(fmax(lround(v->def.fps), 1), 250);
    if (v->format == BC_VIDEO_WEBM || v->format == BC_VIDEO_MP4) {
        c->gop_size = 2 * fps; /* a key frame every 2 s: seeking in a player */
        c->color_range = AVCOL_RANGE_MPEG;
        c->colorspace = AVCOL_SPC_SMPTE170M;
        c->color_primaries = AVCOL_PRI_SMPTE170M;
        c->color_trc = AVCOL_TRC_SMPTE170M;
    }
    if (strcmp(name, "libvpx-vp9") == 0) {
        c->bit_rate = 0; /* constant quality */
        av_dict_set(opts, "crf", "23", 0);
        av_dict_set(opts, "deadline", "realtime", 0);
        av_dict_set(opts, "cpu-used", "6", 0);
        av_dict_set(opts, "row-mt", "0", 0);
    } else if (strcmp(name, "libvpx") == 0) {
        c->bit_rate = 4000000;
        av_dict_set(opts, "crf", "8", 0);
        av_dict_set(opts, "deadline", "good", 0);
        av_dict_set(opts, "cpu-used", "5", 0);
    } else if (strcmp(name, "libx264") == 0) {
        av_dict_set(opts, "preset", "fast", 0);
        av_dict_set(opts, "crf", "18", 0);
    } else if (strcmp(name, "mpeg4") == 0) {
        c->flags |= AV_CODEC_FLAG_QSCALE;
        c->global_quality = 2 * FF_QP2LAMBDA;
    }
}

int bc_video_open(const char *path, const bc_video_def *def, bc_video **out)
{
    if (!out)
        return bc_error(BC_ERR_INVALID, "bc_video_open: out must not be NULL");
    *out = NULL;
    int s = check_def(path, def);
    if (s)
        return s;
    int format = def->format != BC_VIDEO_AUTO ? (int)def->format : format_of_path(path);
    if (format < 0)
        return bc_error(BC_ERR_INVALID,
                        "video path '%s': unknown format (its extension must be "
                        ".webm, .mp4, .gif or .apng, or the format named)",
                        path);
    if ((s = ff_ready(path)))
        return s;
    av_log_set_callback(quiet_log);
    g_av_message[0] = '\0';
    const format_info *fi = &k_formats[format];
    const AVCodec *codec = NULL;
    for (int k = 0; !codec && fi->encoders[k]; k++)
        codec = avcodec_find_encoder_by_name(fi->encoders[k]);
    if (!codec)
        return bc_error(BC_ERR_INVALID,
                        "video path '%s': format %s needs the encoder %s, which "
                        "this FFmpeg build lacks",
                        path, fi->name, fi->describe);

    bc_video *v = bc_calloc(1, sizeof *v);
    if (!v)
        return bc_error(BC_ERR_NOMEM, "video path '%s': out of memory", path);
    v->def = *def;
    v->format = (bc_video_format)format;
    v->codec = codec;
    snprintf(v->path, sizeof v->path, "%s", path);
    const char *slash = strrchr(path, '/');
    int dir = slash ? (int)(slash - path + 1) : 0;
    snprintf(v->tmp, sizeof v->tmp, "%.*s.%s.tmp", dir, path, path + dir);
    v->width = v->format == BC_VIDEO_WEBM || v->format == BC_VIDEO_MP4 ? (def->width + 1) & ~1
                                                                       : def->width;
    v->height = v->format == BC_VIDEO_WEBM || v->format == BC_VIDEO_MP4 ? (def->height + 1) & ~1
                                                                        : def->height;

    int r = avformat_alloc_output_context2(&v->fmt, NULL, fi->muxer, v->tmp);
    if (r < 0 || !v->fmt) {
        s = av_fail(r == AVERROR(ENOMEM) ? BC_ERR_NOMEM : BC_ERR_INVALID, v, "no muxer", r);
        release(v);
        return s;
    }
    v->fmt->flags |= AVFMT_FLAG_BITEXACT;
    v->st = avformat_new_stream(v->fmt, NULL);
    v->enc = avcodec_alloc_context3(codec);
    v->pkt = av_packet_alloc();
    v->stage = av_frame_alloc();
    v->picture = av_frame_alloc();
    if (!v->st || !v->enc || !v->pkt || !v->stage || !v->picture) {
        release(v);
        return bc_error(BC_ERR_NOMEM, "video path '%s': out of memory", path);
    }
    AVRational rate = av_d2q(def->fps, 100000);
    v->enc->width = v->width;
    v->enc->height = v->height;
    v->enc->pix_fmt = encoder_format(v->format);
    v->enc->framerate = rate;
    v->enc->time_base = av_inv_q(rate);
    v->enc->sample_aspect_ratio = (AVRational){1, 1};
    if (v->fmt->oformat->flags & AVFMT_GLOBALHEADER)
        v->enc->flags |= AV_CODEC_FLAG_GLOBAL_HEADER;
    AVDictionary *opts = NULL;
    encoder_options(v, &opts);
    r = avcodec_open2(v->enc, codec, &opts);
    av_dict_free(&opts);
    if (r < 0) {
        s = av_fail(r == AVERROR(ENOMEM) ? BC_ERR_NOMEM : BC_ERR_INVALID, v,
                    "the encoder did not open", r);
        release(v);
        return s;
    }
    r = avcodec_parameters_from_context(v->st->codecpar, v->enc);
    v->st->time_base = v->enc->time_base;
    v->st->avg_frame_rate = rate;
    v->st->sample_aspect_ratio = v->enc->sample_aspect_ratio;
    if (r < 0) {
        release(v);
        return bc_error(BC_ERR_NOMEM, "video path '%s': out of memory", path);
    }

    v->stage->format = input_format(def->pixels);
    v->stage->width = v->width;
    v->stage->height = v->height;
    v->picture->format = v->enc->pix_fmt;
    v->picture->width = v->width;
    v->picture->height = v->height;
    if (av_frame_get_buffer(v->stage, 0) < 0 || av_frame_get_buffer(v->picture, 0) < 0) {
        release(v);
        return bc_error(BC_ERR_NOMEM, "video path '%s': out of memory for the frames", path);
    }
    if (v->format != BC_VIDEO_GIF)
        v->sws = sws_getContext(v->width, v->height, input_format(def->pixels), v->width, v->height,
                                v->enc->pix_fmt, SWS_BICUBIC | SWS_ACCURATE_RND | SWS_BITEXACT,
                                NULL, NULL, NULL);
    if (!v->sws && v->format != BC_VIDEO_GIF) {
        s = av_fail(BC_ERR_NOMEM, v, "the pixel conversion could not be set up", 0);
        release(v);
        return s;
    }
    if (v->format == BC_VIDEO_WEBM || v->format == BC_VIDEO_MP4) {
        /* BT.601, limited range, as tagged */
        const int *coef = sws_getCoefficients(SWS_CS_ITU601);
        sws_setColorspaceDetails(v->sws, coef, 1, coef, 0, 0, 1 << 16, 1 << 16);
    }

    r = avio_open(&v->fmt->pb, v->tmp, AVIO_FLAG_WRITE);
    if (r < 0) {
        s = av_fail(BC_ERR_IO, v, "cannot open", r);
        release(v);
        return s;
    }
    v->io_open = 1;
    AVDictionary *mux = NULL;
    if (v->format == BC_VIDEO_GIF)
        av_dict_set(&mux, "loop", "0", 0);
    if (v->format == BC_VIDEO_APNG)
        av_dict_set(&mux, "plays", "0", 0);
    if (v->format == BC_VIDEO_MP4)
        av_dict_set(&mux, "movflags", "+faststart", 0);
    r = avformat_write_header(v->fmt, &mux);
    av_dict_free(&mux);
    if (r < 0) {
        s = av_fail(BC_ERR_IO, v, "cannot write its header", r);
        bc_video_abort(v);
        return s;
    }
    v->muxing = 1;
    *out = v;
    return BC_OK;
}

/* ---- GIF's palette --------------------------------------------------------------------------
 * A GIF holds 256 colours. The pictures drawn here are plots: a white field, black and grey
 * text and axes (grey where they are antialiased), a few colours of lines. A fixed
 * palette (FFmpeg's 3-3-2 bgr8) has no true greys and dithers them into yellow and blue
 * speckle; so the palette is made for the video from its first frame: a ramp of 32 greys
 * (every 8.2 levels), a 4 x 4 x 4 cube for colours that appear later, and the first
 * frame's most frequent colours (the mean of each 4-bit-a-channel bin) up to 255, the last
 * entry left transparent for the encoder's frame-to-frame differences. Each pixel takes
 * the entry nearest the centre of its 5-bit-a-channel cell (a table of 32768 entries built
 * once), without dithering: a flat colour of the first frame comes back exact, any other
 * within half a palette step. */
enum { GIF_GREYS = 32, GIF_OPAQUE = 255, GIF_BINS = 4096, GIF_CELLS = 32768 };

static void pixel_rgb(const uint8_t *p, bc_video_pixels layout, int c[3])
{
    if (layout == BC_VIDEO_ARGB32) {
        uint32_t w;
        memcpy(&w, p, 4);
        c[0] = (int)(w >> 16 & 255), c[1] = (int)(w >> 8 & 255), c[2] = (int)(w & 255);
    } else {
        c[0] = p[0], c[1] = p[1], c[2] = p[2];
    }
}

static uint32_t opaque(int r, int g, int b)
{
    return 0xff000000u | (uint32_t)r << 16 | (uint32_t)g << 8 | (uint32_t)b;
}

typedef struct gif_bin {
    long count;
    double sum[3];
    int index;
} gif_bin;

static int bin_order(const void *a, const void *b)
{
    const gif_bin *x = a, *y = b;
    if (x->count != y->count)
        return x->count > y->count ? -1 : 1;
    return x->index - y->index;
}

static int gif_palette(bc_video *v)
{
    uint32_t *pal = v->palette;
    int n = 0;
    for (int k = 0; k < GIF_GREYS; k++) {
        int g = (k * 255 + 15) / 31;
        pal[n++] = opaque(g, g, g);
    }
    for (int r = 0; r < 4; r++)
        for (int g = 0; g < 4; g++)
            for (int b = 0; b < 4; b++)
                if (!(r == g && g == b))
                    pal[n++] = opaque(85 * r, 85 * g, 85 * b);
    gif_bin *bins = bc_calloc(GIF_BINS, sizeof *bins);
    v->inverse = bc_malloc(GIF_CELLS);
    if (!bins || !v->inverse) {
        bc_free(bins);
        return bc_error(BC_ERR_NOMEM, "video path '%s': out of memory for the palette", v->path);
    }
    const int bpp = input_bytes(v->def.pixels);
    for (int y = 0; y < v->height; y++) {
        const uint8_t *row = v->stage->data[0] + (size_t)y * (size_t)v->stage->linesize[0];
        for (int x = 0; x < v->width; x++) {
            int c[3];
            pixel_rgb(row + (size_t)x * (size_t)bpp, v->def.pixels, c);
            gif_bin *b = &bins[(c[0] >> 4) << 8 | (c[1] >> 4) << 4 | c[2] >> 4];
            b->count++;
            for (int k = 0; k < 3; k++)
                b->sum[k] += c[k];
        }
    }
    for (int k = 0; k < GIF_BINS; k++)
        bins[k].index = k;
    qsort(bins, GIF_BINS, sizeof *bins, bin_order);
    for (int k = 0; k < GIF_BINS && n < GIF_OPAQUE && bins[k].count > 0; k++) {
        int c[3];
        for (int j = 0; j < 3; j++)
            c[j] = (int)lround(bins[k].sum[j] / (double)bins[k].count);
        int have = 0;
        for (int e = 0; e < n && !have; e++)
            have = abs((int)(pal[e] >> 16 & 255) - c[0]) <= 1 &&
                   abs((int)(pal[e] >> 8 & 255) - c[1]) <= 1 &&
                   abs((int)(pal[e] & 255) - c[2]) <= 1;
        if (!have)
            pal[n++] = opaque(c[0], c[1], c[2]);
    }
    bc_free(bins);
    int opaque_n = n;
    while (n < 256)
        pal[n++] = 0; /* transparent: the encoder's for unchanged pixels */
    for (int cell = 0; cell < GIF_CELLS; cell++) {
        int c[3] = {(cell >> 10 & 31) * 8 + 4, (cell >> 5 & 31) * 8 + 4, (cell & 31) * 8 + 4};
        long best = -1;
        int pick = 0;
        for (int e = 0; e < opaque_n; e++) {
            long dr = (long)(pal[e] >> 16 & 255) - c[0], dg = (long)(pal[e] >> 8 & 255) - c[1],
                 db = (long)(pal[e] & 255) - c[2];
            long d = dr * dr + dg * dg + db * db;
            if (best < 0 || d < best)
                best = d, pick = e;
        }
        v->inverse[cell] = (unsigned char)pick;
    }
    return BC_OK;
}

/* The staged frame as palette indices (the palette made from the first). */
static int gif_indices(bc_video *v)
{
    if (!v->inverse) {
        int s = gif_palette(v);
        if (s)
            return s;
    }
    const int bpp = input_bytes(v->def.pixels);
    for (int y = 0; y < v->height; y++) {
        const uint8_t *row = v->stage->data[0] + (size_t)y * (size_t)v->stage->linesize[0];
        uint8_t *out = v->picture->data[0] + (size_t)y * (size_t)v->picture->linesize[0];
        for (int x = 0; x < v->width; x++) {
            int c[3];
            pixel_rgb(row + (size_t)x * (size_t)bpp, v->def.pixels, c);
            out[x] = v->inverse[(c[0] >> 3) << 10 | (c[1] >> 3) << 5 | c[2] >> 3];
        }
    }
    memcpy(v->picture->data[1], v->palette, sizeof v->palette);
    return BC_OK;
}

/* ---- frames ------------------------------------------------------------------------------- */

/* Send a picture (NULL: the end) and write every packet the encoder gives back. */
static int encode(bc_video *v, const AVFrame *picture)
{
    int r = avcodec_send_frame(v->enc, picture);
    if (r < 0)
        return av_fail(r == AVERROR(ENOMEM) ? BC_ERR_NOMEM : BC_ERR_IO, v, "encoding failed", r);
    for (;;) {
        r = avcodec_receive_packet(v->enc, v->pkt);
        if (r == AVERROR(EAGAIN) || r == AVERROR_EOF)
            return BC_OK;
        if (r < 0)
            return av_fail(r == AVERROR(ENOMEM) ? BC_ERR_NOMEM : BC_ERR_IO, v, "encoding failed",
                           r);
        if (v->pkt->duration <= 0)
            v->pkt->duration = 1; /* one frame, in the encoder's time base */
        av_packet_rescale_ts(v->pkt, v->enc->time_base, v->st->time_base);
        v->pkt->stream_index = v->st->index;
        r = av_interleaved_write_frame(v->fmt, v->pkt);
        if (r < 0)
            return av_fail(r == AVERROR(ENOMEM) ? BC_ERR_NOMEM : BC_ERR_IO, v, "cannot write", r);
    }
}

int bc_video_frame(bc_video *v, const unsigned char *pixels, int stride)
{
    if (!v)
        return bc_error(BC_ERR_INVALID, "bc_video_frame: the video must not be NULL");
    if (v->failed)
        return bc_error(BC_ERR_INVALID, "video path '%s': an earlier frame failed: abort it",
                        v->path);
    const int bpp = input_bytes(v->def.pixels), row = v->def.width * bpp;
    if (!pixels)
        return bc_error(BC_ERR_INVALID, "video path '%s': frame %d: the pixels must not be NULL",
                        v->path, v->frames);
    if (stride < row)
        return bc_error(BC_ERR_INVALID,
                        "video path '%s': frame %d: stride = %d bytes: must be "
                        ">= %d (width x %d bytes)",
                        v->path, v->frames, stride, row, bpp);
    v->failed = 1;
    g_av_message[0] = '\0';
    if (av_frame_make_writable(v->picture) < 0 || av_frame_make_writable(v->stage) < 0)
        return bc_error(BC_ERR_NOMEM, "video path '%s': out of memory", v->path);
    uint8_t *dst = v->stage->data[0];
    const int ls = v->stage->linesize[0];
    for (int y = 0; y < v->height; y++) {
        int sy = y < v->def.height ? y : v->def.height - 1;
        uint8_t *d = dst + (size_t)y * (size_t)ls;
        memcpy(d, pixels + (size_t)sy * (size_t)stride, (size_t)row);
        for (int x = v->def.width; x < v->width; x++)
            memcpy(d + (size_t)x * (size_t)bpp, d + (size_t)(v->def.width - 1) * (size_t)bpp,
                   (size_t)bpp);
    }
    int s = BC_OK;
    if (v->format == BC_VIDEO_GIF)
        s = gif_indices(v);
    else
        sws_scale(v->sws, (const uint8_t *const *)v->stage->data, v->stage->linesize, 0, v->height,
                  v->picture->data, v->picture->linesize);
    if (s)
        return s;
    v->picture->pts = v->frames;
    s = encode(v, v->picture);
    if (s)
        return s;
    v->frames++;
    v->failed = 0;
    return BC_OK;
}

/* ---- the end ------------------------------------------------------------------------------ */

void bc_video_abort(bc_video *v)
{
    if (!v)
        return;
    int had = v->io_open;
    /* The muxer finished into the file about to be removed: GIF's muxer, which holds back
     * a packet to learn its delay, frees it only when its trailer is written. */
    if (v->muxing) {
        v->muxing = 0;
        av_write_trailer(v->fmt);
    }
    if (v->io_open) {
        avio_closep(&v->fmt->pb);
        v->io_open = 0;
    }
    if (had)
        remove(v->tmp);
    release(v);
}

int bc_video_close(bc_video *v)
{
    if (!v)
        return BC_OK;
    int s = BC_OK;
    g_av_message[0] = '\0';
    if (v->failed)
        s = bc_error(BC_ERR_INVALID, "video path '%s': a frame failed: not written", v->path);
    else if (v->frames == 0)
        s = bc_error(BC_ERR_INVALID, "video path '%s': no frames: not written", v->path);
    else
        s = encode(v, NULL);
    if (s == BC_OK) {
        v->muxing = 0;
        int r = av_write_trailer(v->fmt);
        if (r < 0)
            s = av_fail(BC_ERR_IO, v, "cannot write", r);
    }
    if (s == BC_OK) {
        int bad = v->fmt->pb->error;
        int r = avio_closep(&v->fmt->pb);
        v->io_open = 0;
        if (bad < 0 || r < 0) {
            s = av_fail(BC_ERR_IO, v, "cannot write", bad < 0 ? bad : r);
            remove(v->tmp);
        } else if (rename(v->tmp, v->path) != 0) {
            s = bc_error(BC_ERR_IO, "video path '%s': cannot write: %s", v->path, strerror(errno));
            remove(v->tmp);
        }
    }
    if (s != BC_OK) {
        bc_video_abort(v);
        return s;
    }
    release(v);
    return BC_OK;
}

const char *bc_video_encoder(const bc_video *v) { return v ? v->codec->name : ""; }

const char *bc_video_temp_path(const bc_video *v) { return v ? v->tmp : ""; }

int bc_video_frame_count(const bc_video *v) { return v ? v->frames : 0; }
