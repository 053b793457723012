/* railwear — off-screen drawing surface on OSMesa.
 *
 * Everything is drawn into a multisampled framebuffer object (4 samples on
 * llvmpipe) and resolved with one blit into the OSMesa colour buffer, which
 * is bottom-up; rw_canvas_finish() flips it into top-down RGBA bytes.
 * Lines are tessellated into triangles here (round joins, dashes) so width
 * and joins do not depend on the driver's wide-line rules. */
#include "railwear/canvas.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <GL/gl.h>
#include <GL/glext.h>
#include <GL/osmesa.h>

#include "railwear/error.h"
#include "railwear/vec.h"

#define RW_CANVAS_MAX_SIDE 8192

struct rw_canvas {
    OSMesaContext ctx;
    int w, h;
    uint8_t *glbuf;    /* OSMesa colour buffer, bottom-up */
    uint8_t *pixels;   /* top-down copy after finish */
    int aa_mode, samples, finished;
    GLuint fbo, rb_color, rb_depth;
    /* framebuffer-object entry points (GL 3.0 / ARB / EXT) */
    PFNGLGENFRAMEBUFFERSPROC GenFramebuffers;
    PFNGLBINDFRAMEBUFFERPROC BindFramebuffer;
    PFNGLDELETEFRAMEBUFFERSPROC DeleteFramebuffers;
    PFNGLGENRENDERBUFFERSPROC GenRenderbuffers;
    PFNGLBINDRENDERBUFFERPROC BindRenderbuffer;
    PFNGLDELETERENDERBUFFERSPROC DeleteRenderbuffers;
    PFNGLRENDERBUFFERSTORAGEMULTISAMPLEPROC RenderbufferStorageMultisample;
    PFNGLFRAMEBUFFERRENDERBUFFERPROC FramebufferRenderbuffer;
    PFNGLCHECKFRAMEBUFFERSTATUSPROC CheckFramebufferStatus;
    PFNGLBLITFRAMEBUFFERPROC BlitFramebuffer;
    /* vertex scratch (grown, never shrunk) */
    float *vtx;
    size_t vtx_cap;    /* floats */
    size_t vtx_len;
    double *run;       /* dash runs */
    size_t run_cap;    /* doubles */
    int clip_on;
    int clip[4];       /* GL scissor box (bottom-up) */
};

/* void (*)(void) is the generic function pointer GCC lets us cast freely */
typedef void (*rw_gl_proc)(void);

static rw_gl_proc proc2(const char *a, const char *b)
{
    OSMESAproc p = OSMesaGetProcAddress(a);
    if (!p)
        p = OSMesaGetProcAddress(b);
    return (rw_gl_proc)p;
}

static int has_ext(const char *list, const char *name)
{
    size_t n = strlen(name);
    const char *p = list;
    while (p && (p = strstr(p, name)) != NULL) {
        if ((p == list || p[-1] == ' ') && (p[n] == ' ' || p[n] == '\0'))
            return 1;
        p += n;
    }
    return 0;
}

/* One OSMesa context per thread, kept for the next canvases: creating and
 * destroying contexts is slow and leaks inside Mesa; each canvas binds the
 * context to its own buffer and owns its framebuffer object. */
static _Thread_local OSMesaContext tl_ctx;
static _Thread_local rw_canvas *tl_current;

/* The multisampled target of the last freed canvas, kept for the next one. */
typedef struct spare_target {
    GLuint fbo, rb_color, rb_depth;
    int w, h, samples;
} spare_target;
static _Thread_local spare_target tl_spare;
/* The colour buffer of the last freed canvas (OSMesa keeps its own buffers
 * per bound buffer; rebinding the same memory of the same size is cheap). */
typedef struct spare_buffer {
    uint8_t *buf;
    int w, h;
} spare_buffer;
static _Thread_local spare_buffer tl_spare_buf;
static _Thread_local PFNGLDELETEFRAMEBUFFERSPROC tl_delete_fb;
static _Thread_local PFNGLDELETERENDERBUFFERSPROC tl_delete_rb;

