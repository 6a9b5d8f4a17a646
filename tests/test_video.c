/* Motion videos (video.h): synthetic frames (a square moving over a coloured background)
 * encoded in each format and decoded back with libavformat and libavcodec: the number of
 * frames, the size, the duration, the colours of the first and last frames and of the
 * square where it ends; two encodes of the same frames are the same bytes; every error
 * path leaves no file behind. One decoded frame is kept as a PNG to look at
 * (BC_VALIDATION_DIR/video/). */
#include "bubblecast/video.h"
#include "test.h"

#include <cairo.h>
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libswscale/swscale.h>

#include <dirent.h>
#include <stdint.h>
#include <stdlib.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

static char g_dir[256];

static const unsigned char k_background[3] = {200, 220, 240};
static const unsigned char k_square[3] = {190, 40, 50};
enum { SQUARE = 24 };

/* Frame k of n: the square from the left edge to the right, at mid-height. */
static int square_x(int k, int n, int width) { return 4 + (width - SQUARE - 8) * k / (n - 1); }

static void draw_frame(unsigned char *rgba, int width, int height, int stride, int k, int n)
{
    int x0 = square_x(k, n, width), y0 = height / 2 - SQUARE / 2;
    for (int y = 0; y < height; y++)
        for (int x = 0; x < width; x++) {
            unsigned char *p = rgba + (size_t)y * (size_t)stride + 4 * (size_t)x;
            int in = x >= x0 && x < x0 + SQUARE && y >= y0 && y < y0 + SQUARE;
            const unsigned char *c = in ? k_square : k_background;
            p[0] = c[0], p[1] = c[1], p[2] = c[2], p[3] = 255;
        }
}

/* The exact mean colour of frame k over the whole picture. */
static void input_mean(int k, int n, int width, int height, double mean[3])
{
    double a = (double)SQUARE * SQUARE / ((double)width * height);
    (void)k, (void)n;
    for (int c = 0; c < 3; c++)
        mean[c] = a * k_square[c] + (1 - a) * k_background[c];
}

static int encode(const char *path, bc_video_format format, int width, int height, int n,
                  double fps, char *encoder, size_t size)
{
    bc_video_def d = bc_video_def_default();
    d.format = format;
    d.width = width;
    d.height = height;
    d.fps = fps;
    d.pixels = BC_VIDEO_RGBA;
    bc_video *v = NULL;
    int s = bc_video_open(path, &d, &v);
    if (s)
        return s;
    if (encoder)
        snprintf(encoder, size, "%s", bc_video_encoder(v));
    int stride = 4 * width + 12; /* rows with padding, as a cairo surface may have */
    unsigned char *rgba = malloc((size_t)stride * (size_t)height);
    for (int k = 0; k < n && s == BC_OK; k++) {
        draw_frame(rgba, width, height, stride, k, n);
        s = bc_video_frame(v, rgba, stride);
    }
    free(rgba);
    if (s) {
        bc_video_abort(v);
        return s;
    }
    return bc_video_close(v);
}

typedef struct decoded {
    int frames, width, height;
    double duration;    ///< [s], the container's (NaN if it gives none: APNG)
    double played;      ///< [s], from the first frame's start to the last's end
    double first[3];    ///< mean colour of the first frame
    double last[3];     ///< of the last
    double last_box[3]; ///< of the last frame inside the square's place, 4 px in
    int ok;
} decoded;

/* Mean colour of an RGB24 picture over [x0, x1) x [y0, y1). */
static void mean_rgb(const uint8_t *p, int ls, int x0, int x1, int y0, int y1, double m[3])
{
    double s[3] = {0, 0, 0};
    for (int y = y0; y < y1; y++)
        for (int x = x0; x < x1; x++)
            for (int c = 0; c < 3; c++)
                s[c] += p[(size_t)y * (size_t)ls + 3 * (size_t)x + (size_t)c];
    for (int c = 0; c < 3; c++)
        m[c] = s[c] / ((double)(x1 - x0) * (y1 - y0));
}