/* GL state of a canvas: set after every rebinding of the shared context. */
static void apply_state(rw_canvas *c)
{
    if (c->fbo)
        c->BindFramebuffer(GL_FRAMEBUFFER, c->fbo);
    glViewport(0, 0, c->w, c->h);
    glMatrixMode(GL_PROJECTION);
    glLoadIdentity();
    /* y down; vertex z = -depth so depth 0 is nearest */
    glOrtho(0.0, c->w, c->h, 0.0, 0.0, 1.0);
    glMatrixMode(GL_MODELVIEW);
    glLoadIdentity();
    glDisable(GL_DITHER);
    glDisable(GL_LIGHTING);
    glDisable(GL_CULL_FACE);
    glDisable(GL_DEPTH_TEST);
    glDisable(GL_LINE_SMOOTH);
    glShadeModel(GL_SMOOTH);
    glEnable(GL_BLEND);
    glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
    glHint(GL_LINE_SMOOTH_HINT, GL_NICEST);
    glEnableClientState(GL_VERTEX_ARRAY);
    glDisableClientState(GL_COLOR_ARRAY);
    if (c->clip_on) {
        glEnable(GL_SCISSOR_TEST);
        glScissor(c->clip[0], c->clip[1], c->clip[2], c->clip[3]);
    } else {
        glDisable(GL_SCISSOR_TEST);
    }
}

static void make_current(rw_canvas *c)
{
    if (tl_current == c)
        return;
    OSMesaMakeCurrent(c->ctx, c->glbuf, GL_UNSIGNED_BYTE, c->w, c->h);
    tl_current = c;
    apply_state(c);
}

void rw_canvas_release_context(void)
{
    if (tl_ctx && !tl_current) {
        if (tl_spare.fbo && tl_delete_fb && tl_delete_rb) {
            /* the context must be bound to some buffer to delete objects */
            static uint8_t px[4];
            OSMesaMakeCurrent(tl_ctx, px, GL_UNSIGNED_BYTE, 1, 1);
            tl_delete_rb(1, &tl_spare.rb_color);
            tl_delete_rb(1, &tl_spare.rb_depth);
            tl_delete_fb(1, &tl_spare.fbo);
        }
        memset(&tl_spare, 0, sizeof tl_spare);
        OSMesaMakeCurrent(NULL, NULL, 0, 0, 0);
        free(tl_spare_buf.buf);
        memset(&tl_spare_buf, 0, sizeof tl_spare_buf);
        OSMesaDestroyContext(tl_ctx);
        tl_ctx = NULL;
    }
}