/* Save an RGB24 picture as PNG with cairo. */
static void save_png(const uint8_t *p, int ls, int width, int height, const char *path)
{
    cairo_surface_t *s = cairo_image_surface_create(CAIRO_FORMAT_RGB24, width, height);
    unsigned char *d = cairo_image_surface_get_data(s);
    int ds = cairo_image_surface_get_stride(s);
    cairo_surface_flush(s);
    for (int y = 0; y < height; y++)
        for (int x = 0; x < width; x++) {
            const uint8_t *q = p + (size_t)y * (size_t)ls + 3 * (size_t)x;
            uint32_t w = 0xff000000u | (uint32_t)q[0] << 16 | (uint32_t)q[1] << 8 | q[2];
            memcpy(d + (size_t)y * (size_t)ds + 4 * (size_t)x, &w, 4);
        }
    cairo_surface_mark_dirty(s);
    cairo_surface_write_to_png(s, path);
    cairo_surface_destroy(s);
}

/* Decode every frame of path; the means over the frames' width x height (the stored
 * picture may be padded to even). keep_png: the middle frame as a PNG. */
static decoded decode(const char *path, int width, int height, int n, const char *keep_png)
{
    decoded out;
    memset(&out, 0, sizeof out);
    AVFormatContext *fmt = NULL;
    if (avformat_open_input(&fmt, path, NULL, NULL) < 0)
        return out;
    AVCodecContext *dec = NULL;
    AVFrame *f = av_frame_alloc(), *rgb = av_frame_alloc();
    AVPacket *pkt = av_packet_alloc();
    struct SwsContext *sws = NULL;
    int si = -1;
    if (avformat_find_stream_info(fmt, NULL) < 0)
        goto done;
    const AVCodec *codec = NULL;
    si = av_find_best_stream(fmt, AVMEDIA_TYPE_VIDEO, -1, -1, &codec, 0);
    if (si < 0 || !codec)
        goto done;
    dec = avcodec_alloc_context3(codec);
    avcodec_parameters_to_context(dec, fmt->streams[si]->codecpar);
    dec->thread_count = 1;
    if (avcodec_open2(dec, codec, NULL) < 0)
        goto done;
    out.width = dec->width;
    out.height = dec->height;
    out.duration = fmt->duration > 0 ? fmt->duration / (double)AV_TIME_BASE : NAN;
    int eof = 0;
    int64_t first_pts = 0;
    while (!eof) {
        int r = av_read_frame(fmt, pkt);
        if (r < 0) {
            eof = 1;
            avcodec_send_packet(dec, NULL);
        } else if (pkt->stream_index == si) {
            avcodec_send_packet(dec, pkt);
        }
        av_packet_unref(pkt);
        while (avcodec_receive_frame(dec, f) == 0) {
            if (!sws) {
                sws = sws_getContext(
                    f->width, f->height, f->format, f->width, f->height, AV_PIX_FMT_RGB24,
                    SWS_BICUBIC | SWS_ACCURATE_RND | SWS_FULL_CHR_H_INT, NULL, NULL, NULL);
                rgb->format = AV_PIX_FMT_RGB24;
                rgb->width = f->width;
                rgb->height = f->height;
                av_frame_get_buffer(rgb, 0);
                const int *coef = sws_getCoefficients(SWS_CS_ITU601);
                int full = f->color_range == AVCOL_RANGE_JPEG;
                sws_setColorspaceDetails(sws, coef, full, coef, 1, 0, 1 << 16, 1 << 16);
            }
            sws_scale(sws, (const uint8_t *const *)f->data, f->linesize, 0, f->height, rgb->data,
                      rgb->linesize);
            double m[3];
            mean_rgb(rgb->data[0], rgb->linesize[0], 0, width, 0, height, m);
            AVRational tb = fmt->streams[si]->time_base;
            int64_t pts = f->best_effort_timestamp;
            if (out.frames == 0) {
                memcpy(out.first, m, sizeof m);
                first_pts = pts;
            }
            out.played = (double)(pts - first_pts + f->pkt_duration) * av_q2d(tb);
            memcpy(out.last, m, sizeof m);
            int x0 = square_x(n - 1, n, width), y0 = height / 2 - SQUARE / 2;
            mean_rgb(rgb->data[0], rgb->linesize[0], x0 + 4, x0 + SQUARE - 4, y0 + 4,
                     y0 + SQUARE - 4, out.last_box);
            if (keep_png && out.frames == n / 2)
                save_png(rgb->data[0], rgb->linesize[0], width, height, keep_png);
            out.frames++;
        }
    }
    out.ok = 1;
done:
    sws_freeContext(sws);
    av_packet_free(&pkt);
    av_frame_free(&f);
    av_frame_free(&rgb);
    avcodec_free_context(&dec);
    avformat_close_input(&fmt);
    return out;
}