/* Load the FBO entry points and build the multisampled target; 0 when absent. */
static int setup_msaa(rw_canvas *c)
{
    const char *ext = (const char *)glGetString(GL_EXTENSIONS);
    if (!ext)
        return 0;
    int arb = has_ext(ext, "GL_ARB_framebuffer_object");
    int extms = has_ext(ext, "GL_EXT_framebuffer_object") && has_ext(ext, "GL_EXT_framebuffer_multisample") &&
                has_ext(ext, "GL_EXT_framebuffer_blit");
    if (!arb && !extms)
        return 0;
    c->GenFramebuffers = (PFNGLGENFRAMEBUFFERSPROC)proc2("glGenFramebuffers", "glGenFramebuffersEXT");
    c->BindFramebuffer = (PFNGLBINDFRAMEBUFFERPROC)proc2("glBindFramebuffer", "glBindFramebufferEXT");
    c->DeleteFramebuffers = (PFNGLDELETEFRAMEBUFFERSPROC)proc2("glDeleteFramebuffers", "glDeleteFramebuffersEXT");
    c->GenRenderbuffers = (PFNGLGENRENDERBUFFERSPROC)proc2("glGenRenderbuffers", "glGenRenderbuffersEXT");
    c->BindRenderbuffer = (PFNGLBINDRENDERBUFFERPROC)proc2("glBindRenderbuffer", "glBindRenderbufferEXT");
    c->DeleteRenderbuffers = (PFNGLDELETERENDERBUFFERSPROC)proc2("glDeleteRenderbuffers", "glDeleteRenderbuffersEXT");
    c->RenderbufferStorageMultisample = (PFNGLRENDERBUFFERSTORAGEMULTISAMPLEPROC)proc2(
        "glRenderbufferStorageMultisample", "glRenderbufferStorageMultisampleEXT");
    c->FramebufferRenderbuffer = (PFNGLFRAMEBUFFERRENDERBUFFERPROC)proc2("glFramebufferRenderbuffer",
                                                                          "glFramebufferRenderbufferEXT");
    c->CheckFramebufferStatus = (PFNGLCHECKFRAMEBUFFERSTATUSPROC)proc2("glCheckFramebufferStatus",
                                                                        "glCheckFramebufferStatusEXT");
    c->BlitFramebuffer = (PFNGLBLITFRAMEBUFFERPROC)proc2("glBlitFramebuffer", "glBlitFramebufferEXT");
    if (!c->GenFramebuffers || !c->BindFramebuffer || !c->DeleteFramebuffers || !c->GenRenderbuffers ||
        !c->BindRenderbuffer || !c->DeleteRenderbuffers || !c->RenderbufferStorageMultisample ||
        !c->FramebufferRenderbuffer || !c->CheckFramebufferStatus || !c->BlitFramebuffer)
        return 0;
    GLint max_samples = 0;
    glGetIntegerv(GL_MAX_SAMPLES, &max_samples);
    if (max_samples < 2)
        return 0;
    int samples = max_samples < 8 ? max_samples : 8;
    /* reuse the thread's spare target when it has the size: allocating and
     * first touching ~50 MB of samples costs more than drawing a figure */
    if (tl_spare.fbo) {
        if (tl_spare.w == c->w && tl_spare.h == c->h && tl_spare.samples == samples) {
            c->fbo = tl_spare.fbo;
            c->rb_color = tl_spare.rb_color;
            c->rb_depth = tl_spare.rb_depth;
            c->samples = samples;
            memset(&tl_spare, 0, sizeof tl_spare);
            c->BindFramebuffer(GL_FRAMEBUFFER, c->fbo);
            return 1;
        }
        c->DeleteRenderbuffers(1, &tl_spare.rb_color);
        c->DeleteRenderbuffers(1, &tl_spare.rb_depth);
        c->DeleteFramebuffers(1, &tl_spare.fbo);
        memset(&tl_spare, 0, sizeof tl_spare);
    }
    c->GenFramebuffers(1, &c->fbo);
    c->BindFramebuffer(GL_FRAMEBUFFER, c->fbo);
    c->GenRenderbuffers(1, &c->rb_color);
    c->BindRenderbuffer(GL_RENDERBUFFER, c->rb_color);
    c->RenderbufferStorageMultisample(GL_RENDERBUFFER, samples, GL_RGBA8, c->w, c->h);
    c->FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, c->rb_color);
    c->GenRenderbuffers(1, &c->rb_depth);
    c->BindRenderbuffer(GL_RENDERBUFFER, c->rb_depth);
    c->RenderbufferStorageMultisample(GL_RENDERBUFFER, samples, GL_DEPTH_COMPONENT24, c->w, c->h);
    c->FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, c->rb_depth);
    if (c->CheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE || glGetError() != GL_NO_ERROR) {
        c->BindFramebuffer(GL_FRAMEBUFFER, 0);
        c->DeleteRenderbuffers(1, &c->rb_color);
        c->DeleteRenderbuffers(1, &c->rb_depth);
        c->DeleteFramebuffers(1, &c->fbo);
        c->fbo = c->rb_color = c->rb_depth = 0;
        return 0;
    }
    c->samples = samples;
    return 1;
}

int rw_canvas_new_ext(rw_canvas **out, int width, int height, unsigned flags)
{
    int rc = 0;
    *out = NULL;
    if (width < 1 || height < 1 || width > RW_CANVAS_MAX_SIDE || height > RW_CANVAS_MAX_SIDE)
        return RW_ERROR(RW_EINPUT, "canvas size %d x %d outside 1 .. %d px", width, height, RW_CANVAS_MAX_SIDE);
    rw_canvas *c = calloc(1, sizeof *c);
    if (!c)
        return RW_ERROR(RW_ENOMEM, "canvas");
    c->w = width;
    c->h = height;
    c->samples = 1;
    if (tl_spare_buf.buf && tl_spare_buf.w == width && tl_spare_buf.h == height) {
        c->glbuf = tl_spare_buf.buf;
    } else {
        free(tl_spare_buf.buf);
        c->glbuf = malloc((size_t)width * (size_t)height * 4);
    }
    memset(&tl_spare_buf, 0, sizeof tl_spare_buf);
    if (!c->glbuf) {
        rc = RW_ERROR(RW_ENOMEM, "canvas buffer %d x %d", width, height);
        goto cleanup;
    }
    if (!tl_ctx) {
        tl_ctx = OSMesaCreateContextExt(OSMESA_RGBA, 24, 0, 0, NULL);
        if (!tl_ctx) {
            rc = RW_ERROR(RW_EINTERNAL, "OSMesaCreateContextExt failed (RGBA, depth 24)");
            goto cleanup;
        }
    }
    c->ctx = tl_ctx;
    if (!OSMesaMakeCurrent(c->ctx, c->glbuf, GL_UNSIGNED_BYTE, width, height)) {
        c->ctx = NULL;
        tl_current = NULL;
        rc = RW_ERROR(RW_EINTERNAL, "OSMesaMakeCurrent failed for %d x %d", width, height);
        goto cleanup;
    }
    tl_current = c;
    if (!(flags & RW_CANVAS_NO_MSAA) && setup_msaa(c))
        c->aa_mode = RW_CANVAS_AA_MSAA;
    else
        c->aa_mode = RW_CANVAS_AA_SMOOTH;
    apply_state(c);
    rw_canvas_clear(c, (rw_color){255, 255, 255, 255});
    *out = c;
    return 0;
cleanup:
    rw_canvas_free(c);
    return rc;
}

int rw_canvas_new(rw_canvas **out, int width, int height) { return rw_canvas_new_ext(out, width, height, 0); }

void rw_canvas_free(rw_canvas *c)
{
    if (!c)
        return;
    if (c->ctx) {
        make_current(c);
        if (c->fbo) {
            c->BindFramebuffer(GL_FRAMEBUFFER, 0);
            if (!tl_spare.fbo) {
                tl_spare = (spare_target){c->fbo, c->rb_color, c->rb_depth, c->w, c->h, c->samples};
                tl_delete_fb = c->DeleteFramebuffers;
                tl_delete_rb = c->DeleteRenderbuffers;
            } else {
                c->DeleteRenderbuffers(1, &c->rb_color);
                c->DeleteRenderbuffers(1, &c->rb_depth);
                c->DeleteFramebuffers(1, &c->fbo);
            }
        }
        glFinish();
        tl_current = NULL;
    }
    if (!tl_spare_buf.buf && c->glbuf) {
        tl_spare_buf = (spare_buffer){c->glbuf, c->w, c->h};
    } else {
        free(c->glbuf);
    }
    free(c->vtx);
    free(c->run);
    free(c);
}