static long file_size(const char *path)
{
    struct stat st;
    return stat(path, &st) == 0 ? (long)st.st_size : -1;
}

static int same_bytes(const char *a, const char *b)
{
    FILE *fa = fopen(a, "rb"), *fb = fopen(b, "rb");
    int same = fa && fb;
    while (same) {
        int ca = fgetc(fa), cb = fgetc(fb);
        if (ca != cb)
            same = 0;
        if (ca == EOF || cb == EOF)
            break;
    }
    if (fa)
        fclose(fa);
    if (fb)
        fclose(fb);
    return same;
}

static int opendir_ok(const char *dir)
{
    DIR *d = opendir(dir);
    if (d)
        closedir(d);
    return d != NULL;
}

/* Files in g_dir whose name starts with a dot (a temporary left behind). */
static int hidden_files(const char *dir)
{
    DIR *d = opendir(dir);
    int n = 0;
    struct dirent *e;
    while (d && (e = readdir(d)))
        if (e->d_name[0] == '.' && strcmp(e->d_name, ".") && strcmp(e->d_name, ".."))
            n++;
    if (d)
        closedir(d);
    return n;
}

/* Each format: the largest error of a mean colour [levels of 255] the codec justifies,
 * over the whole picture and over the square's inside: APNG is lossless (exact); GIF's
 * palette holds the first frame's flat colours exactly (the square's and the background's
 * are among them; 0.00 seen), rounded to whole levels (0.5); VP9 and H.264 at high
 * quality (crf 23, 18) keep a flat area within a level or two (the BT.601 round trip
 * through 8-bit Y'CbCr alone is within 1; 1.0 seen), the square's inside, near edges that
 * the 4:2:0 chroma blurs, within a few. */
typedef struct format_case {
    bc_video_format format;
    const char *ext;
    double tol_mean;
    double tol_box;
} format_case;

static const format_case k_cases[] = {
    {BC_VIDEO_WEBM, "webm", 2, 4},
    {BC_VIDEO_MP4, "mp4", 2, 4},
    {BC_VIDEO_GIF, "gif", 0.5, 0.5},
    {BC_VIDEO_APNG, "apng", 1e-9, 1e-9},
};

static void check_format(const format_case *fc, int width, int height)
{
    const int n = 30;
    const double fps = 12.5;
    char a[400], b[400], png[600], enc[32] = "";
    snprintf(a, sizeof a, "%s/square_%dx%d.%s", g_dir, width, height, fc->ext);
    snprintf(b, sizeof b, "%s/again_%dx%d.%s", g_dir, width, height, fc->ext);
    CHECK_OK(encode(a, BC_VIDEO_AUTO, width, height, n, fps, enc, sizeof enc));
    CHECK_OK(encode(b, fc->format, width, height, n, fps, NULL, 0));
    printf("  %s %dx%d: encoder %s, %ld bytes\n", fc->ext, width, height, enc, file_size(a));
    CHECK(file_size(a) > 0);
    CHECK(same_bytes(a, b));
    const char *vdir = getenv("BC_VALIDATION_DIR");
    png[0] = '\0';
    if (vdir) {
        char sub[500];
        snprintf(sub, sizeof sub, "%s/video", vdir);
        mkdir(sub, 0777);
        snprintf(png, sizeof png, "%s/decoded_%s_%dx%d.png", sub, fc->ext, width, height);
    }
    decoded d = decode(a, width, height, n, png[0] ? png : NULL);
    CHECK(d.ok);
    CHECK(d.frames == n);
    int even = fc->format == BC_VIDEO_WEBM || fc->format == BC_VIDEO_MP4;
    CHECK(d.width == (even ? (width + 1) / 2 * 2 : width));
    CHECK(d.height == (even ? (height + 1) / 2 * 2 : height));
    if (fc->format != BC_VIDEO_APNG)
        CHECK_ABS(d.duration, n / fps, 1 / fps);
    CHECK_ABS(d.played, n / fps, 1 / fps);
    double first[3], last[3];
    input_mean(0, n, width, height, first);
    input_mean(n - 1, n, width, height, last);
    for (int c = 0; c < 3; c++) {
        CHECK_ABS(d.first[c], first[c], fc->tol_mean);
        CHECK_ABS(d.last[c], last[c], fc->tol_mean);
        CHECK_ABS(d.last_box[c], k_square[c], fc->tol_box);
    }
    printf("  %s: frames %d, %dx%d, %.4g s (played %.4g s); first mean %.2f %.2f %.2f (exact %.2f "
           "%.2f %.2f), "
           "square %.1f %.1f %.1f\n",
           fc->ext, d.frames, d.width, d.height, d.duration, d.played, d.first[0], d.first[1],
           d.first[2], first[0], first[1], first[2], d.last_box[0], d.last_box[1], d.last_box[2]);
    CHECK(hidden_files(g_dir) == 0);
    remove(b);
}