int rw_canvas_width(const rw_canvas *c) { return c->w; }
int rw_canvas_height(const rw_canvas *c) { return c->h; }
int rw_canvas_aa_mode(const rw_canvas *c) { return c->aa_mode; }
int rw_canvas_samples(const rw_canvas *c) { return c->samples; }

static int drawing(rw_canvas *c)
{
    if (c->finished)
        return 0;
    make_current(c);
    return 1;
}

void rw_canvas_clear(rw_canvas *c, rw_color color)
{
    if (!drawing(c))
        return;
    glClearColor(color.r / 255.0f, color.g / 255.0f, color.b / 255.0f, color.a / 255.0f);
    glClearDepth(1.0);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
}

void rw_canvas_clip(rw_canvas *c, int x0, int y0, int x1, int y1)
{
    if (!drawing(c))
        return;
    if (x1 < x0)
        x1 = x0;
    if (y1 < y0)
        y1 = y0;
    c->clip_on = 1;
    c->clip[0] = x0;
    c->clip[1] = c->h - y1;
    c->clip[2] = x1 - x0;
    c->clip[3] = y1 - y0;
    glEnable(GL_SCISSOR_TEST);
    glScissor(c->clip[0], c->clip[1], c->clip[2], c->clip[3]);
}

void rw_canvas_clip_reset(rw_canvas *c)
{
    if (!drawing(c))
        return;
    c->clip_on = 0;
    glDisable(GL_SCISSOR_TEST);
}

static int vtx_reserve(rw_canvas *c, size_t nfloat)
{
    return RW_VEC_RESERVE(c->vtx, c->vtx_cap, c->vtx_len + nfloat, 4096);
}

static void put2(rw_canvas *c, double x, double y)
{
    c->vtx[c->vtx_len++] = (float)x;
    c->vtx[c->vtx_len++] = (float)y;
}

static void set_color(rw_color k) { glColor4ub(k.r, k.g, k.b, k.a); }

/* Draw the 2-D triangles accumulated in c->vtx. */
static void flush_tris(rw_canvas *c, rw_color color)
{
    if (c->vtx_len >= 6) {
        set_color(color);
        glVertexPointer(2, GL_FLOAT, 0, c->vtx);
        glDrawArrays(GL_TRIANGLES, 0, (GLsizei)(c->vtx_len / 2));
    }
    c->vtx_len = 0;
}

/* Mesa drops multisampling after a smooth-line draw until one plain draw is
 * made: a zero-area triangle restores it. */
static void plain_draw(void)
{
    static const float z[6] = {0, 0, 0, 0, 0, 0};
    glColor4ub(0, 0, 0, 0);
    glVertexPointer(2, GL_FLOAT, 0, z);
    glDrawArrays(GL_TRIANGLES, 0, 3);
}

void rw_canvas_fill_rect(rw_canvas *c, double x0, double y0, double x1, double y1, rw_color color)
{
    if (!drawing(c) || vtx_reserve(c, 12) < 0)
        return;
    put2(c, x0, y0); put2(c, x1, y0); put2(c, x1, y1);
    put2(c, x0, y0); put2(c, x1, y1); put2(c, x0, y1);
    flush_tris(c, color);
}

int rw_canvas_fill_convex(rw_canvas *c, int n, const double *xy, rw_color color)
{
    if (!drawing(c) || n < 3)
        return 0;
    RW_CHECK(vtx_reserve(c, (size_t)(n - 2) * 6));
    for (int i = 1; i + 1 < n; i++) {
        put2(c, xy[0], xy[1]);
        put2(c, xy[2 * i], xy[2 * i + 1]);
        put2(c, xy[2 * i + 2], xy[2 * i + 3]);
    }
    flush_tris(c, color);
    return 0;
}

static int disc_segments(double r)
{
    int n = (int)ceil(r * 3.0);
    return n < 8 ? 8 : (n > 48 ? 48 : n);
}