static void test_formats(void)
{
    for (size_t k = 0; k < sizeof k_cases / sizeof k_cases[0]; k++)
        check_format(&k_cases[k], 160, 120);
}

/* An odd size: WebM and MP4 store it padded to even, the others as it is. */
static void test_odd_size(void)
{
    for (size_t k = 0; k < sizeof k_cases / sizeof k_cases[0]; k++)
        check_format(&k_cases[k], 161, 99);
}

static void test_errors(void)
{
    char path[400];
    bc_video *v = (bc_video *)&v;
    bc_video_def d = bc_video_def_default();
    d.width = 32, d.height = 32;
    snprintf(path, sizeof path, "%s/motion.avi", g_dir);
    CHECK_STATUS(bc_video_open(path, &d, &v), BC_ERR_INVALID);
    CHECK_MESSAGE("unknown format");
    CHECK(v == NULL);
    snprintf(path, sizeof path, "%s/motion", g_dir);
    CHECK_STATUS(bc_video_open(path, &d, &v), BC_ERR_INVALID);
    CHECK_STATUS(bc_video_format_find("mkv"), -1);
    CHECK(bc_video_format_find("WebM") == BC_VIDEO_WEBM);
    CHECK(strcmp(bc_video_format_name(BC_VIDEO_APNG), "apng") == 0);
    /* a named format whatever the extension */
    d.format = BC_VIDEO_GIF;
    snprintf(path, sizeof path, "%s/named.anim", g_dir);
    CHECK_OK(encode(path, BC_VIDEO_GIF, 32, 32, 3, 10, NULL, 0));
    decoded g = decode(path, 32, 32, 3, NULL);
    CHECK(g.ok && g.frames == 3);
    remove(path);
    d.format = BC_VIDEO_AUTO;
    /* a directory that does not exist, a path under a file: BC_ERR_IO, nothing made */
    snprintf(path, sizeof path, "%s/missing/motion.webm", g_dir);
    CHECK_STATUS(bc_video_open(path, &d, &v), BC_ERR_IO);
    CHECK_MESSAGE("motion.webm");
    CHECK_MESSAGE("cannot open");
    CHECK(v == NULL);
    char file[400];
    snprintf(file, sizeof file, "%s/plain", g_dir);
    FILE *f = fopen(file, "w");
    fclose(f);
    snprintf(path, sizeof path, "%s/plain/motion.mp4", g_dir);
    CHECK_STATUS(bc_video_open(path, &d, &v), BC_ERR_IO);
    remove(file);
    /* an unwritable directory (unless we are root, who may write anywhere) */
    char ro[300];
    snprintf(ro, sizeof ro, "%s/readonly", g_dir);
    mkdir(ro, 0555);
    snprintf(path, sizeof path, "%s/motion.webm", ro);
    if (geteuid() != 0) {
        CHECK_STATUS(bc_video_open(path, &d, &v), BC_ERR_IO);
        CHECK(file_size(path) < 0 && hidden_files(ro) == 0);
    }
    rmdir(ro);
    /* bad definitions */
    snprintf(path, sizeof path, "%s/bad.webm", g_dir);
    d.width = 0;
    CHECK_STATUS(bc_video_open(path, &d, &v), BC_ERR_INVALID);
    CHECK_MESSAGE("video width = 0 px: must be in [1, 8192]");
    d.width = 32;
    d.fps = NAN;
    CHECK_STATUS(bc_video_open(path, &d, &v), BC_ERR_INVALID);
    CHECK_MESSAGE("video fps");
    d.fps = 25;
    CHECK_STATUS(bc_video_open(NULL, &d, &v), BC_ERR_INVALID);
    CHECK_STATUS(bc_video_open(path, NULL, &v), BC_ERR_INVALID);
    /* aborted, or closed with no frames: no file, no temporary */
    unsigned char px[32 * 32 * 4];
    memset(px, 128, sizeof px);
    CHECK_OK(bc_video_open(path, &d, &v));
    CHECK(file_size(bc_video_temp_path(v)) >= 0);
    CHECK_OK(bc_video_frame(v, px, 32 * 4));
    CHECK_STATUS(bc_video_frame(v, px, 31 * 4), BC_ERR_INVALID);
    CHECK_MESSAGE("stride = 124 bytes: must be >= 128");
    CHECK_STATUS(bc_video_frame(v, NULL, 32 * 4), BC_ERR_INVALID);
    CHECK(bc_video_frame_count(v) == 1);
    bc_video_abort(v);
    CHECK(file_size(path) < 0);
    CHECK_OK(bc_video_open(path, &d, &v));
    CHECK_STATUS(bc_video_close(v), BC_ERR_INVALID);
    CHECK_MESSAGE("no frames");
    CHECK(file_size(path) < 0);
    CHECK(hidden_files(g_dir) == 0);
    CHECK_STATUS(bc_video_frame(NULL, px, 128), BC_ERR_INVALID);
    CHECK_OK(bc_video_close(NULL));
    bc_video_abort(NULL);
}

/* A disk that fills up (the file size limited to 20 kB, SIGXFSZ ignored so that a write
 * fails with EFBIG): each format fails with BC_ERR_IO naming the file, and leaves nothing. */
static void test_disk_full(void)
{
    struct rlimit old, small;
    if (getrlimit(RLIMIT_FSIZE, &old) != 0)
        return;
    /* the soft limit only: the hard one, once lowered, would stay so for the tool run later */
    small = old;
    small.rlim_cur = old.rlim_cur != RLIM_INFINITY && old.rlim_cur < 20000 ? old.rlim_cur : 20000;
    void (*was)(int) = signal(SIGXFSZ, SIG_IGN);
    const int w = 160, h = 120, n = 40;
    unsigned char *px = malloc((size_t)w * h * 4);
    for (size_t k = 0; k < sizeof k_cases / sizeof k_cases[0]; k++) {
        char path[400];
        snprintf(path, sizeof path, "%s/full.%s", g_dir, k_cases[k].ext);
        bc_video_def d = bc_video_def_default();
        d.width = w, d.height = h;
        bc_video *v = NULL;
        CHECK_OK(bc_video_open(path, &d, &v));
        if (!v)
            continue;
        CHECK(setrlimit(RLIMIT_FSIZE, &small) == 0);
        int s = BC_OK;
        unsigned int seed = 2385;
        for (int f = 0; f < n && s == BC_OK; f++) {
            for (int i = 0; i < w * h * 4; i++) {
                seed = seed * 1103515245u + 12345u; /* noise: it does not compress */
                px[i] = (unsigned char)(seed >> 16);
            }
            s = bc_video_frame(v, px, w * 4);
        }
        if (s == BC_OK)
            s = bc_video_close(v);
        else
            bc_video_abort(v);
        setrlimit(RLIMIT_FSIZE, &old);
        CHECK_STATUS(s, BC_ERR_IO);
        CHECK_MESSAGE(path);
        printf("  %s, the disk full: %s\n", k_cases[k].ext, bc_last_error());
        CHECK(file_size(path) < 0);
        CHECK(hidden_files(g_dir) == 0);
    }
    free(px);
    signal(SIGXFSZ, was);
}