/* Fan of a disc as separate triangles into c->vtx (space reserved by caller). */
static void put_disc(rw_canvas *c, double cx, double cy, double r, int nseg)
{
    double px = cx + r, py = cy;
    for (int k = 1; k <= nseg; k++) {
        double t = 2.0 * M_PI * k / nseg;
        double qx = cx + r * cos(t), qy = cy + r * sin(t);
        put2(c, cx, cy); put2(c, px, py); put2(c, qx, qy);
        px = qx;
        py = qy;
    }
}

void rw_canvas_disc(rw_canvas *c, double cx, double cy, double r, rw_color color)
{
    if (!drawing(c) || r <= 0)
        return;
    int nseg = disc_segments(r);
    if (vtx_reserve(c, (size_t)nseg * 6) < 0)
        return;
    put_disc(c, cx, cy, r, nseg);
    flush_tris(c, color);
}

/* Solid run of n points (no NaN) tessellated into c->vtx: a quad per segment,
 * a disc where the direction turns noticeably. */
static int tess_run(rw_canvas *c, int n, const double *p, double hw)
{
    if (n < 2)
        return 0;
    int nseg = disc_segments(hw);
    int joins = hw > 0.8;
    RW_CHECK(vtx_reserve(c, (size_t)(n - 1) * 12 + (joins ? (size_t)n * nseg * 6 : 0)));
    double pdx = 0, pdy = 0;
    int have_prev = 0;
    for (int i = 0; i + 1 < n; i++) {
        double x0 = p[2 * i], y0 = p[2 * i + 1], x1 = p[2 * i + 2], y1 = p[2 * i + 3];
        double dx = x1 - x0, dy = y1 - y0, len = hypot(dx, dy);
        if (len < 1e-9)
            continue;
        dx /= len;
        dy /= len;
        if (joins && have_prev) {
            double cr = pdx * dy - pdy * dx, dt = pdx * dx + pdy * dy;
            if (dt < 0.995 || fabs(cr) > 0.1)
                put_disc(c, x0, y0, hw, nseg);
        }
        double nx = -dy * hw, ny = dx * hw;
        put2(c, x0 + nx, y0 + ny); put2(c, x1 + nx, y1 + ny); put2(c, x1 - nx, y1 - ny);
        put2(c, x0 + nx, y0 + ny); put2(c, x1 - nx, y1 - ny); put2(c, x0 - nx, y0 - ny);
        pdx = dx;
        pdy = dy;
        have_prev = 1;
    }
    return 0;
}

static int run_push(rw_canvas *c, size_t *len, double x, double y)
{
    RW_CHECK(RW_VEC_RESERVE(c->run, c->run_cap, *len + 2, 1024));
    c->run[(*len)++] = x;
    c->run[(*len)++] = y;
    return 0;
}

/* Fallback without FBOs: GL smooth lines with blending. */
static void smooth_strip(rw_canvas *c, int n, const double *p, double width, rw_color color)
{
    if (n < 2 || vtx_reserve(c, (size_t)n * 2) < 0)
        return;
    for (int i = 0; i < n; i++)
        put2(c, p[2 * i], p[2 * i + 1]);
    glEnable(GL_LINE_SMOOTH);
    glLineWidth((float)width);
    set_color(color);
    glVertexPointer(2, GL_FLOAT, 0, c->vtx);
    glDrawArrays(GL_LINE_STRIP, 0, n);
    glDisable(GL_LINE_SMOOTH);
    plain_draw();
    c->vtx_len = 0;
}

static int emit_run(rw_canvas *c, int n, const double *p, double width, rw_color color)
{
    if (c->aa_mode == RW_CANVAS_AA_SMOOTH) {
        smooth_strip(c, n, p, width, color);
        return 0;
    }
    RW_CHECK(tess_run(c, n, p, 0.5 * width));
    if (c->vtx_len > 60000)
        flush_tris(c, color);
    return 0;
}

/* The run of points collected so far drawn, a new one begun. */
static int end_run(rw_canvas *c, size_t *len, double width, rw_color color)
{
    RW_CHECK(emit_run(c, (int)(*len / 2), c->run, width, color));
    *len = 0;
    return 0;
}

/* The last run drawn, and the triangles of a multisampled canvas flushed. */
static int end_polyline(rw_canvas *c, size_t *len, double width, rw_color color)
{
    RW_CHECK(end_run(c, len, width, color));
    if (c->aa_mode == RW_CANVAS_AA_MSAA)
        flush_tris(c, color);
    return 0;
}

int rw_canvas_polyline(rw_canvas *c, int n, const double *xy, double width, rw_color color,
                       const double *dash, int ndash, int closed)
{
    if (!drawing(c) || n < 2 || width <= 0)
        return 0;
    double total = 0;
    if (dash && ndash > 0)
        for (int k = 0; k < ndash; k++)
            total += dash[k] > 0 ? dash[k] : 0;
    int dashed = total > 0;
    int m = closed ? n + 1 : n;
    size_t len = 0;
    c->vtx_len = 0;
    if (!dashed) {
        for (int i = 0; i < m; i++) {
            int j = i % n;
            double x = xy[2 * j], y = xy[2 * j + 1];
            if (!isfinite(x) || !isfinite(y)) {
                RW_CHECK(end_run(c, &len, width, color));
                continue;
            }
            RW_CHECK(run_push(c, &len, x, y));
        }
        return end_polyline(c, &len, width, color);
    }
    int phase = 0;
    double left;
    /* dashed: walk the segments with the pattern */
    len = 0;
    phase = 0;
    left = dash[0];
    double px = NAN, py = NAN;
    for (int i = 0; i < m; i++) {
        int j = i % n;
        double x = xy[2 * j], y = xy[2 * j + 1];
        if (!isfinite(x) || !isfinite(y)) {
            RW_CHECK(end_run(c, &len, width, color));
            px = py = NAN;
            continue;
        }
        if (!isfinite(px)) {
            px = x;
            py = y;
            if (phase % 2 == 0)
                RW_CHECK(run_push(c, &len, x, y));
            continue;
        }
        double sx = px, sy = py, seg = hypot(x - px, y - py);
        while (seg > left) {
            double f = left / seg;
            double qx = sx + (x - sx) * f, qy = sy + (y - sy) * f;
            if (phase % 2 == 0) {
                RW_CHECK(run_push(c, &len, qx, qy));
                RW_CHECK(end_run(c, &len, width, color));
            } else {
                len = 0;
                RW_CHECK(run_push(c, &len, qx, qy));
            }
            seg -= left;
            sx = qx;
            sy = qy;
            phase = (phase + 1) % (ndash % 2 ? 2 * ndash : ndash);
            left = dash[phase % ndash] > 0 ? dash[phase % ndash] : 0.5;
        }
        left -= seg;
        if (phase % 2 == 0)
            RW_CHECK(run_push(c, &len, x, y));
        px = x;
        py = y;
    }
    return end_polyline(c, &len, width, color);
}

int rw_canvas_triangles(rw_canvas *c, int nv, const float *xyz, const uint8_t *rgba, int depth_test)
{
    if (!drawing(c) || nv < 3)
        return 0;
    if (nv % 3)
        return RW_ERROR(RW_EINPUT, "triangle vertex count %d is not a multiple of 3", nv);
    /* z -> -depth so that glOrtho(near 0, far 1) maps depth 0 to the front */
    RW_CHECK(vtx_reserve(c, (size_t)nv * 3));
    for (int i = 0; i < nv; i++) {
        c->vtx[3 * i] = xyz[3 * i];
        c->vtx[3 * i + 1] = xyz[3 * i + 1];
        c->vtx[3 * i + 2] = -xyz[3 * i + 2];
    }
    if (depth_test) {
        glEnable(GL_DEPTH_TEST);
        glDepthFunc(GL_LEQUAL);
    }
    glEnableClientState(GL_COLOR_ARRAY);
    glColorPointer(4, GL_UNSIGNED_BYTE, 0, rgba);
    glVertexPointer(3, GL_FLOAT, 0, c->vtx);
    glDrawArrays(GL_TRIANGLES, 0, nv);
    glDisableClientState(GL_COLOR_ARRAY);
    if (depth_test)
        glDisable(GL_DEPTH_TEST);
    c->vtx_len = 0;
    return 0;
}