/* cairo's own pixels (native-endian ARGB words) and RGB rows give the same video as RGBA. */
static void test_pixel_layouts(void)
{
    const int w = 40, h = 30;
    unsigned char rgba[40 * 30 * 4], rgb[40 * 30 * 3];
    uint32_t argb[40 * 30];
    for (int i = 0; i < w * h; i++) {
        unsigned char r = (unsigned char)(i * 7), g = (unsigned char)(i * 3),
                      b = (unsigned char)(255 - i % 256);
        rgba[4 * i] = rgb[3 * i] = r;
        rgba[4 * i + 1] = rgb[3 * i + 1] = g;
        rgba[4 * i + 2] = rgb[3 * i + 2] = b;
        rgba[4 * i + 3] = 255;
        argb[i] = 0xff000000u | (uint32_t)r << 16 | (uint32_t)g << 8 | b;
    }
    const void *data[3] = {rgba, rgb, argb};
    const bc_video_pixels layout[3] = {BC_VIDEO_RGBA, BC_VIDEO_RGB, BC_VIDEO_ARGB32};
    const int bpp[3] = {4, 3, 4};
    char path[3][400];
    for (int k = 0; k < 3; k++) {
        snprintf(path[k], sizeof path[k], "%s/layout%d.apng", g_dir, k);
        bc_video_def d = bc_video_def_default();
        d.width = w, d.height = h, d.pixels = layout[k];
        bc_video *v = NULL;
        CHECK_OK(bc_video_open(path[k], &d, &v));
        CHECK_OK(bc_video_frame(v, data[k], w * bpp[k]));
        CHECK_OK(bc_video_frame(v, data[k], w * bpp[k]));
        CHECK_OK(bc_video_close(v));
    }
    CHECK(same_bytes(path[0], path[1]));
    CHECK(same_bytes(path[0], path[2]));
    for (int k = 0; k < 3; k++)
        remove(path[k]);
}

/* Two PNG files hold the same RGB pixels (read with cairo). */
static int same_pixels(const char *a, const char *b)
{
    cairo_surface_t *x = cairo_image_surface_create_from_png(a);
    cairo_surface_t *y = cairo_image_surface_create_from_png(b);
    int w = cairo_image_surface_get_width(x), h = cairo_image_surface_get_height(x);
    int same = cairo_surface_status(x) == CAIRO_STATUS_SUCCESS &&
               cairo_surface_status(y) == CAIRO_STATUS_SUCCESS && w > 0 && h > 0 &&
               w == cairo_image_surface_get_width(y) && h == cairo_image_surface_get_height(y);
    long differ = 0;
    for (int r = 0; same && r < h; r++) {
        const unsigned char *p =
            cairo_image_surface_get_data(x) + (size_t)r * (size_t)cairo_image_surface_get_stride(x);
        const unsigned char *q =
            cairo_image_surface_get_data(y) + (size_t)r * (size_t)cairo_image_surface_get_stride(y);
        for (int c = 0; c < w; c++) {
            uint32_t u, v;
            memcpy(&u, p + 4 * (size_t)c, 4);
            memcpy(&v, q + 4 * (size_t)c, 4);
            differ += (u & 0xffffffu) != (v & 0xffffffu);
        }
    }
    if (same && differ)
        printf("  %s and %s: %ld pixels differ\n", a, b, differ);
    cairo_surface_destroy(x);
    cairo_surface_destroy(y);
    return same && differ == 0;
}

/* Run the tool (BC_CLI) with a command line; its exit status, or -1. */
static int run_cli(const char *args)
{
    const char *cli = getenv("BC_CLI");
    if (!cli)
        return -1;
    char cmd[2000];
    snprintf(cmd, sizeof cmd, "'%s' %s > %s/cli.out 2> %s/cli.err", cli, args, g_dir, g_dir);
    int r = system(cmd);
    return r >= 0 && WIFEXITED(r) ? WEXITSTATUS(r) : -1;
}

/* The command line's motion: motion.webm by default, one video frame a computed frame, the
 * plot's size; --video chooses, none writes no video; bad values exit 2. */
static void test_cli_motion(void)
{
    if (!getenv("BC_CLI")) {
        printf("  BC_CLI not set: the command line's video not checked\n");
        return;
    }
    char args[1000], path[600], png[600] = "";
    snprintf(args, sizeof args,
             "rod --scenario free --motion 0.1s --pressure 0:10kPa:11 --out %s/m", g_dir);
    CHECK(run_cli(args) == 0);
    snprintf(path, sizeof path, "%s/m/motion.webm", g_dir);
    const char *vdir = getenv("BC_VALIDATION_DIR");
    if (vdir)
        snprintf(png, sizeof png, "%s/video/cli_motion_frame.png", vdir);
    /* the frames are 640 x 560 (the shapes' plot); 11 frames over 0.1 s would be 100 a
     * second: 60, the most */
    decoded d = decode(path, 640, 560, 11, png[0] ? png : NULL);
    CHECK(d.ok && d.frames == 11);
    CHECK(d.width == 640 && d.height == 560);
    CHECK_ABS(d.played, 11 / 60.0, 1 / 60.0);
    /* mostly the white of the plot */
    CHECK(d.first[0] > 200 && d.first[1] > 200 && d.first[2] > 200);
    snprintf(path, sizeof path, "%s/m/frames/frame_0010.png", g_dir);
    CHECK(file_size(path) > 0);
    /* the same command, the same bytes */
    snprintf(args, sizeof args,
             "rod --scenario free --motion 0.1s --pressure 0:10kPa:11 --out %s/m2", g_dir);
    CHECK(run_cli(args) == 0);
    char again[600];
    snprintf(path, sizeof path, "%s/m/motion.webm", g_dir);
    snprintf(again, sizeof again, "%s/m2/motion.webm", g_dir);
    CHECK(same_bytes(path, again));
    /* no temporary left, and the directory could be read */
    snprintf(again, sizeof again, "%s/m", g_dir);
    CHECK(opendir_ok(again) && hidden_files(again) == 0);
    /* GIF at a given rate */
    snprintf(args, sizeof args,
             "rod --scenario free --motion 1s --pressure 0:10kPa:6 --video gif --video-fps 10 "
             "--out %s/g",
             g_dir);
    CHECK(run_cli(args) == 0);
    snprintf(path, sizeof path, "%s/g/motion.gif", g_dir);
    d = decode(path, 640, 560, 6, NULL);
    CHECK(d.ok && d.frames == 6);
    CHECK_ABS(d.played, 0.6, 0.1);
    snprintf(path, sizeof path, "%s/g/motion.webm", g_dir);
    CHECK(file_size(path) < 0);
    /* none */
    snprintf(args, sizeof args,
             "rod --scenario free --motion 1s --pressure 0:10kPa:3 --video none --out %s/n", g_dir);
    CHECK(run_cli(args) == 0);
    snprintf(path, sizeof path, "%s/n/motion.webm", g_dir);
    CHECK(file_size(path) < 0);
    snprintf(path, sizeof path, "%s/n/frames/frame_0002.png", g_dir);
    CHECK(file_size(path) > 0);
    /* a network's motion (the fish tail, coarse) */
    const char *src = getenv("BC_SOURCE_DIR");
    if (src) {
        snprintf(args, sizeof args,
                 "rod --scenario free %s/examples/fig1f_fish_tail.json --motion 0.5s --program "
                 "sine --pressure 0:20kPa:6 --viscosity 1e-3 --nodes 20 --video apng --out %s/f",
                 src, g_dir);
        CHECK(run_cli(args) == 0);
        snprintf(path, sizeof path, "%s/f/motion.apng", g_dir);
        char mid[600], frame[600];
        snprintf(mid, sizeof mid, "%s/f_decoded_3.png", g_dir);
        d = decode(path, 640, 560, 6, mid);
        CHECK(d.ok && d.frames == 6);
        CHECK_ABS(d.played, 6 * 0.1, 0.1); /* 5 intervals of 0.1 s: 10 a second */
        /* APNG is lossless: its frame 3 is the picture frames/frame_0003.png, pixel for pixel */
        snprintf(frame, sizeof frame, "%s/f/frames/frame_0003.png", g_dir);
        CHECK(same_pixels(mid, frame));
        remove(mid);
    }
    /* bad values: exit 2, nothing written */
    snprintf(args, sizeof args, "rod --scenario free --motion 1s --video mkv --out %s/b", g_dir);
    CHECK(run_cli(args) == 2);
    snprintf(args, sizeof args, "rod --scenario free --motion 1s --video-fps 0.5 --out %s/b",
             g_dir);
    CHECK(run_cli(args) == 2);
    snprintf(args, sizeof args, "rod --scenario free --video gif --out %s/b", g_dir);
    CHECK(run_cli(args) == 2);
    snprintf(path, sizeof path, "%s/b", g_dir);
    CHECK(file_size(path) < 0);
}

int main(void)
{
    snprintf(g_dir, sizeof g_dir, "/tmp/bc_test_video_XXXXXX");
    if (!mkdtemp(g_dir)) {
        fprintf(stderr, "cannot make a scratch directory\n");
        return 1;
    }
    RUN(test_formats);
    RUN(test_odd_size);
    RUN(test_errors);
    RUN(test_pixel_layouts);
    RUN(test_disk_full);
    RUN(test_cli_motion);
    char cmd[400];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", g_dir);
    if (system(cmd) != 0)
        fprintf(stderr, "could not remove %s\n", g_dir);
    return test_summary();
}