int rw_canvas_lines_depth(rw_canvas *c, int nv, const float *xyz, double width, rw_color color,
                          double depth_bias)
{
    if (!drawing(c) || nv < 2)
        return 0;
    RW_CHECK(vtx_reserve(c, (size_t)nv * 3));
    for (int i = 0; i < nv; i++) {
        c->vtx[3 * i] = xyz[3 * i];
        c->vtx[3 * i + 1] = xyz[3 * i + 1];
        c->vtx[3 * i + 2] = (float)(-(xyz[3 * i + 2] - depth_bias));
    }
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LEQUAL);
    glDepthMask(GL_FALSE);
    int smooth = c->aa_mode == RW_CANVAS_AA_SMOOTH;
    if (smooth)
        glEnable(GL_LINE_SMOOTH);
    glLineWidth((float)width);
    set_color(color);
    glVertexPointer(3, GL_FLOAT, 0, c->vtx);
    glDrawArrays(GL_LINES, 0, nv - nv % 2);
    if (smooth) {
        glDisable(GL_LINE_SMOOTH);
        plain_draw();
    }
    glDepthMask(GL_TRUE);
    glDisable(GL_DEPTH_TEST);
    c->vtx_len = 0;
    return 0;
}

int rw_canvas_finish(rw_canvas *c, uint8_t **out_pixels)
{
    if (c->finished) {
        if (out_pixels)
            *out_pixels = c->pixels;
        return 0;
    }
    make_current(c);
    size_t row = (size_t)c->w * 4;
    uint8_t *tmp = malloc(row);
    if (!tmp)
        return RW_ERROR(RW_ENOMEM, "canvas row");
    glDisable(GL_SCISSOR_TEST); /* the scissor also clips blits */
    c->clip_on = 0;
    if (c->fbo) {
        c->BindFramebuffer(GL_READ_FRAMEBUFFER, c->fbo);
        c->BindFramebuffer(GL_DRAW_FRAMEBUFFER, 0);
        c->BlitFramebuffer(0, 0, c->w, c->h, 0, 0, c->w, c->h, GL_COLOR_BUFFER_BIT, GL_NEAREST);
        c->BindFramebuffer(GL_FRAMEBUFFER, 0);
    }
    glFinish();
    GLenum err = glGetError();
    if (err != GL_NO_ERROR) {
        free(tmp);
        return RW_ERROR(RW_EINTERNAL, "OpenGL error 0x%04x while resolving the canvas", (unsigned)err);
    }
    /* OSMesa's buffer is bottom-up: flip it in place (nothing draws into it any more) */
    for (int y = 0; y < c->h / 2; y++) {
        uint8_t *a = c->glbuf + row * (size_t)y, *b = c->glbuf + row * (size_t)(c->h - 1 - y);
        memcpy(tmp, a, row);
        memcpy(a, b, row);
        memcpy(b, tmp, row);
    }
    free(tmp);
    for (size_t k = 0; k < (size_t)c->w * (size_t)c->h; k++)
        c->glbuf[4 * k + 3] = 255;
    c->pixels = c->glbuf;
    c->finished = 1;
    if (out_pixels)
        *out_pixels = c->pixels;
    return 0;
}

uint8_t *rw_canvas_pixels(rw_canvas *c) { return c->finished ? c->pixels : NULL; }
